//! The FMI 2.0 C entry points, generic over the model. [`crate::export_fmi2!`] emits the
//! `#[no_mangle]` symbols in a model crate, each calling one function here.
//!
//! Every function: checks the component pointer (NULL and a per-model magic number), checks
//! array and string arguments (NULL arrays with `nvr > 0` are errors), catches panics (a panic
//! never crosses the C boundary: it becomes `fmi2Error` and the instance enters the error
//! state), and hands the call to [`Instance`], which holds every FMI rule.

use std::ffi::{c_char, c_void, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use crate::instance::{Access, Instance, Phase, Snapshot, Status};
use crate::log::{c_string, Log, LogStatus};
use crate::model::Model;

/// What `fmi2Component` points to.
pub struct Component<M: Model> {
    magic: u64,
    pub(crate) inst: Instance<M>,
    /// FMU states handed out by `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate` and not yet freed:
    /// only these pointers are accepted back (anything else is an error, not undefined
    /// behaviour), and `fmi2FreeInstance` frees whatever is left.
    snapshots: Vec<*mut Snapshot<M>>,
}

/// A per-model tag stored in each component (FNV-1a of the model identifier).
const fn fnv1a(a: &[u8], b: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < a.len() + b.len() {
        let c = if i < a.len() { a[i] } else { b[i - a.len()] };
        h ^= c as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

fn magic<M: Model>() -> u64 {
    const { fnv1a(M::INFO.model_identifier.as_bytes(), b"fmi2-cs") }
}

fn status(s: Status) -> fmi2Status {
    s as fmi2Status
}

const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// Messages that cannot reach a logger (no component, no callbacks) go to stderr.
fn orphan(function: &str, msg: &str) {
    eprintln!("[fmi2-cs] {function}: {msg}");
}

/// The text of a caught panic.
pub(crate) fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] for the same model and not yet freed.
unsafe fn component<'a, M: Model>(
    c: fmi2Component,
    function: &str,
) -> Option<&'a mut Component<M>> {
    if c.is_null() {
        orphan(function, "the component is NULL");
        return None;
    }
    let comp = c as *mut Component<M>;
    // SAFETY: per the contract above `c` points to a live Component<M>; the magic check
    // catches a component of another model or one already freed (its magic is cleared).
    let comp = unsafe { &mut *comp };
    if comp.magic != magic::<M>() {
        orphan(function, "the component is not a live instance of this FMU");
        return None;
    }
    Some(comp)
}

/// Run `f` on the component, catching panics.
///
/// # Safety
/// As [`component`].
unsafe fn with<M: Model>(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Component<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::<M>(c, function) }) else {
        return ERROR;
    };
    let comp_ptr: *mut Component<M> = comp;
    match catch_unwind(AssertUnwindSafe(|| f(comp))) {
        Ok(s) => s,
        Err(p) => {
            // SAFETY: the closure has ended; the component is still alive.
            let comp = unsafe { &mut *comp_ptr };
            comp.inst.phase = Phase::Error;
            let msg = panic_message(&*p);
            let _ = catch_unwind(AssertUnwindSafe(|| {
                comp.inst
                    .log
                    .error(format_args!("{function}: internal error: {msg}"))
            }));
            ERROR
        }
    }
}

/// The standard's name of the length argument that goes with array argument `what`.
fn count_name(what: &str) -> &'static str {
    match what {
        "categories" => "nCategories",
        "serializedState" | "FMUstate" => "size",
        _ => "nvr",
    }
}

/// A slice from a C array; `None` (after logging) when the pointer is NULL and `n > 0`.
///
/// # Safety
/// `p` is NULL or points to `n` valid elements.
unsafe fn slice<'a, T, M: Model>(
    inst: &mut Instance<M>,
    function: &str,
    what: &str,
    p: *const T,
    n: usize,
) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() {
        let count = count_name(what);
        inst.fail(format_args!("{function}: {what} is NULL but {count} = {n}"));
        return None;
    }
    // SAFETY: the caller guarantees n valid elements.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// `p` is NULL or points to `n` valid writable elements.
