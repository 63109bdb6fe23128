//! The FMI 3.0 co-simulation entry points, generic over the model: the layer's second face.
//! [`crate::export_fmi3!`] emits the `#[no_mangle]` symbols in a model crate, each calling one
//! function here.
//!
//! Everything below the C signature is shared with FMI 2.0 ([`crate::abi`]): the registry of
//! live instances, the array and string checks, panic catching, FMU state handling, and the one
//! [`Instance`] that holds every rule of the state machine. An instance remembers the face it
//! was created through ([`Face::Fmi3`] here), so an FMI 2.0 function cannot address it.
//!
//! What FMI 3.0 adds and these FMUs do not support (event mode, intermediate update, early
//! return, clocks, configuration mode, derivatives, model exchange, scheduled execution) is
//! declared so in the XML ([`crate::xml3`]) and refused here with `fmi3Error` and a message
//! ([`unsupported`]). Booleans cross the boundary as bytes (`u8`), never as Rust `bool`, so a
//! byte other than 0 or 1 from a master is read as "true", not as undefined behaviour.

use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi3::*;

use crate::face::Face;
use crate::ffi::component::Component;
use crate::ffi::{c_str, orphan, panic_message, slice, slice_mut, status, with_face, ERROR};
use crate::instance::{Instance, Interface, Status};
use crate::log::{c_string, Log, LogStatus};
use crate::model::Model;

pub mod exchange;
pub mod unsupported;
pub mod values;

const FACE: Face = Face::Fmi3;

/// Run `f` on an FMI 3.0 component (see [`crate::ffi::with_face`]).
///
/// # Safety
/// `c` may be any value (checked against the registry).
pub(crate) unsafe fn with3<M: Model>(
    c: fmi3Instance,
    function: &str,
    f: impl FnOnce(&mut Component<M>) -> fmi3Status,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { with_face::<M>(FACE, c, function, f) }
}

/// `fmi3GetVersion`.
pub fn get_version() -> *const std::ffi::c_char {
    c"3.0".as_ptr()
}

struct SendPtr(*mut c_void);
// SAFETY: the instance environment is an opaque token of the master, only passed back to the
// master's own logger; FMI 3.0 allows an instance to be used from one thread at a time.
unsafe impl Send for SendPtr {}

type LogMessage = unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String);

fn c_logger(log_message: LogMessage, env: *mut c_void) -> crate::log::SinkFn {
    let env = SendPtr(env);
    Box::new(move |st, category, msg| {
        let st = match st {
            LogStatus::Ok => fmi3Status_fmi3OK,
            LogStatus::Warning => fmi3Status_fmi3Warning,
            LogStatus::Discard => fmi3Status_fmi3Discard,
            LogStatus::Error => fmi3Status_fmi3Error,
        };
        let cat = c_string(category);
        // FMI 3.0 messages are plain text (not a format string): passed as they are
        let msg = c_string(msg);
        let env = &env;
        // SAFETY: a logger given by the master at instantiation; strings NUL-terminated.
        unsafe { log_message(env.0, st, cat.as_ptr(), msg.as_ptr()) };
    })
}

/// `fmi3InstantiateCoSimulation`.
///
/// # Safety
/// Pointer arguments are NULL or valid as the FMI 3.0 standard requires.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: u8,
    logging_on: u8,
    event_mode_used: u8,
    _early_return_allowed: u8,
    _required_intermediate: *const fmi3ValueReference,
    n_required_intermediate: usize,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let refusal = if event_mode_used != 0 {
        Some(format!(
            "eventModeUsed = true, but {} has no event mode (hasEventMode = false)",
            M::INFO.model_identifier
        ))
    } else if n_required_intermediate > 0 {
        Some(format!(
            "{n_required_intermediate} requiredIntermediateVariables, but {} provides no \
             intermediate update (providesIntermediateUpdate = false)",
            M::INFO.model_identifier
        ))
    } else {
        None
    };
    // SAFETY: forwarded contract.
    unsafe {
        instantiate_in::<M>(
            Interface::CoSimulation,
            instance_name,
            token,
            resource_path,
            logging_on,
            env,
            log_message,
            refusal,
        )
    }
}

/// `fmi3InstantiateModelExchange` (a model that declares Model Exchange; others refuse).
///
/// # Safety
/// Pointer arguments are NULL or valid as the FMI 3.0 standard requires.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    _visible: u8,
    logging_on: u8,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    if !M::CAPABILITIES.model_exchange {
        // SAFETY: forwarded contract.
        return unsafe {
            unsupported::instantiate_other::<M>("fmi3InstantiateModelExchange", env, log_message)
        };
    }
    // SAFETY: forwarded contract.
    unsafe {
        instantiate_in::<M>(
            Interface::ModelExchange,
            instance_name,
            token,
            resource_path,
            logging_on,
            env,
            log_message,
            None,
        )
    }
}

