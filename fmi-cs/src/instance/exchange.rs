//! Model Exchange: event mode, continuous-time mode, time and states set by the master's
//! integrator, derivatives, event indicators, nominals, the event update (FMI 2.0 chapter 3,
//! FMI 3.0 section 3.2). The model answers through the continuous-model methods of [`Model`];
//! every rule of the standard is here, the C entry points only check pointers.

use super::*;
use crate::model::{EventUpdate, Role, StepEnd};

/// The Model Exchange facts of a table, derived once at instantiation: which value
/// references are the states, the derivatives and the event indicators, and the scratch the
/// lazily computed variables are filled from (no allocation after instantiation).
pub(crate) struct MeTables {
    /// The states' value references, in the order of the derivative variables.
    pub(crate) states: Box<[u32]>,
    /// The derivatives' value references (`der(state)`), in the same order.
    pub(crate) derivatives: Box<[u32]>,
    /// The event indicators' value references, in table order.
    pub(crate) indicators: Box<[u32]>,
    /// Per value reference: computed on demand (a derivative or an event indicator).
    lazy: Box<[bool]>,
    scratch_dx: Box<[f64]>,
    scratch_z: Box<[f64]>,
}

impl MeTables {
    pub(crate) fn of(vars: &[Var]) -> Self {
        let (states, derivatives): (Vec<u32>, Vec<u32>) = crate::model::states_of(vars).unzip();
        let indicators: Vec<u32> = crate::model::event_indicators_of(vars).collect();
        MeTables {
            scratch_dx: vec![0.0; states.len()].into_boxed_slice(),
            scratch_z: vec![0.0; indicators.len()].into_boxed_slice(),
            states: states.into_boxed_slice(),
            derivatives: derivatives.into_boxed_slice(),
            indicators: indicators.into_boxed_slice(),
            lazy: vars.iter().map(|v| v.role != Role::Plain).collect(),
        }
    }

    /// Whether `vr` is computed when read.
    #[inline]
    pub(crate) fn is_lazy(&self, vr: u32) -> bool {
        self.lazy.get(vr as usize).copied().unwrap_or(false)
    }

    /// The number of continuous states.
    pub(crate) fn n_states(&self) -> usize {
        self.states.len()
    }

    /// The number of event indicators.
    pub(crate) fn n_indicators(&self) -> usize {
        self.indicators.len()
    }
}

/// Why a Model Exchange function cannot address a co-simulation instance.
fn not_model_exchange(function: &str) -> String {
    format!(
        "{function}: the instance was instantiated for Co-Simulation; this function belongs \
         to Model Exchange"
    )
}

impl<M: Model> Instance<M> {
    /// The time the model computes at: Model Exchange's set time, Co-Simulation's own clock.
    pub(super) fn model_now(&self) -> f64 {
        match self.interface {
            Interface::ModelExchange => self.time,
            Interface::CoSimulation => self.model_time,
        }
    }

    /// The checks of every Model Exchange function: an ME instance, a state that allows it.
    fn me_call(&mut self, function: &str, phases: &[Phase]) -> Result<(), Status> {
        if self.interface != Interface::ModelExchange {
            let msg = not_model_exchange(function);
            return Err(self.fail(format_args!("{msg}")));
        }
        self.allowed(function, phases)
    }

    /// The checks of a state-sized array argument: `n` must be `expected`.
    fn check_len(
        &mut self,
        function: &str,
        what: &str,
        n: usize,
        expected: usize,
    ) -> Result<(), Status> {
        if n == expected {
            Ok(())
        } else {
            Err(self.fail(format_args!(
                "{function}: {what} = {n}, but the model has {expected}"
            )))
        }
    }

