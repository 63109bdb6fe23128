//! The FMI 3.0 Model Exchange entry points (FMI 3.0 section 3.2): event mode, the event
//! update, continuous-time mode, time, states, derivatives, event indicators, nominals and
//! their counts. Each checks its pointers and hands the call to the [`crate::Instance`] method
//! that holds the rule (instance/exchange.rs). On a co-simulation instance the event-mode
//! functions keep their co-simulation answer (`hasEventMode = false`); the others are refused
//! there with the reason.

use fmi_sys::fmi3::*;

use super::with3;
use crate::face::Face;
use crate::ffi::{array_in, array_out, status};
use crate::instance::{Interface, Status};
use crate::model::Model;

/// `fmi3EnterEventMode`: Model Exchange's; a co-simulation instance has no event mode.
///
/// # Safety
/// `c` may be any value (checked against the registry).
pub unsafe fn enter_event_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    const F: &str = "fmi3EnterEventMode";
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, F, |comp| match comp.inst.interface() {
            Interface::ModelExchange => status(comp.inst.enter_event_mode()),
            Interface::CoSimulation => status(no_event_mode(comp, F)),
        })
    }
}

/// The answer of an event-mode function to a co-simulation instance.
fn no_event_mode<M: Model>(comp: &mut crate::ffi::component::Component<M>, f: &str) -> Status {
    comp.inst.fail(format_args!(
        "{f}: not supported by {} in Co-Simulation: hasEventMode = false",
        M::INFO.model_identifier
    ))
}

/// `fmi3UpdateDiscreteStates`: the event update; the outputs are written on success only.
///
/// # Safety
/// `c` may be any value; the output pointers are NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: Model>(
    c: fmi3Instance,
    need_update: *mut u8,
    terminate: *mut u8,
    nominals_changed: *mut u8,
    values_changed: *mut u8,
    next_defined: *mut u8,
    next_time: *mut f64,
) -> fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, F, |comp| {
            if comp.inst.interface() == Interface::CoSimulation {
                return status(no_event_mode(comp, F));
            }
            for (p, what) in [
                (need_update, "discreteStatesNeedUpdate"),
                (terminate, "terminateSimulation"),
                (nominals_changed, "nominalsOfContinuousStatesChanged"),
                (values_changed, "valuesOfContinuousStatesChanged"),
                (next_defined, "nextEventTimeDefined"),
            ] {
                if p.is_null() {
                    return status(comp.inst.fail(format_args!("{F}: {what} is NULL")));
                }
            }
            if next_time.is_null() {
                return status(comp.inst.fail(format_args!("{F}: nextEventTime is NULL")));
            }
            match comp.inst.new_discrete_states() {
                Ok(u) => {
                    *need_update = u8::from(u.discrete_states_need_update);
                    *terminate = u8::from(u.terminate_simulation);
                    *nominals_changed = u8::from(u.nominals_changed);
                    *values_changed = u8::from(u.values_changed);
                    *next_defined = u8::from(u.next_event_time.is_some());
                    *next_time = u.next_event_time.unwrap_or(0.0);
                    status(Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}

/// `fmi3EnterContinuousTimeMode`.
///
/// # Safety
/// `c` may be any value (checked against the registry).
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi3Instance) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, "fmi3EnterContinuousTimeMode", |comp| {
            status(comp.inst.enter_continuous_time_mode())
        })
    }
}

/// `fmi3CompletedIntegratorStep`.
///
/// # Safety
/// `c` may be any value; the output pointers are NULL or writable.
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi3Instance,
    no_set_prior: u8,
    enter_event_mode: *mut u8,
    terminate_simulation: *mut u8,
) -> fmi3Status {
    const F: &str = "fmi3CompletedIntegratorStep";
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, F, |comp| {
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
                    *enter_event_mode = u8::from(e.enter_event_mode);
                    *terminate_simulation = u8::from(e.terminate_simulation);
                    status(Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}

/// `fmi3SetTime`.
///
/// # Safety
/// `c` may be any value (checked against the registry).
pub unsafe fn set_time<M: Model>(c: fmi3Instance, t: f64) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { with3::<M>(c, "fmi3SetTime", |comp| status(comp.inst.set_time(t))) }
}

/// `fmi3SetContinuousStates`.
///
/// # Safety
/// `c` may be any value; `x` is NULL or holds `n` values.
pub unsafe fn set_continuous_states<M: Model>(
    c: fmi3Instance,
    x: *const f64,
    n: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        array_in::<M>(
            Face::Fmi3,
            c,
            "fmi3SetContinuousStates",
            "continuousStates",
            x,
            n,
            |i, x| i.set_continuous_states(x),
        )
    }
}

/// A getter of a state-sized (or indicator-sized) array.
macro_rules! array_getter3 {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $what:literal, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` may be any value; the array is NULL or holds `n` writable values.
        pub unsafe fn $name<M: Model>(c: fmi3Instance, out: *mut f64, n: usize) -> fmi3Status {
            // SAFETY: forwarded contract.
            unsafe { array_out::<M>(Face::Fmi3, c, $fname, $what, out, n, |i, o| i.$method(o)) }
        }
    };
}

array_getter3!(
    /// `fmi3GetContinuousStateDerivatives`.
    get_continuous_state_derivatives, "fmi3GetContinuousStateDerivatives", "derivatives",
    get_derivatives
);
array_getter3!(
    /// `fmi3GetEventIndicators`.
    get_event_indicators, "fmi3GetEventIndicators", "eventIndicators", get_event_indicators
);
array_getter3!(
    /// `fmi3GetContinuousStates`.
    get_continuous_states, "fmi3GetContinuousStates", "continuousStates", get_continuous_states
);
array_getter3!(
    /// `fmi3GetNominalsOfContinuousStates`.
    get_nominals_of_continuous_states, "fmi3GetNominalsOfContinuousStates", "nominals",
    get_nominals
);

/// `fmi3GetNumberOfContinuousStates` / `fmi3GetNumberOfEventIndicators`.
///
/// # Safety
/// `c` may be any value; `n` is NULL or writable.
pub unsafe fn get_number_of<M: Model>(
    c: fmi3Instance,
    indicators: bool,
    n: *mut usize,
) -> fmi3Status {
    let f = if indicators {
        "fmi3GetNumberOfEventIndicators"
    } else {
        "fmi3GetNumberOfContinuousStates"
    };
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, f, |comp| {
            if n.is_null() {
                let what = if indicators {
                    "nEventIndicators"
                } else {
                    "nContinuousStates"
                };
                return status(comp.inst.fail(format_args!("{f}: {what} is NULL")));
            }
            let r = if indicators {
                comp.inst.number_of_event_indicators()
            } else {
                comp.inst.number_of_states()
            };
            match r {
                Ok(k) => {
                    *n = k;
                    status(Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}
