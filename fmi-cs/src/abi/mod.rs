//! The FMI 2.0 C entry points, generic over the model. [`crate::export_fmi2!`] emits the
//! `#[no_mangle]` symbols in a model crate, each calling one function here.
//!
//! Every function: checks the component against the registry of live instances
//! ([`crate::ffi::component`]: never dereferenced unless live), checks array and string
//! arguments (NULL arrays with `nvr > 0` are errors), catches panics (a panic never crosses
//! the C boundary: it becomes `fmi2Error` and the instance enters the error state), and hands
//! the call to [`crate::Instance`], which holds every FMI rule.
//!
//! One file per group of functions: [`lifecycle`] (instantiate, free, setup, initialization,
//! terminate, reset, debug logging), [`values`] (get/set), [`step`] (doStep, cancelStep,
//! status queries), [`fmu_state`] (get/set/free/serialize/deserialize FMU state),
//! [`exchange`] (Model Exchange), [`unsupported`] (input derivatives). What FMI 3.0 shares with them (the component handle, panic
//! catching, array and string checks, the shared rules) is in [`crate::ffi`].

use fmi_sys::fmi2::*;

use crate::face::Face;
use crate::model::Model;

/// An entry point that takes only the component and calls one [`Instance`] method.
macro_rules! simple {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` may be any value (checked, see [`crate::ffi::component`]).
        pub unsafe fn $name<M: Model>(c: fmi2Component) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe { super::with::<M>(c, $fname, |comp| super::status(comp.inst.$method())) }
        }
    };
}

pub mod exchange;
pub mod fmu_state;
pub mod lifecycle;
pub mod step;
pub mod unsupported;
pub mod values;

pub use crate::ffi::component::Component;
pub use exchange::{
    completed_integrator_step, enter_continuous_time_mode, enter_event_mode, get_continuous_states,
    get_derivatives, get_event_indicators, get_nominals_of_continuous_states, new_discrete_states,
    set_continuous_states, set_time,
};
pub use fmu_state::{
    deserialize_fmu_state, free_fmu_state, get_fmu_state, serialize_fmu_state,
    serialized_fmu_state_size, set_fmu_state,
};
pub use lifecycle::{
    enter_initialization_mode, exit_initialization_mode, free_instance, get_types_platform,
    get_version, instantiate, reset, set_debug_logging, setup_experiment, terminate,
};
pub use step::{
    cancel_step, do_step, get_boolean_status, get_integer_status, get_real_status, get_status,
    get_string_status,
};
pub use unsupported::set_real_input_derivatives;
pub use values::{
    get_boolean, get_directional_derivative, get_integer, get_real, get_real_output_derivatives,
    get_string, set_boolean, set_integer, set_real, set_string,
};

pub(crate) use crate::ffi::{
    c_str, orphan, panic_message, slice, slice_mut, status, with_face, ERROR,
};

/// Run `f` on an FMI 2.0 component, catching panics ([`with_face`]).
///
/// # Safety
/// As [`with_face`].
pub(crate) unsafe fn with<M: Model>(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Component<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with_face::<M>(Face::Fmi2, c, function, f) }
}
