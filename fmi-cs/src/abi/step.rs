//! Stepping: `fmi2DoStep`, `fmi2CancelStep` and the status queries `fmi2Get*Status`.

use fmi_sys::fmi2::*;

use super::{status, with};
use crate::ffi::component::Component;
use crate::instance::Status;
use crate::model::Model;

/// `fmi2DoStep`.
///
/// # Safety
/// `c` may be any value (checked, see [`crate::ffi::component`]).
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { with::<M>(c, "fmi2DoStep", |comp| status(comp.inst.do_step(t, h))) }
}

simple!(
    /// `fmi2CancelStep`.
    cancel_step, "fmi2CancelStep", cancel_step
);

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
        .allowed_cs(function, crate::instance::allowed::STATUS)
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
/// `c` may be any value (checked, see [`crate::ffi::component`]).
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
/// `c` may be any value (checked, see [`crate::ffi::component`]).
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
/// `c` may be any value (checked, see [`crate::ffi::component`]); `value` is NULL or writable.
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
/// `c` may be any value (checked, see [`crate::ffi::component`]).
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
/// `c` may be any value (checked, see [`crate::ffi::component`]); `value` is NULL or writable.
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
/// `c` may be any value (checked, see [`crate::ffi::component`]).
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { never_available::<M, _>(c, "fmi2GetStringStatus", kind, value) }
}
