//! The value store: one `f64` slot per variable, indexed by value reference.

use crate::model::{Var, VarType};

/// Current values of all variables of an instance, indexed by value reference.
///
/// Integers, enumerations and booleans are stored as exact `f64` (booleans as 0 or 1).
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    vals: Vec<f64>,
}

impl Values {
    /// A store holding every variable's start value (0 where none is declared).
    pub fn from_start(vars: &[Var]) -> Self {
        Values {
            vals: vars.iter().map(|v| v.start.unwrap_or(0.0)).collect(),
        }
    }

    /// Reset every slot to its start value (no allocation).
    pub fn reset(&mut self, vars: &[Var]) {
        for (slot, v) in self.vals.iter_mut().zip(vars) {
            *slot = v.start.unwrap_or(0.0);
        }
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.vals.len()
    }

    /// `true` when there are no variables.
    pub fn is_empty(&self) -> bool {
        self.vals.is_empty()
    }

    /// The raw slots (for snapshots).
    pub fn as_slice(&self) -> &[f64] {
        &self.vals
    }

    /// The raw slots, writable (the layer's rollback of the slots a model computes).
    pub(crate) fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.vals
    }

    /// Overwrite all slots from `src` (same length; used for rollback, no allocation).
    pub fn copy_from(&mut self, src: &Values) {
        self.vals.copy_from_slice(&src.vals);
    }

    /// Replace the slots with `vals` (deserialized snapshots); `false` if the length differs.
    pub fn replace(&mut self, vals: &[f64]) -> bool {
        if vals.len() != self.vals.len() {
            return false;
        }
        self.vals.copy_from_slice(vals);
        true
    }

    /// A Real value.
    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.vals[vr as usize]
    }

    /// An Integer or Enumeration value.
    #[inline]
    pub fn int(&self, vr: u32) -> i32 {
        self.vals[vr as usize] as i32
    }

    /// A Boolean value.
    #[inline]
    pub fn bool(&self, vr: u32) -> bool {
        self.vals[vr as usize] != 0.0
    }

    /// The slots of the value references `first..=last` as a [`Window`] (a model's writes of
    /// many outputs: one bounds check for the window instead of one per write).
    #[inline]
    pub fn window(&mut self, first: u32, last: u32) -> Window<'_> {
        Window {
            first,
            slots: &mut self.vals[first as usize..=last as usize],
        }
    }

    /// The slots of the value references `first..=last` as a [`Span`] (a model's reads of many
    /// inputs: one bounds check for the span instead of one per read).
    #[inline]
    pub fn span(&self, first: u32, last: u32) -> Span<'_> {
        Span {
            first,
            slots: &self.vals[first as usize..=last as usize],
        }
    }

    /// Set a Real (models write their outputs with this).
    #[inline]
    pub fn set_real(&mut self, vr: u32, x: f64) {
        self.vals[vr as usize] = x;
    }

    /// Set an Integer or Enumeration.
    #[inline]
    pub fn set_int(&mut self, vr: u32, x: i32) {
        self.vals[vr as usize] = x as f64;
    }

    /// Set a Boolean.
    #[inline]
    pub fn set_bool(&mut self, vr: u32, x: bool) {
        self.vals[vr as usize] = if x { 1.0 } else { 0.0 };
    }

    /// Raw slot access by value reference (any type).
    #[inline]
    pub fn raw(&self, vr: u32) -> f64 {
        self.vals[vr as usize]
    }

    /// Raw slot write by value reference (any type).
    #[inline]
    pub fn set_raw(&mut self, vr: u32, x: f64) {
        self.vals[vr as usize] = x;
    }
}

/// Whether a stored slot is a legal value for `var` (finite, in range, integral for
/// integer types, a declared item for enumerations). `Err` holds the reason.
#[inline]
pub fn check_value(
    var: &Var,
    x: f64,
    enum_items: Option<&[(&str, i32, &str)]>,
) -> Result<(), String> {
    // the path of every valid value: finite, within the bounds, not an enumeration
    if x.is_finite()
        && var.min.is_none_or(|m| x >= m)
        && var.max.is_none_or(|m| x <= m)
        && !matches!(var.ty, VarType::Enumeration(_))
    {
        return Ok(());
    }
    check_value_rest(var, x, enum_items)
}

/// [`check_value`] past the fast path: an enumeration's items, or the error.
#[cold]
#[inline(never)]
fn check_value_rest(
    var: &Var,
    x: f64,
    enum_items: Option<&[(&str, i32, &str)]>,
) -> Result<(), String> {
    if !x.is_finite() {
        return Err(format!("{} = {} is not finite", var.name, x));
    }
    if let Some(min) = var.min {
        if x < min {
            return Err(format!("{} = {} is below its minimum {}", var.name, x, min));
        }
    }
    if let Some(max) = var.max {
        if x > max {
            return Err(format!("{} = {} is above its maximum {}", var.name, x, max));
        }
    }
    if let VarType::Enumeration(_) = var.ty {
        if let Some(items) = enum_items {
            if !items.iter().any(|(_, val, _)| *val as f64 == x) {
                let names: Vec<String> = items.iter().map(|(n, v, _)| format!("{n}={v}")).collect();
                return Err(format!(
                    "{} = {} is not one of {}",
                    var.name,
                    x,
                    names.join(", ")
                ));
            }
        }
    }
    Ok(())
}

/// The slots of a range of value references ([`Values::span`]), read by value reference as
/// [`Values`] is: a read at a constant value reference inside it needs no bounds check of its
/// own.
pub struct Span<'a> {
    first: u32,
    slots: &'a [f64],
}

impl Span<'_> {
    /// A Real value.
    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.slots[(vr - self.first) as usize]
    }
}

/// The slots of a range of value references ([`Values::window`]), written by value reference
/// as [`Values`] is: the window's length is known, so a write at a constant value reference
/// inside it needs no bounds check of its own.
pub struct Window<'a> {
    first: u32,
    slots: &'a mut [f64],
}

impl Window<'_> {
    /// Set a Real.
    #[inline]
    pub fn set_real(&mut self, vr: u32, x: f64) {
        self.slots[(vr - self.first) as usize] = x;
    }

    /// Set a Boolean.
    #[inline]
    pub fn set_bool(&mut self, vr: u32, x: bool) {
        self.slots[(vr - self.first) as usize] = if x { 1.0 } else { 0.0 };
    }
}