/// What both instantiate functions check: the name, the token, the resource path, the
/// table; `refusal` is the interface's own reason to refuse, if any.
///
/// # Safety
/// Pointer arguments are NULL or valid as the FMI 3.0 standard requires.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate_in<M: Model>(
    interface: Interface,
    instance_name: fmi3String,
    token: fmi3String,
    resource_path: fmi3String,
    logging_on: u8,
    env: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    refusal: Option<String>,
) -> fmi3Instance {
    let f = match interface {
        Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        Interface::ModelExchange => "fmi3InstantiateModelExchange",
    };
    let r = catch_unwind(AssertUnwindSafe(|| -> fmi3Instance {
        // FMI 3.0: logMessage may be NULL (no logging); rejections then go to stderr
        let mut log = match log_message {
            Some(lm) => Log::callback(M::INFO.log_categories, c_logger(lm, env)),
            None => Log::silent(M::INFO.log_categories),
        };
        let has_logger = log_message.is_some();
        let mut reject = |msg: String| -> fmi3Instance {
            if has_logger {
                // whatever loggingOn says: "If a NULL pointer is returned, then instantiation
                // failed. In that case, the FMU must call logMessage with detailed
                // information about the reason" (2.3.1); there is no instance to be silent
                log.instantiation_error(format_args!("{f}: {msg}; no instance created"));
            } else {
                orphan(f, &format!("{msg}; no instance created"));
            }
            std::ptr::null_mut()
        };
        // SAFETY: NULL or NUL-terminated per the standard.
        let name = match unsafe { c_str(instance_name) } {
            Ok("") => return reject("instanceName is empty".into()),
            Ok(n) if crate::ffi::lifecycle::is_blank(n) => {
                return reject(format!("instanceName {}", crate::ffi::lifecycle::BLANK))
            }
            Ok(n) => n,
            Err(e) => return reject(format!("instanceName {e}")),
        };
        let ours = crate::xml3::instantiation_token::<M>();
        // SAFETY: NULL or NUL-terminated.
        match unsafe { c_str(token) } {
            Ok(t) if t == ours => {}
            Ok(t) => {
                return reject(format!(
                    "instantiationToken {t} does not match this FMU's {ours}"
                ))
            }
            Err(e) => return reject(format!("instantiationToken {e}")),
        }
        if !resource_path.is_null() {
            // SAFETY: NUL-terminated.
            if let Err(e) = unsafe { c_str(resource_path) } {
                return reject(format!("resourcePath {e}"));
            }
        }
        if let Some(why) = refusal {
            return reject(why);
        }
        if let Err(e) = Instance::<M>::check_table() {
            return reject(format!("the model's variable table is inconsistent: {e}"));
        }
        let inst = Instance::<M>::new_for(FACE, interface, name, log, logging_on != 0);
        crate::ffi::lifecycle::register(inst)
    }));
    r.unwrap_or_else(|p| {
        orphan(f, &format!("internal error: {}", panic_message(&*p)));
        std::ptr::null_mut()
    })
}

/// `fmi3FreeInstance`.
///
/// # Safety
/// `c` may be any value (checked against the registry).
pub unsafe fn free_instance<M: Model>(c: fmi3Instance) {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::lifecycle::free_instance_in::<M>(FACE, c) }
}

/// `fmi3SetDebugLogging`.
///
/// # Safety
/// `c` may be any value; `categories` is NULL or holds `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi3Instance,
    on: u8,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::lifecycle::set_debug_logging_in::<M>(FACE, c, on != 0, n, categories) }
}

/// `fmi3EnterInitializationMode`: the experiment and the change of state in one call.
///
/// # Safety
/// `c` may be any value.
pub unsafe fn enter_initialization_mode<M: Model>(
    c: fmi3Instance,
    tolerance_defined: u8,
    tolerance: f64,
    start: f64,
    stop_defined: u8,
    stop: f64,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, "fmi3EnterInitializationMode", |comp| {
            let tol = (tolerance_defined != 0).then_some(tolerance);
            let stop = (stop_defined != 0).then_some(stop);
            status(comp.inst.enter_initialization_mode_with(tol, start, stop))
        })
    }
}

