//! One FMU instance: the FMI 2.0 co-simulation state machine and every rule of the standard
//! that does not involve raw pointers. The C entry points in [`crate::abi`] check pointers and
//! hand the call to these methods; Rust code (tests, in-process masters) may use them directly.

use std::fmt;
use std::panic::{catch_unwind, AssertUnwindSafe};

use serde::{Deserialize, Serialize};

use crate::clock::StepClock;
use crate::face::Face;
use crate::log::Log;
use crate::model::{Causality, Model, ModelError, Var, VarType, Variability};
use crate::values::{check_value, Values};

mod derivatives;
mod exchange;
mod fast;
mod fmu_state;
mod lifecycle;
mod model_call;
mod step;
#[cfg(test)]
mod tests;
mod values;

use fast::{type_bit, FastTable};
pub(crate) use model_call::panic_message;

/// An FMI status (same order and values as `fmi2Status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// The states of the FMI 2.0 co-simulation state machine (standard, section 4.2.4).
/// `StepInProgress` and `StepCanceled` never occur: `fmi2DoStep` is synchronous.
/// `Error` is entered by every call that returns an error (`Instance::fail`): FMI 2.0's
/// error state (2.1.3: "The simulation cannot be continued with this FMU instance"), and under
/// FMI 3.0 the standard's Terminated entered through fmi3Error (2.3.1: "If any function
/// called in super state FMU State Settable returns fmi3Error, the FMU enters state
/// Terminated"); the tables of `allowed` say what remains possible there.
///
/// Model Exchange adds its two states (FMI 2.0 3.2.3, FMI 3.0 3.2): `EventMode` (after
/// initialization and at every event: discrete states updated, continuous ones reset) and
/// `ContinuousTimeMode` (the master's integrator moves time and states between events).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    EventMode,
    ContinuousTimeMode,
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::EventMode => "EventMode",
            Phase::ContinuousTimeMode => "ContinuousTimeMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepFailed => "StepFailed",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
        };
        f.write_str(s)
    }
}

/// Sets of phases in which a function may be called: the one table of the state machine.
/// `Error` is in [`allowed::GET`] and [`allowed::ANY`] only: after an error the getters (values
/// for debugging), `SetDebugLogging`, the FMU-state functions, `Reset` and `FreeInstance` (never
/// checked) remain, as FMI 2.0's table (4.2.4, column "error") and FMI 3.0's Terminated state
/// (2.3.8, with the functions of the super state FMU State Settable, 2.3.1) say.
pub(crate) mod allowed {
    use super::Phase::{self, *};
    use crate::face::Face;
    pub const ANY: &[Phase] = &[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
    pub const GET: &[Phase] = &[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ];
    /// (Which variable may be set in which of these: [`super::Instance::settable`].)
    pub const SET: &[Phase] = &[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
    ];
    pub const SETUP: &[Phase] = &[Instantiated];
    pub const EXIT_INIT: &[Phase] = &[InitializationMode];
    pub const TERMINATE: &[Phase] = &[EventMode, ContinuousTimeMode, StepComplete, StepFailed];
    pub const DO_STEP: &[Phase] = &[StepComplete];
    pub const STATUS: &[Phase] = &[StepComplete, StepFailed, Terminated];
    /// fmi2GetRealOutputDerivatives (FMI 2.0 4.2.4: not in initialization mode, like a get
    /// after it) / fmi3GetOutputDerivatives (Step Mode and Terminated, FMI 3.0 2.3).
    pub const OUTPUT_DERIVATIVES: &[Phase] = &[StepComplete, StepFailed, Terminated, Error];

    // Model Exchange (FMI 2.0 3.2.3's table, FMI 3.0 3.2's state machine)
    /// fmi2EnterEventMode (FMI 2.0: from Event Mode too) / fmi3EnterEventMode.
    pub fn enter_event_mode(face: Face) -> &'static [Phase] {
        match face {
            Face::Fmi2 => &[EventMode, ContinuousTimeMode],
            Face::Fmi3 => &[ContinuousTimeMode],
        }
    }
    pub const EVENT: &[Phase] = &[EventMode];
    pub const CONTINUOUS: &[Phase] = &[ContinuousTimeMode];
    pub const SET_TIME: &[Phase] = &[EventMode, ContinuousTimeMode];
    /// fmi2GetEventIndicators, fmi2GetContinuousStates (FMI 2.0: initialization mode too);
    /// FMI 3.0 the same and fmi3GetContinuousStateDerivatives; the error state keeps the
    /// getters.
    pub const GET_STATES: &[Phase] = &[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ];
    /// fmi2GetDerivatives (not in initialization mode; FMI 3.0's is [`GET_STATES`]).
    pub const GET_DERIVATIVES_2: &[Phase] = &[EventMode, ContinuousTimeMode, Terminated, Error];
    /// fmi2GetNominalsOfContinuousStates (FMI 2.0: from instantiation on, not in
    /// initialization mode); FMI 3.0's is [`GET_STATES`].
    pub const GET_NOMINALS_2: &[Phase] = &[
        Instantiated,
        EventMode,
        ContinuousTimeMode,
        Terminated,
        Error,
    ];