    /// Fill the lazily computed variables (derivatives, event indicators) from the model, at
    /// the current time, states and values (a get asked for one of them). A non-finite value
    /// is an error naming it; nothing is written then.
    pub(super) fn fill_lazy(&mut self, function: &str) -> Result<(), Status> {
        if !matches!(
            self.phase,
            Phase::InitializationMode
                | Phase::EventMode
                | Phase::ContinuousTimeMode
                | Phase::StepComplete
                | Phase::StepFailed
                | Phase::Terminated
        ) {
            return Ok(()); // before initialization, or after an error: the values as they are
        }
        let t = self.model_now();
        let mut dx = std::mem::take(&mut self.me.scratch_dx);
        let mut z = std::mem::take(&mut self.me.scratch_z);
        let r = self.compute_lazy(t, &mut dx, &mut z);
        let r = match r {
            Ok(()) => {
                for (&vr, &d) in self.me.derivatives.iter().zip(dx.iter()) {
                    self.values.set_raw(vr, d);
                }
                for (&vr, &zi) in self.me.indicators.iter().zip(z.iter()) {
                    self.values.set_raw(vr, zi);
                }
                Ok(())
            }
            // a numerical failure (a non-finite derivative): as fmi2GetDerivatives answers it,
            // fmi2Discard, the instance usable
            Err(e) if e.discard => {
                self.log.discard(format_args!("{function}: {}", e.message));
                Err(Status::Discard)
            }
            Err(e) => Err(self.fail(format_args!("{function}: {}", e.message))),
        };
        self.me.scratch_dx = dx;
        self.me.scratch_z = z;
        r
    }

    /// The derivatives and event indicators at `t`, each checked finite.
    fn compute_lazy(&mut self, t: f64, dx: &mut [f64], z: &mut [f64]) -> Result<(), ModelError> {
        let what = || format!("the derivatives at t = {t}");
        if !dx.is_empty() {
            self.guarded(&what, |m, v, _| m.derivatives(v, t, dx))?;
            self.first_non_finite_in(dx, &self.me.derivatives)?;
        }
        if !z.is_empty() {
            self.guarded(&what, |m, v, _| m.event_indicators(v, t, z))?;
            self.first_non_finite_in(z, &self.me.indicators)?;
        }
        Ok(())
    }