unsafe fn slice_mut<'a, T, M: Model>(
    inst: &mut Instance<M>,
    function: &str,
    what: &str,
    p: *mut T,
    n: usize,
) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() {
        let count = count_name(what);
        inst.fail(format_args!("{function}: {what} is NULL but {count} = {n}"));
        return None;
    }
    // SAFETY: the caller guarantees n valid elements.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A Rust string from a C string; `Err` says why not.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn c_str<'a>(p: *const c_char) -> Result<&'a str, &'static str> {
    if p.is_null() {
        return Err("is NULL");
    }
    // SAFETY: NUL-terminated per contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| "is not valid UTF-8")
}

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

// ------------------------------------------------------------------------------ functions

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
            r => r,
        };
        let log_name = name.unwrap_or("?");
        let mut log = Log::callback(
            M::INFO.log_categories,
            c_logger(logger, cb.componentEnvironment, log_name),
        );
        let mut reject = |msg: String| -> fmi2Component {
            log.error(format_args!("{F}: {msg}; no instance created"));
            std::ptr::null_mut()
        };
        let name = match name {
            Ok(n) => n,
            Err(e) => return reject(format!("instanceName {e}")),
        };
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return reject(format!(
                "fmuType = {fmu_type}: {} supports co-simulation (fmi2CoSimulation = 1) only",
                M::INFO.model_identifier
            ));
        }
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
        let inst = Instance::<M>::new(name, log, logging_on != 0);
        let comp = Box::new(Component {
            magic: magic::<M>(),
            inst,
            snapshots: Vec::new(),
        });
        Box::into_raw(comp) as fmi2Component
    }));
    r.unwrap_or_else(|p| {
        orphan(F, &format!("internal error: {}", panic_message(&*p)));
        std::ptr::null_mut()
    })
}

/// `fmi2FreeInstance`: frees the instance and every FMU state it still owns.
///
/// # Safety
/// As [`component`].
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::<M>(c, "fmi2FreeInstance") }) else {
        return;
    };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        comp.inst.trace(format_args!("fmi2FreeInstance()"));
        comp.magic = 0;
        for s in comp.snapshots.drain(..) {
            // SAFETY: registered pointers come from Box::into_raw and are freed only here or in
            // fmi2FreeFMUstate (which unregisters them).
            drop(unsafe { Box::from_raw(s) });
        }
        // SAFETY: `c` came from Box::into_raw in instantiate and is freed once (magic cleared).
        drop(unsafe { Box::from_raw(c as *mut Component<M>) });
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// As [`component`]; `categories` is NULL or holds `n` C strings.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            let Some(cats) = slice(&mut comp.inst, F, "categories", categories, n) else {
                return ERROR;
            };
            let mut names: Vec<&str> = Vec::with_capacity(n);
            for (i, p) in cats.iter().enumerate() {
                match c_str(*p) {
                    Ok(s) => names.push(s),
                    Err(e) => {
                        return status(comp.inst.fail(format_args!("{F}: categories[{i}] {e}")))
                    }
                }
            }
            status(comp.inst.set_debug_logging(on != 0, &names))
        })
    }
}

macro_rules! simple {
    ($(#[$doc:meta])* $name:ident, $fname:literal, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// As [`component`].
        pub unsafe fn $name<M: Model>(c: fmi2Component) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe { with::<M>(c, $fname, |comp| status(comp.inst.$method())) }
        }
    };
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
simple!(
    /// `fmi2CancelStep`.
    cancel_step, "fmi2CancelStep", cancel_step
);

/// `fmi2SetupExperiment`.
///
/// # Safety
/// As [`component`].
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

/// `fmi2DoStep`.
///
/// # Safety
/// As [`component`].
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with::<M>(c, "fmi2DoStep", |comp| status(comp.inst.do_step(t, h))) }
}

/// Check the arrays of a getter and hand them to `get`.
///
/// # Safety
/// As [`component`]; `vr` and `value` are NULL or hold `nvr` elements.
unsafe fn get_array<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, function, |comp| {
            let inst = &mut comp.inst;
            let (Some(vrs), Some(out)) = (
                slice(inst, function, "vr", vr, nvr),
                slice_mut(inst, function, "value", value, nvr),
            ) else {
                return ERROR;
            };
            status(get(inst, vrs, out))
        })
    }
}