/// An entry point that takes only the instance and calls one [`Instance`] method.
macro_rules! simple3 {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` may be any value (checked against the registry).
        pub unsafe fn $name<M: Model>(c: fmi3Instance) -> fmi3Status {
            // SAFETY: forwarded contract.
            unsafe { with3::<M>(c, $fname, |comp| status(comp.inst.$method())) }
        }
    };
}

simple3!(
    /// `fmi3ExitInitializationMode` (Co-Simulation: to step mode, event mode is never used;
    /// Model Exchange: to event mode).
    exit_initialization_mode, "fmi3ExitInitializationMode", exit_initialization_mode
);
simple3!(
    /// `fmi3Terminate`.
    terminate, "fmi3Terminate", terminate
);
simple3!(
    /// `fmi3Reset`.
    reset, "fmi3Reset", reset
);

/// `fmi3DoStep`. These FMUs never need event handling and never return early; after a
/// discarded step `terminateSimulation` is true and `lastSuccessfulTime` is the start of the
/// step (the instance was rolled back to it).
///
/// # Safety
/// `c` may be any value; the output pointers are NULL or writable.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Model>(
    c: fmi3Instance,
    t: f64,
    h: f64,
    _no_set_prior: u8,
    event_handling_needed: *mut u8,
    terminate_simulation: *mut u8,
    early_return: *mut u8,
    last_successful_time: *mut f64,
) -> fmi3Status {
    const F: &str = "fmi3DoStep";
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, F, |comp| {
            for (p, what) in [
                (event_handling_needed, "eventHandlingNeeded"),
                (terminate_simulation, "terminateSimulation"),
                (early_return, "earlyReturn"),
            ] {
                if p.is_null() {
                    return status(comp.inst.fail(format_args!("{F}: {what} is NULL")));
                }
            }
            if last_successful_time.is_null() {
                return status(
                    comp.inst
                        .fail(format_args!("{F}: lastSuccessfulTime is NULL")),
                );
            }
            let s = comp.inst.do_step(t, h);
            let (terminate, last) = comp.inst.step_outcome();
            *event_handling_needed = 0;
            *terminate_simulation = u8::from(terminate);
            *early_return = 0;
            *last_successful_time = last;
            status(s)
        })
    }
}

/// `fmi3GetFMUState`.
///
/// # Safety
/// `c` may be any value; `state` is NULL or points to an `fmi3FMUState`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::fmu_state::get_fmu_state_in::<M>(FACE, c, state) }
}

/// `fmi3SetFMUState`.
///
/// # Safety
/// `c` may be any value.
pub unsafe fn set_fmu_state<M: Model>(c: fmi3Instance, state: fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::fmu_state::set_fmu_state_in::<M>(FACE, c, state) }
}

/// `fmi3FreeFMUState`.
///
/// # Safety
/// `c` may be any value; `state` is NULL or points to an `fmi3FMUState`.
pub unsafe fn free_fmu_state<M: Model>(c: fmi3Instance, state: *mut fmi3FMUState) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::fmu_state::free_fmu_state_in::<M>(FACE, c, state) }
}

/// `fmi3SerializedFMUStateSize`.
///
/// # Safety
/// `c` may be any value; `size` is NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::fmu_state::serialized_fmu_state_size_in::<M>(FACE, c, state, size) }
}

/// `fmi3SerializeFMUState`.
///
/// # Safety
/// `c` may be any value; `bytes` is NULL or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi3Instance,
    state: fmi3FMUState,
    bytes: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::fmu_state::serialize_fmu_state_in::<M>(FACE, c, state, bytes, size) }
}

/// `fmi3DeserializeFMUState`.
///
/// # Safety
/// `c` may be any value; `bytes` is NULL or holds `size` bytes; `state` is NULL or points to
/// an `fmi3FMUState`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi3Instance,
    bytes: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe { crate::ffi::fmu_state::deserialize_fmu_state_in::<M>(FACE, c, bytes, size, state) }
}

/// Check the arrays of a getter (`nValues` must equal `nValueReferences`: every variable is a
/// scalar) and hand them to `get`.
///
/// # Safety
/// `c` may be any value; `vr` holds `nvr` elements and `value` `n_values`, or they are NULL.
pub(crate) unsafe fn get_array<M: Model, T>(
    c: fmi3Instance,
    function: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *mut T,
    n_values: usize,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Status,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, function, |comp| {
            let inst = &mut comp.inst;
            let (Some(vrs), Some(out)) = (
                slice(inst, function, "valueReferences", vr, nvr),
                slice_mut(inst, function, "values", value, n_values),
            ) else {
                return ERROR;
            };
            status(get(inst, vrs, out))
        })
    }
}

/// Check the arrays of a setter and hand them to `set` (as [`get_array`]).
///
/// # Safety
/// As [`get_array`].
pub(crate) unsafe fn set_array<M: Model, T>(
    c: fmi3Instance,
    function: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    value: *const T,
    n_values: usize,
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> Status,
) -> fmi3Status {
    // SAFETY: forwarded contract.
    unsafe {
        with3::<M>(c, function, |comp| {
            let inst = &mut comp.inst;
            let (Some(vrs), Some(vals)) = (
                slice(inst, function, "valueReferences", vr, nvr),
                slice(inst, function, "values", value, n_values),
            ) else {
                return ERROR;
            };
            status(set(inst, vrs, vals))
        })
    }
}
