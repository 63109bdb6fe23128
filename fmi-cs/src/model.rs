//! What a model provides: its variable table, its description and the [`Model`] trait.
//!
//! The table ([`Var`]) is the single source of truth for every variable: the XML, the
//! get/set checks, the parameter checks at initialization and the documentation are all
//! derived from it. Models write it with [`crate::variables!`] (see [`crate::declare`]).

use serde::{de::DeserializeOwned, Serialize};

use crate::log::Log;
use crate::values::Values;

/// FMI 2.0 causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// FMI 2.0 variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, serde::Deserialize)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// What a variable is to Model Exchange (the layer computes the last two on demand, from
/// [`Model::derivatives`] and [`Model::event_indicators`]: a model never writes them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A value the model or the master writes.
    Plain,
    /// The time derivative of the continuous state with value reference `of`: the states of
    /// a model are the `of`s of its derivative variables, in table order (`ModelStructure`
    /// `Derivatives`, `fmi2GetContinuousStates`' order).
    Derivative { of: u32 },
    /// An event indicator (FMI 3.0 `ModelStructure/EventIndicator`): the event indicators
    /// of a model are its variables of this role, in table order.
    EventIndicator,
}

/// The FMI base type of a variable. Enumerations name a [`EnumType`] of the model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    /// Index into [`ModelInfo::enum_types`].
    Enumeration(usize),
}