    /// An error naming the first non-finite value of `xs` (the variables `vrs`).
    fn first_non_finite_in(&self, xs: &[f64], vrs: &[u32]) -> Result<(), ModelError> {
        match xs.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(i) => {
                let name = M::VARIABLES[vrs[i] as usize].name;
                Err(ModelError::discard(format!(
                    "{name} = {} at t = {} is not finite",
                    xs[i],
                    self.model_now()
                )))
            }
        }
    }

    /// Exit of initialization under Model Exchange: to event mode (FMI 2.0 3.2.3, FMI 3.0).
    pub(super) fn enter_initial_event_mode(&mut self) {
        self.phase = Phase::EventMode;
        self.time = self.start_time;
        self.model_time = self.start_time;
        self.last_successful_time = self.start_time;
    }

    /// `fmi2EnterEventMode` / `fmi3EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Status {
        let f = self.face.me_names().enter_event_mode;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.me_call(f, allowed::enter_event_mode(self.face)) {
            return s;
        }
        self.phase = Phase::EventMode;
        Status::Ok
    }

    /// `fmi2NewDiscreteStates` / `fmi3UpdateDiscreteStates`: the model's event update at the
    /// current time, as one transaction (a failed update changes nothing).
    pub fn new_discrete_states(&mut self) -> Result<EventUpdate, Status> {
        let f = self.face.me_names().new_discrete_states;
        self.trace(format_args!("{f}()"));
        self.me_call(f, allowed::EVENT)?;
        let t = self.time;
        let mut out = EventUpdate::default();
        let r = self.run_model(
            || format!("the event update at t = {t}"),
            |m, v, log| {
                out = m.event_update(v, t, log)?;
                Ok(())
            },
        );
        match r {
            Ok(()) => {
                if let Some(te) = out.next_event_time {
                    if !(te.is_finite() && te > t) {
                        // a model bug: said plainly rather than handed to the master
                        return Err(self.fail(format_args!(
                            "{f}: the model's next time event {te} is not a finite time after t = {t}"
                        )));
                    }
                }
                Ok(out)
            }
            Err(e) => Err(self.fail(format_args!("{f}: {}", e.message))),
        }
    }

    /// `fmi2EnterContinuousTimeMode` / `fmi3EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Status {
        let f = self.face.me_names().enter_continuous_time_mode;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.me_call(f, allowed::EVENT) {
            return s;
        }
        self.phase = Phase::ContinuousTimeMode;
        Status::Ok
    }

    /// `fmi2CompletedIntegratorStep` / `fmi3CompletedIntegratorStep`: the model's checks
    /// after an accepted integrator step (validity limits: `terminate_simulation`).
    pub fn completed_integrator_step(&mut self, no_set_prior: bool) -> Result<StepEnd, Status> {
        let f = self.face.me_names().completed_integrator_step;
        if self.log.calls_enabled() {
            self.trace(format_args!(
                "{f}(noSetFMUStatePriorToCurrentPoint={no_set_prior})"
            ));
        }
        self.me_call(f, allowed::CONTINUOUS)?;
        let t = self.time;
        let mut out = StepEnd::default();
        let r = self.run_model(
            || format!("the completed integrator step at t = {t}"),
            |m, v, log| {
                m.continuous_outputs(v, t)?;
                out = m.completed_integrator_step(v, t, log)?;
                Ok(())
            },
        );
        match r {
            Ok(()) => {
                self.last_successful_time = t;
                Ok(out)
            }
            Err(e) => Err(self.fail(format_args!("{f}: {}", e.message))),
        }
    }

    /// `fmi2SetTime` / `fmi3SetTime`.
    pub fn set_time(&mut self, t: f64) -> Status {
        let f = self.face.me_names().set_time;
        if self.log.calls_enabled() {
            self.trace(format_args!("{f}(time={t})"));
        }
        if let Err(s) = self.me_call(f, allowed::SET_TIME) {
            return s;
        }
        if !t.is_finite() {
            return self.fail(format_args!("{f}: time = {t} is not finite"));
        }
        if t < self.start_time {
            let t0 = self.start_time;
            return self.fail(format_args!(
                "{f}: time = {t} is before the start time {t0}"
            ));
        }
        if t.to_bits() != self.time.to_bits() {
            self.time = t;
            self.model_time = t;
            self.dirty = true;
        }
        Status::Ok
    }

    /// `fmi2SetContinuousStates` / `fmi3SetContinuousStates`: every value finite.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Status {
        let f = self.face.me_names().set_continuous_states;
        if self.log.calls_enabled() {
            self.trace(format_args!("{f}(x={x:?})"));
        }
        if let Err(s) = self.me_call(f, allowed::CONTINUOUS) {
            return s;
        }
        let n = self.me.n_states();
        if let Err(s) = self.check_len(f, self.face.me_names().nx, x.len(), n) {
            return s;
        }
        if let Some(i) = x.iter().position(|xi| !xi.is_finite()) {
            let name = M::VARIABLES[self.me.states[i] as usize].name;
            return self.fail(format_args!(
                "{f}: x[{i}] ({name}) = {} is not finite; no state set",
                x[i]
            ));
        }
        let r = self.guarded(&|| "setting the continuous states".into(), |m, _, _| {
            m.set_continuous_states(x);
            Ok(())
        });
        if let Err(e) = r {
            return self.fail(format_args!("{f}: {}", e.message));
        }
        self.dirty = true;
        Status::Ok
    }

    /// `fmi2GetDerivatives` / `fmi3GetContinuousStateDerivatives`. A non-finite derivative
    /// is `Discard` (FMI 2.0 2.1.3: the integrator may retry with a smaller step).
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Status {
        let names = self.face.me_names();
        let f = names.get_derivatives;
        self.trace(format_args!("{f}()"));
        let phases = match self.face {
            Face::Fmi2 => allowed::GET_DERIVATIVES_2,
            Face::Fmi3 => allowed::GET_STATES,
        };
        if let Err(s) = self.me_call(f, phases) {
            return s;
        }
        let n = self.me.n_states();
        if let Err(s) = self.check_len(f, names.nx, dx.len(), n) {
            return s;
        }
        if let Err(s) = self.refresh(f) {
            return s;
        }
        let t = self.time;
        let r = self
            .guarded(&|| format!("the derivatives at t = {t}"), |m, v, _| {
                m.derivatives(v, t, dx)
            })
            .and_then(|()| self.first_non_finite_in(dx, &self.me.derivatives));
        self.model_answer(f, r)
    }

    /// `fmi2GetEventIndicators` / `fmi3GetEventIndicators`.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Status {
        let names = self.face.me_names();
        let f = names.get_event_indicators;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.me_call(f, allowed::GET_STATES) {
            return s;
        }
        let n = self.me.n_indicators();
        if let Err(s) = self.check_len(f, names.ni, z.len(), n) {
            return s;
        }
        if let Err(s) = self.refresh(f) {
            return s;
        }
        let t = self.time;
        let r = self
            .guarded(&|| format!("the event indicators at t = {t}"), |m, v, _| {
                m.event_indicators(v, t, z)
            })
            .and_then(|()| self.first_non_finite_in(z, &self.me.indicators));
        self.model_answer(f, r)
    }

    /// A model's answer as a status: a discard is logged and returned (the instance stays
    /// usable), an error is one.
    fn model_answer(&mut self, function: &str, r: Result<(), ModelError>) -> Status {
        match r {
            Ok(()) => Status::Ok,
            Err(e) if e.discard => {
                self.log.discard(format_args!("{function}: {}", e.message));
                Status::Discard
            }
            Err(e) => self.fail(format_args!("{function}: {}", e.message)),
        }
    }

    /// `fmi2GetContinuousStates` / `fmi3GetContinuousStates`.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Status {
        let names = self.face.me_names();
        let f = names.get_continuous_states;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.me_call(f, allowed::GET_STATES) {
            return s;
        }
        let n = self.me.n_states();
        if let Err(s) = self.check_len(f, names.nx, x.len(), n) {
            return s;
        }
        if let Err(s) = self.refresh(f) {
            return s;
        }
        let r = self.guarded(&|| "reading the continuous states".into(), |m, _, _| {
            m.continuous_states(x);
            Ok(())
        });
        self.model_answer(f, r)
    }

    /// `fmi2GetNominalsOfContinuousStates` / `fmi3GetNominalsOfContinuousStates`.
    pub fn get_nominals(&mut self, nominal: &mut [f64]) -> Status {
        let names = self.face.me_names();
        let f = names.get_nominals;
        self.trace(format_args!("{f}()"));
        let phases = match self.face {
            Face::Fmi2 => allowed::GET_NOMINALS_2,
            Face::Fmi3 => allowed::GET_STATES,
        };
        if let Err(s) = self.me_call(f, phases) {
            return s;
        }
        let n = self.me.n_states();
        if let Err(s) = self.check_len(f, names.nx, nominal.len(), n) {
            return s;
        }
        let r = self.guarded(&|| "the nominal values of the states".into(), |m, _, _| {
            m.nominals(nominal);
            Ok(())
        });
        let r = r.and_then(
            |()| match nominal.iter().position(|x| !(x.is_finite() && *x > 0.0)) {
                None => Ok(()),
                Some(i) => Err(ModelError::error(format!(
                    "the nominal value {} of {} is not finite and > 0",
                    nominal[i],
                    M::VARIABLES[self.me.states[i] as usize].name
                ))),
            },
        );
        self.model_answer(f, r)
    }

    /// `fmi3GetNumberOfContinuousStates`.
    pub fn number_of_states(&mut self) -> Result<usize, Status> {
        self.me_call("fmi3GetNumberOfContinuousStates", allowed::ANY)?;
        Ok(self.me.n_states())
    }

    /// `fmi3GetNumberOfEventIndicators`.
    pub fn number_of_event_indicators(&mut self) -> Result<usize, Status> {
        self.me_call("fmi3GetNumberOfEventIndicators", allowed::ANY)?;
        Ok(self.me.n_indicators())
    }
}