/// Check the arrays of a setter and hand them to `set`.
///
/// # Safety
/// As [`get_array`].
unsafe fn set_array<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, function, |comp| {
            let inst = &mut comp.inst;
            let (Some(vrs), Some(vals)) = (
                slice(inst, function, "vr", vr, nvr),
                slice(inst, function, "value", value, nvr),
            ) else {
                return ERROR;
            };
            status(set(inst, vrs, vals))
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// As [`get_array`].
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { get_array::<M, _>(c, "fmi2GetReal", vr, nvr, value, |i, v, o| i.get_real(v, o)) }
}

/// `fmi2SetReal`.
///
/// # Safety
/// As [`get_array`].
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { set_array::<M, _>(c, "fmi2SetReal", vr, nvr, value, |i, v, x| i.set_real(v, x)) }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// As [`get_array`].
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_array::<M, _>(c, "fmi2GetInteger", vr, nvr, value, |i, v, o| {
            i.get_integer(v, o)
        })
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// As [`get_array`].
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_array::<M, _>(c, "fmi2SetInteger", vr, nvr, value, |i, v, x| {
            i.set_integer(v, x)
        })
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// As [`get_array`].
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_array::<M, _>(c, "fmi2GetBoolean", vr, nvr, value, |i, v, out| {
            // converted value by value inside the get: no allocation
            i.get_typed("fmi2GetBoolean", Access::Boolean, v, out, |x| {
                fmi2Boolean::from(x != 0.0)
            })
        })
    }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// As [`get_array`].
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_array::<M, _>(c, "fmi2SetBoolean", vr, nvr, value, |i, v, x| {
            // converted value by value inside the set: no allocation
            i.trace(format_args!("fmi2SetBoolean(vr={v:?}, value={x:?})"));
            i.set_typed("fmi2SetBoolean", Access::Boolean, v, x, |b| {
                f64::from(u8::from(b != 0))
            })
        })
    }
}

/// `fmi2GetString` (the models have no String variables).
///
/// # Safety
/// As [`get_array`].
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        get_array::<M, _>(c, "fmi2GetString", vr, nvr, value, |i, v, _| {
            i.get_string(v)
        })
    }
}

/// `fmi2SetString` (the models have no String variables).
///
/// # Safety
/// As [`get_array`].
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        set_array::<M, _>(c, "fmi2SetString", vr, nvr, value, |i, v, _| {
            i.set_string(v)
        })
    }
}

// ------------------------------------------------------------------------------ FMU state

impl<M: Model> Component<M> {
    fn owns(&self, s: *mut Snapshot<M>) -> bool {
        !s.is_null() && self.snapshots.contains(&s)
    }

    fn register(&mut self, s: Snapshot<M>) -> *mut Snapshot<M> {
        let p = Box::into_raw(Box::new(s));
        self.snapshots.push(p);
        p
    }
}

