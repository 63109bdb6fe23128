//! The component handle: what `fmi2Component` points to, and its check.

use fmi_sys::fmi2::*;

use super::orphan;
use crate::instance::{Instance, Snapshot};
use crate::model::Model;

/// What `fmi2Component` points to.
pub struct Component<M: Model> {
    pub(crate) magic: u64,
    pub(crate) inst: Instance<M>,
    /// FMU states handed out by `fmi2GetFMUstate`/`fmi2DeSerializeFMUstate` and not yet freed:
    /// only these pointers are accepted back (anything else is an error, not undefined
    /// behaviour), and `fmi2FreeInstance` frees whatever is left.
    pub(crate) snapshots: Vec<*mut Snapshot<M>>,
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

pub(crate) fn magic<M: Model>() -> u64 {
    const { fnv1a(M::INFO.model_identifier.as_bytes(), b"fmi2-cs") }
}

/// # Safety
/// `c` is NULL or a pointer returned by [`instantiate`] for the same model and not yet freed.
pub(crate) unsafe fn component<'a, M: Model>(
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
