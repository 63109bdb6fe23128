//! The life of an instance: `fmi2GetTypesPlatform`, `fmi2GetVersion`, `fmi2Instantiate`,
//! `fmi2FreeInstance`, `fmi2SetDebugLogging`, `fmi2SetupExperiment`, enter/exit
//! initialization mode, `fmi2Terminate`, `fmi2Reset`.

use std::ffi::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use super::{c_str, orphan, panic_message, status, with};
use crate::face::Face;
use crate::ffi::lifecycle::{free_instance_in, is_blank, register, set_debug_logging_in, BLANK};
use crate::instance::{Instance, Interface};
use crate::log::{c_string, Log, LogStatus};
use crate::model::Model;

struct SendPtr(*mut c_void);
// SAFETY: the component environment is an opaque token of the master, only passed back to
// the master's own logger; FMI 2.0 allows instances to be used from any one thread at a time.
unsafe impl Send for SendPtr {}

type LoggerFn = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

fn c_logger(logger: LoggerFn, env: *mut c_void, name: &str) -> crate::log::SinkFn {
    let env = SendPtr(env);
    let name = c_string(name);
    Box::new(move |st, category, msg| {
        let st = match st {
            LogStatus::Ok => fmi2Status_fmi2OK,
            LogStatus::Warning => fmi2Status_fmi2Warning,
            LogStatus::Discard => fmi2Status_fmi2Discard,
            LogStatus::Error => fmi2Status_fmi2Error,
        };
        let cat = c_string(category);
        // The message is the format string: escape '%' so a formatting logger prints it as is.
        let msg = c_string(&msg.replace('%', "%%"));
        let env = &env;
        // SAFETY: a logger given by the master in fmi2Instantiate; all strings NUL-terminated.
        unsafe { logger(env.0, name.as_ptr(), st, cat.as_ptr(), msg.as_ptr()) };
    })
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointer arguments are NULL or valid as the FMI 2.0 standard requires.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    const F: &str = "fmi2Instantiate";
    let r = catch_unwind(AssertUnwindSafe(|| -> fmi2Component {
        if functions.is_null() {
            orphan(F, "the callback functions are NULL");
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, and points to the master's struct per the standard; copied.
        let cb = unsafe { std::ptr::read(functions) };
        let Some(logger) = cb.logger else {
            orphan(
                F,
                "the callback functions have no logger (functions->logger is NULL)",
            );
            return std::ptr::null_mut();
        };
        // SAFETY: NULL or NUL-terminated per the standard.
        let name = match unsafe { c_str(instance_name) } {
            Ok("") => Err("is empty"),
            Ok(n) if is_blank(n) => Err(BLANK),
            r => r,
        };
        let log_name = name.unwrap_or("?");
        let mut log = Log::callback(
            M::INFO.log_categories,
            c_logger(logger, cb.componentEnvironment, log_name),
        );
        let mut reject = |msg: String| -> fmi2Component {
            log.instantiation_error(format_args!("{F}: {msg}; no instance created"));
            std::ptr::null_mut()
        };
        let name = match name {
            Ok(n) => n,
            Err(e) => return reject(format!("instanceName {e}")),
        };
        let interface = match fmu_type {
            t if t == fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
            t if t == fmi2Type_fmi2ModelExchange && M::CAPABILITIES.model_exchange => {
                Interface::ModelExchange
            }
            t if t == fmi2Type_fmi2ModelExchange => {
                return reject(format!(
                    "fmuType = fmi2ModelExchange: {} supports co-simulation \
                     (fmi2CoSimulation = 1) only",
                    M::INFO.model_identifier
                ))
            }
            t => {
                return reject(format!(
                    "fmuType = {t} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ))
            }
        };
        let ours = crate::xml::guid::<M>();
        // SAFETY: NULL or NUL-terminated.
        match unsafe { c_str(guid) } {
            Ok(g) if g == ours => {}
            Ok(g) => return reject(format!("GUID {g} does not match this FMU's {ours}")),
            Err(e) => return reject(format!("fmuGUID {e}")),
        }
        if !resource_location.is_null() {
            // SAFETY: NUL-terminated.
            match unsafe { c_str(resource_location) } {
                Ok(uri) if uri.len() >= 5 && uri[..5].eq_ignore_ascii_case("file:") => {}
                Ok(uri) => {
                    return reject(format!(
                        "fmuResourceLocation {uri:?} is not a file URI (expected file:///...)"
                    ))
                }
                Err(e) => return reject(format!("fmuResourceLocation {e}")),
            }
        }
        if let Err(e) = Instance::<M>::check_table() {
            return reject(format!("the model's variable table is inconsistent: {e}"));
        }
        let inst = Instance::<M>::new_for(Face::Fmi2, interface, name, log, logging_on != 0);
        register(inst)
    }));
    r.unwrap_or_else(|p| {
        orphan(F, &format!("internal error: {}", panic_message(&*p)));
        std::ptr::null_mut()
    })
}

/// `fmi2FreeInstance`: unregisters the instance, then frees it and every FMU state it still
/// owns. A NULL, freed or foreign component is reported on stderr and left alone.
///
/// # Safety
/// None for `c` (any value is checked against the registry, see [`crate::ffi::component`]); the
/// master does not use the instance from another thread during the call.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    unsafe { free_instance_in::<M>(Face::Fmi2, c) }
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `c` may be any value (checked, see [`crate::ffi::component`]); `categories` is NULL or holds `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_debug_logging_in::<M>(Face::Fmi2, c, on != 0, n, categories) }
}

simple!(
    /// `fmi2EnterInitializationMode`.
    enter_initialization_mode, "fmi2EnterInitializationMode", enter_initialization_mode
);
simple!(
    /// `fmi2ExitInitializationMode`.
    exit_initialization_mode, "fmi2ExitInitializationMode", exit_initialization_mode
);
simple!(
    /// `fmi2Terminate`.
    terminate, "fmi2Terminate", terminate
);
simple!(
    /// `fmi2Reset`.
    reset, "fmi2Reset", reset
);

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` may be any value (checked, see [`crate::ffi::component`]).
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, "fmi2SetupExperiment", |comp| {
            let tol = (tolerance_defined != 0).then_some(tolerance);
            let stop = (stop_defined != 0).then_some(stop);
            status(comp.inst.setup_experiment(tol, start, stop))
        })
    }
}