/// `fmi2GetFMUstate`.
///
/// # Safety
/// As [`component`]; `state` is NULL or points to an `fmi2FMUstate`.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if state.is_null() {
                return status(comp.inst.fail(format_args!("{F}: FMUstate is NULL")));
            }
            let existing = *state as *mut Snapshot<M>;
            if existing.is_null() {
                match comp.inst.snapshot() {
                    Ok(s) => {
                        *state = comp.register(s) as fmi2FMUstate;
                        status(Status::Ok)
                    }
                    Err(s) => status(s),
                }
            } else if comp.owns(existing) {
                status(comp.inst.snapshot_into(&mut *existing))
            } else {
                status(comp.inst.fail(format_args!(
                    "{F}: *FMUstate is not an FMU state of this instance"
                )))
            }
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// As [`component`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            let s = state as *mut Snapshot<M>;
            if !comp.owns(s) {
                return status(comp.inst.fail(format_args!(
                    "{F}: FMUstate is NULL or not an FMU state of this instance"
                )));
            }
            status(comp.inst.restore(&*s))
        })
    }
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// As [`component`]; `state` is NULL or points to an `fmi2FMUstate`.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if let Err(s) = comp.inst.allowed(F, crate::instance::allowed::ANY) {
                return status(s);
            }
            if state.is_null() || (*state).is_null() {
                return status(Status::Ok); // nothing to free
            }
            let s = *state as *mut Snapshot<M>;
            if !comp.owns(s) {
                return status(comp.inst.fail(format_args!(
                    "{F}: *FMUstate is not an FMU state of this instance"
                )));
            }
            comp.snapshots.retain(|p| *p != s);
            drop(Box::from_raw(s));
            *state = std::ptr::null_mut();
            status(Status::Ok)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// As [`component`]; `size` is NULL or writable.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if let Err(s) = comp.inst.allowed(F, crate::instance::allowed::ANY) {
                return status(s);
            }
            let s = state as *mut Snapshot<M>;
            if size.is_null() {
                return status(comp.inst.fail(format_args!("{F}: size is NULL")));
            }
            if !comp.owns(s) {
                return status(comp.inst.fail(format_args!(
                    "{F}: FMUstate is NULL or not an FMU state of this instance"
                )));
            }
            match comp.inst.serialize(&*s) {
                Ok(b) => {
                    *size = b.len();
                    status(Status::Ok)
                }
                Err(st) => status(st),
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// As [`component`]; `bytes` is NULL or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if let Err(s) = comp.inst.allowed(F, crate::instance::allowed::ANY) {
                return status(s);
            }
            let s = state as *mut Snapshot<M>;
            if !comp.owns(s) {
                return status(comp.inst.fail(format_args!(
                    "{F}: FMUstate is NULL or not an FMU state of this instance"
                )));
            }
            let b = match comp.inst.serialize(&*s) {
                Ok(b) => b,
                Err(st) => return status(st),
            };
            if size != b.len() {
                return status(comp.inst.fail(format_args!(
                    "{F}: size = {size} but the state needs exactly {} bytes (see fmi2SerializedFMUstateSize)",
                    b.len()
                )));
            }
            let Some(out) = slice_mut(&mut comp.inst, F, "serializedState", bytes as *mut u8, size)
            else {
                return ERROR;
            };
            out.copy_from_slice(&b);
            status(Status::Ok)
        })
    }
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// As [`component`]; `bytes` is NULL or holds `size` bytes; `state` is NULL or points to an
/// `fmi2FMUstate`.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if state.is_null() {
                return status(comp.inst.fail(format_args!("{F}: FMUstate is NULL")));
            }
            if bytes.is_null() {
                return status(comp.inst.fail(format_args!("{F}: serializedState is NULL")));
            }
            let Some(b) = slice(
                &mut comp.inst,
                F,
                "serializedState",
                bytes as *const u8,
                size,
            ) else {
                return ERROR;
            };
            let snap = match comp.inst.deserialize(b) {
                Ok(s) => s,
                Err(st) => return status(st),
            };
            let existing = *state as *mut Snapshot<M>;
            if existing.is_null() {
                *state = comp.register(snap) as fmi2FMUstate;
            } else if comp.owns(existing) {
                *existing = snap;
            } else {
                return status(comp.inst.fail(format_args!(
                    "{F}: *FMUstate is not an FMU state of this instance"
                )));
            }
            status(Status::Ok)
        })
    }
}

// ------------------------------------------------------------------------------ unsupported and status

fn unsupported<M: Model>(comp: &mut Component<M>, function: &str, why: &str) -> fmi2Status {
    status(comp.inst.fail(format_args!(
        "{function}: not supported by {}: {why}",
        M::INFO.model_identifier
    )))
}

/// `fmi2GetDirectionalDerivative` (not provided).
///
/// # Safety
/// As [`component`].
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            unsupported(comp, F, "providesDirectionalDerivative = false")
        })
    }
}

/// `fmi2SetRealInputDerivatives` (not supported).
///
/// # Safety
/// As [`component`].
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            unsupported(comp, F, "canInterpolateInputs = false")
        })
    }
}

/// `fmi2GetRealOutputDerivatives` (not supported).
///
/// # Safety
/// As [`component`].
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            unsupported(comp, F, "maxOutputDerivativeOrder = 0")
        })
    }
}

fn kind_name(kind: fmi2StatusKind) -> &'static str {
    [
        (fmi2StatusKind_fmi2DoStepStatus, "fmi2DoStepStatus"),
        (fmi2StatusKind_fmi2PendingStatus, "fmi2PendingStatus"),
        (
            fmi2StatusKind_fmi2LastSuccessfulTime,
            "fmi2LastSuccessfulTime",
        ),
        (fmi2StatusKind_fmi2Terminated, "fmi2Terminated"),
    ]
    .iter()
    .find(|(k, _)| *k == kind)
    .map_or("an unknown status kind", |(_, n)| n)
}