/// An enumeration type (`TypeDefinitions/SimpleType/Enumeration`).
#[derive(Clone, Copy, Debug)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// `(name, value, description)`
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// One model variable, declared once.
///
/// Values of every type are stored as `f64` in [`Values`] (integers, enumerations and booleans
/// are exactly representable). `vr` must equal the variable's position in the table.
#[derive(Clone, Copy, Debug)]
pub struct Var {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None`: the attribute is omitted from the XML (FMI default for the combination).
    pub initial: Option<Initial>,
    pub start: Option<f64>,
    pub unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// `min` is a strict bound (`> min`): enforced when the parameters are read at
    /// initialization ([`crate::declare::check_parameters`]); a set checks `>= min`, and the
    /// XML has no attribute for strictness.
    pub min_exclusive: bool,
    /// `max` is a strict bound (`< max`), like [`Var::min_exclusive`].
    pub max_exclusive: bool,
    pub description: &'static str,
    /// For outputs: the value references of the inputs it depends on directly, and (for a
    /// model with continuous states) of the states it depends on (its `ModelStructure/Outputs`
    /// dependencies). For derivatives: the inputs and states it depends on. Empty: depends on
    /// neither (a state output, a discrete output, or a function of time only).
    pub depends_on: &'static [u32],
    /// What the variable is to Model Exchange.
    pub role: Role,
}

impl Var {
    /// A template to fill with struct-update syntax: a continuous local Real.
    pub const REAL: Var = Var {
        name: "",
        vr: 0,
        ty: VarType::Real,
        causality: Causality::Local,
        variability: Variability::Continuous,
        initial: None,
        start: None,
        unit: None,
        min: None,
        max: None,
        min_exclusive: false,
        max_exclusive: false,
        description: "",
        depends_on: &[],
        role: Role::Plain,
    };

    /// A fixed Real parameter with a start value.
    pub const fn param(
        vr: u32,
        name: &'static str,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(start),
            unit: Some(unit),
            description,
            ..Var::REAL
        }
    }

    /// A continuous Real input with a start value.
    pub const fn input(
        vr: u32,
        name: &'static str,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Some(start),
            unit: Some(unit),
            description,
            ..Var::REAL
        }
    }

    /// A continuous Real output that depends on the state only.
    pub const fn output(
        vr: u32,
        name: &'static str,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: Some(unit),
            description,
            ..Var::REAL
        }
    }

    /// A fixed Boolean parameter.
    pub const fn bool_param(
        vr: u32,
        name: &'static str,
        start: bool,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            ty: VarType::Boolean,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(if start { 1.0 } else { 0.0 }),
            description,
            ..Var::REAL
        }
    }

    /// A fixed Integer parameter.
    pub const fn int_param(
        vr: u32,
        name: &'static str,
        start: i32,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            ty: VarType::Integer,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(start as f64),
            description,
            ..Var::REAL
        }
    }

    /// A fixed Enumeration parameter of the model's enumeration type `ty`.
    pub const fn enum_param(
        vr: u32,
        name: &'static str,
        ty: usize,
        start: i32,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            ty: VarType::Enumeration(ty),
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(start as f64),
            description,
            ..Var::REAL
        }
    }

    /// Builder: bounds `[min, max]` (inclusive, checked on every set).
    pub const fn range(mut self, min: f64, max: f64) -> Var {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// Builder: lower bound only.
    pub const fn min(mut self, min: f64) -> Var {
        self.min = Some(min);
        self
    }

    /// Builder: inclusive lower bound `>= min` (the XML's `min`, checked on every set).
    pub const fn ge(self, min: f64) -> Var {
        self.min(min)
    }

    /// Builder: strict lower bound `> min`: the XML's `min` (checked on every set) and, at
    /// initialization, `x > min` ([`crate::declare::check_parameters`]).
    pub const fn gt(mut self, min: f64) -> Var {
        self.min = Some(min);
        self.min_exclusive = true;
        self
    }

    /// Builder: inclusive upper bound `<= max` (the XML's `max`, checked on every set).
    pub const fn le(mut self, max: f64) -> Var {
        self.max = Some(max);
        self
    }

    /// Builder: strict upper bound `< max`: the XML's `max` and, at initialization, `x < max`.
    pub const fn lt(mut self, max: f64) -> Var {
        self.max = Some(max);
        self.max_exclusive = true;
        self
    }

    /// Builder: the unit (for templates that take none, such as an event indicator's).
    pub const fn unit(mut self, unit: &'static str) -> Var {
        self.unit = Some(unit);
        self
    }

    /// Builder: make a parameter tunable (settable at communication points).
    pub const fn tunable(mut self) -> Var {
        self.variability = Variability::Tunable;
        self
    }

    /// Builder: the inputs an output depends on directly (direct feedthrough), and the
    /// continuous states it (or a derivative) depends on.
    pub const fn depends(mut self, vrs: &'static [u32]) -> Var {
        self.depends_on = vrs;
        self
    }

    /// The time derivative `der(state)` of the continuous state `of`: a continuous local Real,
    /// calculated, computed by the layer from [`Model::derivatives`] when read.
    pub const fn derivative(
        vr: u32,
        name: &'static str,
        of: u32,
        unit: &'static str,
        description: &'static str,
    ) -> Var {
        Var {
            name,
            vr,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            unit: Some(unit),
            description,
            role: Role::Derivative { of },
            ..Var::REAL
        }
    }

    /// An event indicator: a continuous local Real (no unit), computed by the layer from
    /// [`Model::event_indicators`] when read.
    pub const fn event_indicator(vr: u32, name: &'static str, description: &'static str) -> Var {
        Var {
            name,
            vr,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            description,
            role: Role::EventIndicator,
            ..Var::REAL
        }
    }
}

/// A model-specific log category (`LogCategories/Category`).
#[derive(Clone, Copy, Debug)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// The fixed facts of a model that go into modelDescription.xml and the documentation.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub enum_types: &'static [EnumType],
    /// Model categories, in addition to the layer's standard ones.
    pub log_categories: &'static [LogCategory],
    pub default_start_time: f64,
    pub default_stop_time: f64,
    pub default_step_size: f64,
    /// HTML fragment (equations, conventions) for `documentation/index.html`.
    pub documentation_html: &'static str,
}

/// What a model can do beyond stepping, declared once: the XML writers of both versions and the
/// C entry points read it (a capability not declared is refused with a message).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// `maxOutputDerivativeOrder`: the highest order [`Model::output_derivative`] answers
    /// (0: `fmi2GetRealOutputDerivatives` / `fmi3GetOutputDerivatives` are refused).
    pub max_output_derivative_order: u32,
    /// `providesDirectionalDerivative` (FMI 2.0) / `providesDirectionalDerivatives` and
    /// `providesAdjointDerivatives` (FMI 3.0): [`Model::partial_derivative`] answers the
    /// Jacobian of the outputs with respect to the inputs.
    pub provides_directional_derivatives: bool,
    /// Model Exchange (`<ModelExchange>` in both versions' XML, `fmi2ModelExchange` /
    /// `fmi3InstantiateModelExchange`): the model answers the continuous-model methods of
    /// [`Model`] (states, derivatives, event indicators, event update). Its states are the
    /// `of`s of the table's [`Role::Derivative`] variables, its event indicators the
    /// [`Role::EventIndicator`] ones.
    pub model_exchange: bool,
}

impl Capabilities {
    /// Co-simulation stepping and FMU state only.
    pub const NONE: Capabilities = Capabilities {
        max_output_derivative_order: 0,
        provides_directional_derivatives: false,
        model_exchange: false,
    };
}

/// What an event update ([`Model::event_update`]) tells the master (FMI 2.0 `fmi2EventInfo`,
/// FMI 3.0 `fmi3UpdateDiscreteStates`' outputs).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EventUpdate {
    /// Another event iteration is needed at this instant (super-dense time).
    pub discrete_states_need_update: bool,
    /// The model cannot go on (a validity limit reached): the master ends the simulation.
    pub terminate_simulation: bool,
    /// The nominal values of the states changed.
    pub nominals_changed: bool,
    /// The values of the states changed (a reset): the master reads them again.
    pub values_changed: bool,
    /// The next time event, if any.
    pub next_event_time: Option<f64>,
}

/// What a completed integrator step ([`Model::completed_integrator_step`]) tells the master.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct StepEnd {
    /// The master enters event mode now (a step event).
    pub enter_event_mode: bool,
    /// The model cannot go on: the master ends the simulation.
    pub terminate_simulation: bool,
}

/// How a model call failed.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    /// `true`: the step could not be completed but the instance is intact (`fmi2Discard`);
    /// `false`: `fmi2Error`.
    pub discard: bool,
    pub message: String,
}

impl ModelError {
    /// An `fmi2Error` with a message.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError {
            discard: false,
            message: message.into(),
        }
    }

    /// An `fmi2Discard` with a message.
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError {
            discard: true,
            message: message.into(),
        }
    }
}

/// A co-simulation model. Implement this and call [`crate::export_fmi2!`] on the type.
///
/// The layer owns the [`Values`] store and all FMI rules (state machine, argument and
/// causality checks, finiteness and range checks on set, rollback on failure, FMU state);
/// the model owns its internal state and the equations.
///
/// The model's struct is cloned (no heap allocation should be needed: keep it to fixed-size
/// fields) before every step so that a failed step leaves nothing half-computed, and it is
/// serialized with serde for `fmi2SerializeFMUstate`.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    const INFO: ModelInfo;
    const VARIABLES: &'static [Var];
    /// What the model supports beyond stepping (none unless it says so).
    const CAPABILITIES: Capabilities = Capabilities::NONE;

    /// A model in its initial (not yet initialized) condition.
    fn new() -> Self;

    /// Where this model's GUID (FMI 2.0) and instantiation token (FMI 3.0) are kept once
    /// computed: a write-once `static` owned by the model type, so [`crate::xml::guid`] and
    /// [`crate::xml3::instantiation_token`] write and hash the modelDescription once per
    /// process instead of at every instantiation and FMU-state (de)serialization. The bytes
    /// are inline (no heap): nothing is left behind when the library is unloaded.
    /// Implement it as [`crate::guid_cell!`]`()`.
    fn guid_cell() -> &'static crate::xml::GuidCells;

    /// Validate the parameters, set the internal state from the parameters and start values,
    /// and compute every output at the start time `t0`. Called at
    /// `fmi2ExitInitializationMode`, and whenever a value is read in initialization mode after
    /// a value was set, so it must depend only on `v` and `t0` (idempotent).
    fn initialize(&mut self, v: &mut Values, t0: f64, log: &mut Log) -> Result<(), ModelError>;

    /// Recompute the outputs that depend directly on inputs (the `depends_on` of the table)
    /// after inputs or tunable parameters were set at communication point `t`.
    fn update_outputs(&mut self, v: &mut Values, t: f64, log: &mut Log) -> Result<(), ModelError> {
        let _ = (v, t, log);
        Ok(())
    }

    /// Advance from `t` to `t + h` with the inputs held, and leave every output describing
    /// time `t + h`. Must not allocate on the success path. The layer does not call
    /// [`Model::update_outputs`] before it when inputs were set since the last point (the step
    /// recomputes every output): the step reads the inputs from `v`, never outputs that only
    /// `update_outputs` would have brought up to date.
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError>;

    /// The `order`-th time derivative (`1 ..= CAPABILITIES.max_output_derivative_order`) of the
    /// Real output `vr` at the current time `t` (the end of the last step), with the inputs as
    /// they are set now. The layer has checked that `vr` is a Real output and the order in
    /// range; an output the model cannot differentiate is an error naming it.
    fn output_derivative(
        &self,
        v: &Values,
        t: f64,
        vr: u32,
        order: u32,
    ) -> Result<f64, ModelError> {
        let _ = (v, t, order);
        Err(ModelError::error(format!(
            "output {vr} has no time derivatives (maxOutputDerivativeOrder = 0)"
        )))
    }

    /// The partial derivative `d unknown / d known` at the current time `t`, with the values
    /// as they are now (the layer has checked both roles and brought the outputs up to date):
    /// in Co-Simulation of the Real output `unknown` with respect to the Real input `known`;
    /// under Model Exchange also of a derivative variable ([`Role::Derivative`]) and with
    /// respect to a continuous state. Exact (from the model's equations, never a finite
    /// difference); 0 where the unknown does not depend on the known. `&mut self` for the
    /// model's caches only: a partial derivative changes no state.
    fn partial_derivative(
        &mut self,
        v: &Values,
        t: f64,
        unknown: u32,
        known: u32,
    ) -> Result<f64, ModelError> {
        let _ = (v, t);
        Err(ModelError::error(format!(
            "no partial derivatives (d {unknown} / d {known}): providesDirectionalDerivative = false"
        )))
    }

    // ---------------------------------------------------------------- Model Exchange
    // (called only when CAPABILITIES.model_exchange; `x`, `dx`, `z`, `nominal` have exactly
    // as many elements as the table has derivative / event-indicator variables)

    /// The continuous states now, in the order of the table's derivative variables.
    fn continuous_states(&self, x: &mut [f64]) {
        x.fill(0.0);
    }

    /// Set the continuous states (the master's integrator moved them; all finite, checked).
    fn set_continuous_states(&mut self, x: &[f64]) {
        let _ = x;
    }

    /// The nominal magnitudes of the states (positive): what an integrator scales its error
    /// estimate with.
    fn nominals(&self, nominal: &mut [f64]) {
        nominal.fill(1.0);
    }

    /// The state derivatives at time `t`, the states and the values as they are now. Also
    /// read in Co-Simulation (the `der(...)` variables at the communication point).
    fn derivatives(&mut self, v: &Values, t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        let _ = (v, t, dx);
        Err(ModelError::error("the model has no continuous states"))
    }

    /// The event indicators at time `t` (a sign change between two points is a state event).
    fn event_indicators(&mut self, v: &Values, t: f64, z: &mut [f64]) -> Result<(), ModelError> {
        let _ = (v, t, z);
        Err(ModelError::error("the model has no event indicators"))
    }

    /// Write every output at time `t` from the states and the inputs as they are now
    /// (Model Exchange's outputs between events; discrete ones keep their values).
    fn continuous_outputs(&mut self, v: &mut Values, t: f64) -> Result<(), ModelError> {
        let _ = (v, t);
        Err(ModelError::error("the model has no continuous outputs"))
    }

    /// The event at time `t` (event mode, `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`):
    /// handle the time events due and the state events located, update the discrete states,
    /// reset continuous ones, leave every output at `t`; say what changed and when the next
    /// time event is. Also called once after initialization (the initial event).
    fn event_update(
        &mut self,
        v: &mut Values,
        t: f64,
        log: &mut Log,
    ) -> Result<EventUpdate, ModelError> {
        let _ = (v, t, log);
        Err(ModelError::error("the model has no events"))
    }

    /// After an integrator step accepted at `t` (`fmi2CompletedIntegratorStep`): validity
    /// checks, step events.
    fn completed_integrator_step(
        &mut self,
        v: &mut Values,
        t: f64,
        log: &mut Log,
    ) -> Result<StepEnd, ModelError> {
        let _ = (v, t, log);
        Ok(StepEnd::default())
    }
}

/// The value references of a table's continuous states, in order (the `of` of each
/// [`Role::Derivative`] variable), and of their derivatives.
pub fn states_of(vars: &[Var]) -> impl Iterator<Item = (u32, u32)> + '_ {
    vars.iter().filter_map(|v| match v.role {
        Role::Derivative { of } => Some((of, v.vr)),
        _ => None,
    })
}

/// The value references of a table's event indicators, in order.
pub fn event_indicators_of(vars: &[Var]) -> impl Iterator<Item = u32> + '_ {
    vars.iter()
        .filter(|v| v.role == Role::EventIndicator)
        .map(|v| v.vr)
}

/// The variable of a table with this name (the interface binds names, not value references).
pub fn find_var<'a>(vars: &'a [Var], name: &str) -> Option<&'a Var> {
    vars.iter().find(|v| v.name == name)
}

/// The body of [`Model::guid_cell`]:
/// `fn guid_cell() -> &'static fmi_cs::xml::GuidCells { fmi_cs::guid_cell!() }`.
#[macro_export]
macro_rules! guid_cell {
    () => {{
        static GUIDS: $crate::xml::GuidCells = $crate::xml::GuidCells::new();
        &GUIDS
    }};
}

/// The independent variable every FMI 3.0 model description lists (FMI 3.0 requires exactly
/// one): the instance's current time, read-only, added by the layer after the model's table.
pub const TIME: Var = Var {
    name: "time",
    causality: Causality::Independent,
    unit: Some("s"),
    description: "Simulation time (the end of the last completed step)",
    ..Var::REAL
};

/// The value reference of [`TIME`] in FMI 3.0: the first one after the model's table.
pub fn time_vr<M: Model>() -> u32 {
    M::VARIABLES.len() as u32
}
