//! The C-ABI core both faces stand on ([`crate::abi`] for FMI 2.0, [`crate::abi3`] for FMI
//! 3.0): the registry of live instances ([`component`]), the call wrapper that checks a handle
//! and catches panics ([`with_face`]), the array and string checks, status conversion, and the
//! functions whose rules the two standards share (instantiation's registry and name check,
//! freeing, debug logging, FMU state), each taking the [`Face`] it is called through.
//!
//! The C types are FMI 2.0's (`fmi2Component`, `fmi2Status`): FMI 3.0's `fmi3Instance` and
//! `fmi3Status` are the same pointer and integer types with the same values.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use crate::face::Face;
use crate::instance::{Instance, Phase, Status};
use crate::model::Model;

pub mod component;
pub(crate) mod fmu_state;
pub(crate) mod lifecycle;

use component::Component;

pub(crate) fn status(s: Status) -> fmi2Status {
    s as fmi2Status
}

pub(crate) const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// Messages that cannot reach a logger (no component, no callbacks) go to stderr.
pub(crate) fn orphan(function: &str, msg: &str) {
    eprintln!("[fmi-cs] {function}: {msg}");
}

pub(crate) use crate::instance::panic_message;

/// Run `f` on the component, catching panics; a component created through the other FMI
/// version's functions is refused (and told why through its logger).
///
/// # Safety
/// `c` may be any value (checked, see [`crate::ffi::component`]); the master does not call
/// into the same instance from another thread meanwhile (FMI 2.0, FMI 3.0).
pub(crate) unsafe fn with_face<M: Model>(
    face: Face,
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Component<M>) -> fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::component::<M>(c, function) }) else {
        return ERROR;
    };
    if comp.inst.face != face {
        return other_face(face, comp, function);
    }
    let comp_ptr: *mut Component<M> = comp;
    match catch_unwind(AssertUnwindSafe(|| f(comp))) {
        Ok(s) => s,
        Err(p) => {
            // SAFETY: the closure has ended; the component is still alive.
            panicked(unsafe { &mut *comp_ptr }, function, p)
        }
    }
}

/// [`with_face`]'s answer to a component of the other FMI version (out of line: the entry
/// points' every call stays small).
#[cold]
#[inline(never)]
fn other_face<M: Model>(face: Face, comp: &mut Component<M>, function: &str) -> fmi2Status {
    let (theirs, ours) = (comp.inst.face.version(), face.version());
    let msg = format!(
        "{function}: the instance was created through the FMI {theirs} functions; \
         an FMI {ours} function cannot address it"
    );
    let _ = catch_unwind(AssertUnwindSafe(|| {
        comp.inst.log.error(format_args!("{msg}"))
    }));
    ERROR
}

/// [`with_face`] after a panic `p` in a call: state Error, the message logged.
#[cold]
#[inline(never)]
fn panicked<M: Model>(
    comp: &mut Component<M>,
    function: &str,
    p: Box<dyn std::any::Any + Send>,
) -> fmi2Status {
    comp.inst.phase = Phase::Error;
    let msg = panic_message(&*p);
    let _ = catch_unwind(AssertUnwindSafe(|| {
        comp.inst
            .fail(format_args!("{function}: internal error: {msg}"))
    }));
    ERROR
}

/// The standard's name of the length argument that goes with array argument `what` in
/// FMI version `face`.
fn count_name(face: Face, what: &str) -> &'static str {
    match (face, what) {
        (_, "categories") => "nCategories",
        (_, "serializedState" | "FMUstate") => "size",
        (_, "valueReferences") => "nValueReferences",
        (_, "values") => "nValues",
        (Face::Fmi2, "x" | "derivatives" | "x_nominal") => "nx",
        (Face::Fmi2, "eventIndicators") => "ni",
        (Face::Fmi3, "continuousStates" | "derivatives" | "nominals") => "nContinuousStates",
        (Face::Fmi3, "eventIndicators") => "nEventIndicators",
        _ => "nvr",
    }
}

/// [`slice`]'s and [`slice_mut`]'s error: array `what` of `function` is NULL but `n > 0` (out
/// of line: the entry points' every call stays small).
#[cold]
#[inline(never)]
fn null_array<M: Model>(inst: &mut Instance<M>, function: &str, what: &str, n: usize) {
    let count = count_name(inst.face, what);
    inst.fail(format_args!("{function}: {what} is NULL but {count} = {n}"));
}

/// A slice from a C array; `None` (after logging) when the pointer is NULL and `n > 0`.
///
/// # Safety
/// `p` is NULL or points to `n` valid elements.
#[inline]
pub(crate) unsafe fn slice<'a, T, M: Model>(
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
        null_array(inst, function, what, n);
        return None;
    }
    // SAFETY: the caller guarantees n valid elements.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// `p` is NULL or points to `n` valid writable elements.
#[inline]
pub(crate) unsafe fn slice_mut<'a, T, M: Model>(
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
        null_array(inst, function, what, n);
        return None;
    }
    // SAFETY: the caller guarantees n valid elements.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A Model Exchange call that fills an array of `n` values (states, derivatives, event
/// indicators, nominals) through either face: the handle and the pointer checked, then `get`.
///
/// # Safety
/// `c` may be any value (checked); `out` is NULL or holds `n` writable values.
pub(crate) unsafe fn array_out<M: Model>(
    face: Face,
    c: fmi2Component,
    function: &str,
    what: &str,
    out: *mut f64,
    n: usize,
    get: impl FnOnce(&mut Instance<M>, &mut [f64]) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_face::<M>(face, c, function, |comp| {
            let Some(out) = slice_mut(&mut comp.inst, function, what, out, n) else {
                return ERROR;
            };
            status(get(&mut comp.inst, out))
        })
    }
}

/// [`array_out`]'s counterpart for a call that reads an array of `n` values (the states).
///
/// # Safety
/// `c` may be any value (checked); `x` is NULL or holds `n` values.
pub(crate) unsafe fn array_in<M: Model>(
    face: Face,
    c: fmi2Component,
    function: &str,
    what: &str,
    x: *const f64,
    n: usize,
    set: impl FnOnce(&mut Instance<M>, &[f64]) -> Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_face::<M>(face, c, function, |comp| {
            let Some(x) = slice(&mut comp.inst, function, what, x, n) else {
                return ERROR;
            };
            status(set(&mut comp.inst, x))
        })
    }
}

/// A Rust string from a C string; `Err` says why not.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Result<&'a str, &'static str> {
    if p.is_null() {
        return Err("is NULL");
    }
    // SAFETY: NUL-terminated per contract.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| "is not valid UTF-8")
}