/// The standard: a status the slave cannot provide is answered with `fmi2Discard`.
fn status_unavailable<M: Model>(
    comp: &mut Component<M>,
    function: &str,
    kind: fmi2StatusKind,
) -> fmi2Status {
    if let Err(s) = comp
        .inst
        .allowed(function, crate::instance::allowed::STATUS)
    {
        return status(s);
    }
    let k = kind_name(kind);
    comp.inst.log.discard(format_args!(
        "{function}({k}): not available (steps are synchronous; no asynchronous or pending status)"
    ));
    fmi2Status_fmi2Discard
}

/// A status query of a kind this slave never has: `value` checked, then [`status_unavailable`].
///
/// # Safety
/// As [`component`].
unsafe fn never_available<M: Model, T>(
    c: fmi2Component,
    function: &'static str,
    kind: fmi2StatusKind,
    value: *mut T,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, function, |comp| {
            if value.is_null() {
                return status(comp.inst.fail(format_args!("{function}: value is NULL")));
            }
            status_unavailable(comp, function, kind)
        })
    }
}

/// `fmi2GetStatus` (steps are synchronous: no status of this kind exists).
///
/// # Safety
/// As [`component`].
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { never_available::<M, _>(c, "fmi2GetStatus", kind, value) }
}

/// `fmi2GetRealStatus` (`fmi2LastSuccessfulTime`).
///
/// # Safety
/// As [`component`]; `value` is NULL or writable.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if value.is_null() {
                return status(comp.inst.fail(format_args!("{F}: value is NULL")));
            }
            if kind != fmi2StatusKind_fmi2LastSuccessfulTime {
                return status_unavailable(comp, F, kind);
            }
            match comp.inst.last_successful_time() {
                Ok(t) => {
                    *value = t;
                    status(Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}

/// `fmi2GetIntegerStatus` (no integer status kinds in FMI 2.0).
///
/// # Safety
/// As [`component`].
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { never_available::<M, _>(c, "fmi2GetIntegerStatus", kind, value) }
}

/// `fmi2GetBooleanStatus` (`fmi2Terminated`).
///
/// # Safety
/// As [`component`]; `value` is NULL or writable.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    // SAFETY: forwarded contract.
    unsafe {
        with::<M>(c, F, |comp| {
            if value.is_null() {
                return status(comp.inst.fail(format_args!("{F}: value is NULL")));
            }
            if kind != fmi2StatusKind_fmi2Terminated {
                return status_unavailable(comp, F, kind);
            }
            match comp.inst.terminated() {
                Ok(t) => {
                    *value = t as fmi2Boolean;
                    status(Status::Ok)
                }
                Err(s) => status(s),
            }
        })
    }
}

/// `fmi2GetStringStatus` (no string status is available).
///
/// # Safety
/// As [`component`].
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { never_available::<M, _>(c, "fmi2GetStringStatus", kind, value) }
}

/// Emit every FMI 2.0 common and co-simulation entry point for model type `$model`.
///
/// Use once per cdylib, behind the crate's `export` feature.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use ::std::ffi::c_char;
            use $crate::abi;
            use $crate::sys::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                abi::get_types_platform()
            }
            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                abi::get_version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                unsafe { abi::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                vis: fmi2Boolean,
                log: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { abi::instantiate::<M>(name, ty, guid, res, f, vis, log) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { abi::free_instance::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                tol_def: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                stop_def: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { abi::terminate::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { abi::reset::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::get_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { abi::get_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::get_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { abi::get_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::set_real::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { abi::set_integer::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::set_boolean::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { abi::set_string::<M>(c, vr, n, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::get_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::set_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::free_fmu_state::<M>(c, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { abi::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { abi::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { abi::deserialize_fmu_state::<M>(c, b, size, s) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _z: *const fmi2ValueReference,
                _nz: usize,
                _dv: *const fmi2Real,
                _dz: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::get_directional_derivative::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::set_real_input_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::get_real_output_derivatives::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                np: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::do_step::<M>(c, t, h, np) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { abi::cancel_step::<M>(c) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { abi::get_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { abi::get_real_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { abi::get_integer_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { abi::get_boolean_status::<M>(c, k, v) }
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { abi::get_string_status::<M>(c, k, v) }
            }
        }
    };
}