    /// What a call refused in state `Error` is told: the error that brought the instance
    /// there (`cause`) and what it may still do (the tables above that hold `Error`).
    pub(crate) fn after_error(face: Face, cause: &str) -> String {
        let n = face.names();
        let (state, error) = match face {
            Face::Fmi2 => ("", "fmi2Error"),
            Face::Fmi3 => (" (FMI 3.0's Terminated)", "fmi3Error"),
        };
        format!(
            "{state}, entered when a call returned {error} (\"{cause}\"): only the getters, \
             {}, the FMU-state functions ({} with a state saved before the error continues \
             from it), {} and {} are allowed",
            n.set_debug_logging, n.set_fmu_state, n.reset, n.free_instance
        )
    }
}

/// The interface an instance was created for (`fmi2Type`; FMI 3.0's instantiate function).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl fmt::Display for Interface {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        })
    }
}

/// Everything an FMU state (`fmi2GetFMUstate`) holds.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub(crate) phase: Phase,
    pub(crate) model: M,
    pub(crate) values: Vec<f64>,
    pub(crate) time: f64,
    pub(crate) model_time: f64,
    pub(crate) clock: StepClock,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    pub(crate) last_successful_time: f64,
    pub(crate) dirty: bool,
    /// Last, so that the fields before keep their place in a serialized state.
    pub(crate) interface: Interface,
}

impl<M> Snapshot<M> {
    /// A state's phase must be one of its interface's (a forged or damaged state that passes
    /// the checksum is refused here): Co-Simulation has no event or continuous-time mode,
    /// Model Exchange no step modes.
    pub(crate) fn consistency(&self) -> Result<(), String> {
        let ok = !matches!(
            (self.interface, self.phase),
            (
                Interface::CoSimulation,
                Phase::EventMode | Phase::ContinuousTimeMode
            ) | (
                Interface::ModelExchange,
                Phase::StepComplete | Phase::StepFailed
            )
        );
        if ok {
            Ok(())
        } else {
            Err(format!(
                "the state's phase {} is not one of a {} instance",
                self.phase, self.interface
            ))
        }
    }
}

/// Relative tolerance for matching the communication point with the end of the last step.
const TIME_RTOL: f64 = 1e-9;

/// An instance of model `M` behind the FMI 2.0 co-simulation rules.
pub struct Instance<M: Model> {
    pub(crate) name: String,
    /// The FMI version the instance was created through (names in messages, which entry
    /// points may address it).
    pub(crate) face: Face,
    /// Co-Simulation or Model Exchange, fixed at instantiation.
    pub(crate) interface: Interface,
    pub(crate) phase: Phase,
    pub(crate) model: M,
    backup: M,
    pub(crate) values: Values,
    /// The slots a model computes ([`FastTable::computed`], run after run) as they were
    /// before the model call in progress: all that a model call may change in `values`.
    backup_values: Box<[f64]>,
    /// Debug builds: every slot before the model call, to check that the model wrote none
    /// but the ones it computes (the contract that lets the backup and the finiteness scan
    /// cover those alone).
    #[cfg(debug_assertions)]
    check_values: Values,
    pub(crate) log: Log,
    logging_on_at_instantiate: bool,
    /// The FMU's time as the master counts it: the end `t + h` of the last completed step, its
    /// `currentCommunicationPoint + communicationStepSize` (what lastSuccessfulTime reports and
    /// the next point must match).
    pub(crate) time: f64,
    /// The same instant on the model's own grid: `t + h` of `clock`'s last step (where the
    /// outputs are refreshed after a set).
    pub(crate) model_time: f64,
    /// The communication-point clock the model computes with (clock.rs).
    pub(crate) clock: StepClock,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    pub(crate) tolerance: Option<f64>,
    pub(crate) last_successful_time: f64,
    /// A value was set since the outputs were last computed.
    dirty: bool,
    /// The fast paths of the gets and of `fmi2SetReal` in step mode, from `M::VARIABLES`.
    fast: FastTable,
    /// Why the instance is in state `Error`: the message of the error that brought it there
    /// (told to every call refused there); `None` before an error and after a reset.
    error_cause: Option<String>,
    /// Model Exchange: the states' and derivatives' value references (from the table) and
    /// the scratch the lazily computed variables are filled from (allocated once).
    pub(crate) me: exchange::MeTables,
}

