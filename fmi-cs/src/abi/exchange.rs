//! The FMI 2.0 Model Exchange entry points (FMI 2.0 section 3.2): event mode, continuous-time
//! mode, time, states, derivatives, event indicators, nominals. Each checks its pointers and
//! hands the call to the [`crate::Instance`] method that holds the rule
//! (instance/exchange.rs); a co-simulation instance is refused there, with the reason.

use fmi_sys::fmi2::*;

use super::{status, with};
use crate::face::Face;
use crate::ffi::{array_in, array_out};

const FACE: Face = Face::Fmi2;
use crate::model::Model;

simple!(
    /// `fmi2EnterEventMode`.
    enter_event_mode, "fmi2EnterEventMode", enter_event_mode
);
simple!(
    /// `fmi2EnterContinuousTimeMode`.
    enter_continuous_time_mode, "fmi2EnterContinuousTimeMode", enter_continuous_time_mode
);

/// `fmi2NewDiscreteStates`: the event update; `eventInfo` is written on success only.
///
/// # Safety
/// `c` may be any value (checked); `info` is NULL or writable.
pub unsafe fn new_discrete_states<M: Model>(
    c: fmi2Component,
    info: *mut fmi2EventInfo,
) -> fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if info.is_null() {
                return status(comp.inst.fail(format_args!("{F}: fmi2eventInfo is NULL")));
            }
            match comp.inst.new_discrete_states() {
                Ok(u) => {
                    *info = fmi2EventInfo {
                        newDiscreteStatesNeeded: fmi2Boolean::from(u.discrete_states_need_update),
                        terminateSimulation: fmi2Boolean::from(u.terminate_simulation),
                        nominalsOfContinuousStatesChanged: fmi2Boolean::from(u.nominals_changed),
                        valuesOfContinuousStatesChanged: fmi2Boolean::from(u.values_changed),
                        nextEventTimeDefined: fmi2Boolean::from(u.next_event_time.is_some()),
                        nextEventTime: u.next_event_time.unwrap_or(0.0),
                    };
                    status(crate::instance::Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}

/// `fmi2CompletedIntegratorStep`.
///
/// # Safety
/// `c` may be any value (checked); the output pointers are NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    no_set_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2CompletedIntegratorStep";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            for (p, what) in [
                (enter_event_mode, "enterEventMode"),
                (terminate_simulation, "terminateSimulation"),
            ] {
                if p.is_null() {
                    return status(comp.inst.fail(format_args!("{F}: {what} is NULL")));
                }
            }
            match comp.inst.completed_integrator_step(no_set_prior != 0) {
                Ok(e) => {
                    *enter_event_mode = fmi2Boolean::from(e.enter_event_mode);
                    *terminate_simulation = fmi2Boolean::from(e.terminate_simulation);
                    status(crate::instance::Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}

/// `fmi2SetTime`.
///
/// # Safety
/// `c` may be any value (checked).
pub unsafe fn set_time<M: Model>(c: fmi2Component, t: fmi2Real) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with::<M>(c, "fmi2SetTime", |comp| status(comp.inst.set_time(t))) }
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
/// `c` may be any value (checked); `x` is NULL or holds `nx` values.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi2Component,
    x: *const fmi2Real,
    nx: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        array_in::<M>(FACE, c, "fmi2SetContinuousStates", "x", x, nx, |i, x| {
            i.set_continuous_states(x)
        })
    }
}

/// A getter of a state-sized (or indicator-sized) array: checks the pointer, hands the
/// array to `get`.
macro_rules! array_getter {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $what:literal, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` may be any value (checked); the array is NULL or holds `n` writable values.
        pub unsafe fn $name<M: Model>(c: fmi2Component, out: *mut fmi2Real, n: usize) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe { array_out::<M>(FACE, c, $fname, $what, out, n, |i, o| i.$method(o)) }
        }
    };
}

array_getter!(
    /// `fmi2GetDerivatives`.
    get_derivatives, "fmi2GetDerivatives", "derivatives", get_derivatives
);
array_getter!(
    /// `fmi2GetEventIndicators`.
    get_event_indicators, "fmi2GetEventIndicators", "eventIndicators", get_event_indicators
);
array_getter!(
    /// `fmi2GetContinuousStates`.
    get_continuous_states, "fmi2GetContinuousStates", "x", get_continuous_states
);
array_getter!(
    /// `fmi2GetNominalsOfContinuousStates`.
    get_nominals_of_continuous_states, "fmi2GetNominalsOfContinuousStates", "x_nominal",
    get_nominals
);