/// The name of a variable's type in the standard `face` speaks (FMI 3.0: `Float64`, `Int32`).
fn kind(face: Face, ty: VarType) -> &'static str {
    match (face, ty) {
        (Face::Fmi2, VarType::Real) => "Real",
        (Face::Fmi3, VarType::Real) => "Float64",
        (Face::Fmi2, VarType::Integer) => "Integer",
        (Face::Fmi3, VarType::Integer) => "Int32",
        (_, VarType::Boolean) => "Boolean",
        (_, VarType::Enumeration(_)) => "Enumeration",
    }
}

/// The FMI getter/setter family a value belongs to.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Access {
    Real,
    /// FMI 2.0 `fmi2{Get,Set}Integer`: Integer and Enumeration variables.
    Integer,
    /// FMI 3.0 `fmi3{Get,Set}Int32`: Integer (Int32) variables.
    Int32,
    /// FMI 3.0 `fmi3{Get,Set}Int64`: Enumeration variables.
    Int64,
    Boolean,
}

impl Access {
    /// Whether this getter/setter family reads and writes variables of type `ty`.
    fn accepts(self, ty: VarType) -> bool {
        self.mask() & type_bit(ty) != 0
    }
    /// The [`type_bit`]s of the types the family accepts: Real, Integer (FMI 2.0's Integer
    /// functions also take enumerations), Int32, Int64 (FMI 3.0's enumerations), Boolean.
    fn mask(self) -> u8 {
        match self {
            Access::Real => 0x1,
            Access::Integer => 0x2 | 0x8,
            Access::Int32 => 0x2,
            Access::Int64 => 0x8,
            Access::Boolean => 0x4,
        }
    }
    /// The family's name in the standard `face` speaks (FMI 3.0's Real functions are
    /// `Float64`'s).
    fn name(self, face: Face) -> &'static str {
        match self {
            Access::Real if face == Face::Fmi3 => "Float64",
            Access::Real => "Real",
            Access::Integer => "Integer",
            Access::Int32 => "Int32",
            Access::Int64 => "Int64 (Enumeration)",
            Access::Boolean => "Boolean",
        }
    }
}

impl<M: Model> Instance<M> {
    /// A freshly instantiated model (phase `Instantiated`), logging to `log`.
    /// `logging_on` enables every category (as `fmi2Instantiate`'s `loggingOn`).
    pub fn new(name: &str, log: Log, logging_on: bool) -> Self {
        Self::new_in(Face::Fmi2, name, log, logging_on)
    }

    /// A freshly instantiated model speaking FMI version `face` (its messages name that
    /// standard's functions; under FMI 3.0 the independent variable `time` is readable at
    /// value reference [`crate::model::time_vr`]).
    pub fn new_in(face: Face, name: &str, log: Log, logging_on: bool) -> Self {
        Self::new_for(face, Interface::CoSimulation, name, log, logging_on)
    }

    /// A freshly instantiated model for `interface` (Model Exchange only when the model
    /// declares it: the entry points check [`crate::Capabilities::model_exchange`] first).
    pub fn new_for(
        face: Face,
        interface: Interface,
        name: &str,
        mut log: Log,
        logging_on: bool,
    ) -> Self {
        log.at_instantiation(face, logging_on);
        let model = M::new();
        let values = Values::from_start(M::VARIABLES);
        let fast = FastTable::of(M::VARIABLES);
        Instance {
            name: name.to_string(),
            face,
            interface,
            phase: Phase::Instantiated,
            backup: model.clone(),
            model,
            backup_values: vec![0.0; fast.n_computed()].into_boxed_slice(),
            #[cfg(debug_assertions)]
            check_values: values.clone(),
            values,
            log,
            logging_on_at_instantiate: logging_on,
            time: 0.0,
            model_time: 0.0,
            clock: StepClock::start(0.0),
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            last_successful_time: 0.0,
            dirty: true,
            fast,
            error_cause: None,
            me: exchange::MeTables::of(M::VARIABLES),
        }
    }

    /// Check that the model's table is consistent (value references equal positions, start
    /// values legal, names unique). Returns the first problem found.
    pub fn check_table() -> Result<(), String> {
        let vars = M::VARIABLES;
        for (i, v) in vars.iter().enumerate() {
            if v.vr as usize != i {
                return Err(format!(
                    "variable {} has value reference {} but index {}",
                    v.name, v.vr, i
                ));
            }
            if v.name.is_empty() {
                return Err(format!(
                    "variable with value reference {} has no name",
                    v.vr
                ));
            }
            if vars[..i].iter().any(|w| w.name == v.name) {
                return Err(format!("variable name {} is declared twice", v.name));
            }
            if let Some(s) = v.start {
                check_value(v, s, enum_items::<M>(v)).map_err(|e| format!("start value: {e}"))?;
            }
            if matches!(v.causality, Causality::Parameter | Causality::Input) && v.start.is_none() {
                return Err(format!(
                    "{} ({:?}) needs a start value",
                    v.name, v.causality
                ));
            }
            if let VarType::Enumeration(t) = v.ty {
                if t >= M::INFO.enum_types.len() {
                    return Err(format!(
                        "{} names enumeration type {} which does not exist",
                        v.name, t
                    ));
                }
            }
            let is_state = |r: u32| crate::model::states_of(vars).any(|(s, _)| s == r);
            for &d in v.depends_on {
                match vars.get(d as usize) {
                    Some(w) if w.causality == Causality::Input || is_state(d) => {}
                    _ => {
                        return Err(format!(
                            "{} depends on {d} which is neither an input nor a state",
                            v.name
                        ))
                    }
                }
            }
            if let crate::model::Role::Derivative { of } = v.role {
                match vars.get(of as usize) {
                    Some(s)
                        if s.ty == VarType::Real
                            && s.variability == Variability::Continuous
                            && matches!(s.causality, Causality::Output | Causality::Local) => {}
                    _ => {
                        return Err(format!(
                            "{} is the derivative of {of}, which is not a continuous output or local Real",
                            v.name
                        ))
                    }
                }
                if crate::model::states_of(&vars[..i]).any(|(s, _)| s == of) {
                    return Err(format!(
                        "{} is a second derivative variable of state {of}",
                        v.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// The value reference of the variable named `name`.
    pub fn vr(name: &str) -> Option<u32> {
        crate::model::find_var(M::VARIABLES, name).map(|v| v.vr)
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMI version this instance speaks.
    pub fn face(&self) -> Face {
        self.face
    }

    /// The interface the instance was created for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// The current phase of the state machine.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// The current time (end of the last completed step).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The logger (for in-process users that capture messages).
    pub fn log(&self) -> &Log {
        &self.log
    }

    /// The logger, mutably.
    pub fn log_mut(&mut self) -> &mut Log {
        &mut self.log
    }

    /// The model (read-only, for in-process inspection and tests).
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The value store (read-only).
    pub fn values(&self) -> &Values {
        &self.values
    }

    /// Log an error and return `Status::Error`: the instance enters state `Error`, whatever
    /// the error (illegal arguments, a call the state does not allow, a model error). FMI 2.0
    /// (2.1.3): after fmi2Error "the simulation cannot be continued with this FMU instance"
    /// unless restarted from a saved FMU state, or reset; FMI 3.0 (2.3.1): after fmi3Error the
    /// FMU enters Terminated, and (2.2.4) illegal arguments and a call the state machine does
    /// not allow "must return fmi3Error".
    #[cold]
    #[inline(never)]
    pub(crate) fn fail(&mut self, args: fmt::Arguments<'_>) -> Status {
        if self.error_cause.is_none() {
            self.error_cause = Some(args.to_string());
        }
        self.phase = Phase::Error;
        self.log.error(args);
        Status::Error
    }

    /// Check that `function` may be called in the current phase.
    pub(crate) fn allowed(&mut self, function: &str, phases: &[Phase]) -> Result<(), Status> {
        if phases.contains(&self.phase) {
            Ok(())
        } else {
            self.refuse(function)
        }
    }

    /// [`Instance::allowed`] for a Co-Simulation function (doStep, the status queries, the
    /// output derivatives): a Model Exchange instance is refused first, with the reason (FMI
    /// 2.0 3.2.3's table has no row for them).
    pub(crate) fn allowed_cs(&mut self, function: &str, phases: &[Phase]) -> Result<(), Status> {
        if self.interface == Interface::ModelExchange {
            return Err(self.fail(format_args!(
                "{function}: the instance was instantiated for Model Exchange; this function \
                 belongs to Co-Simulation"
            )));
        }
        self.allowed(function, phases)
    }

    /// [`Instance::allowed`]'s error: the state, and in state `Error` why and what remains.
    #[cold]
    #[inline(never)]
    fn refuse(&mut self, function: &str) -> Result<(), Status> {
        let phase = self.phase;
        let why = match (&self.error_cause, phase) {
            (Some(cause), Phase::Error) => allowed::after_error(self.face, cause),
            _ => String::new(),
        };
        Err(self.fail(format_args!(
            "{function}: not allowed in state {phase}{why}"
        )))
    }

    /// Log an FMI call under `logFmiCalls` (formatted only when enabled).
    pub(crate) fn trace(&mut self, args: fmt::Arguments<'_>) {
        if self.log.calls_enabled() {
            self.log.call(args);
        }
    }
}

/// The items of `var`'s enumeration type, if it has one.
pub(crate) fn enum_items<M: Model>(
    var: &Var,
) -> Option<&'static [(&'static str, i32, &'static str)]> {
    match var.ty {
        VarType::Enumeration(t) => M::INFO.enum_types.get(t).map(|e| e.items),
        _ => None,
    }
}
