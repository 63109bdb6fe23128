//! The fast paths' tables: per value reference what a get or a step-mode set checks, and
//! the runs of slots a model call may write (backed up, restored, scanned for finiteness).

use crate::model::{Causality, Role, Var, VarType, Variability};

/// Per value reference, what the get and set fast paths check, in two compact arrays (built
/// from the variable table at instantiation): the full checks of [`Instance::get_typed`] and
/// [`Instance::set_typed`] run only when a value misses them (and give the error).
pub(super) struct FastTable {
    /// The variable's getter family ([`Access::mask`]), plus [`STATE_ONLY`] for an output
    /// of the state alone (no `ModelStructure` dependency on an input: a get needs no
    /// refresh after a set).
    pub(super) get: Box<[u8]>,
    /// `(min, max)` of a Real that step mode may set (an input or a tunable parameter),
    /// the largest finite values where undeclared (so that `min <= x <= max` holds exactly
    /// for the finite values in bounds); NaN for every other variable (no value passes).
    pub(super) step_set: Box<[(f64, f64)]>,
    /// The value slots a model call may write ([`model_writes`]), as runs of consecutive
    /// value references ([`computed_runs`]). Only these are backed up before a model call,
    /// restored after a failed one, and scanned for finiteness after it.
    pub(super) computed: Box<[std::ops::Range<usize>]>,
    /// What the finiteness scan reads to cover `computed` ([`scan_groups`]): groups of
    /// [`LANES`] slots, and single slots.
    pub(super) scan: (Box<[usize]>, Box<[usize]>),
}

impl FastTable {
    pub(super) fn of(vars: &[Var]) -> Self {
        let get = vars
            .iter()
            .map(|v| {
                let state_only = v.causality == Causality::Output && v.depends_on.is_empty();
                if v.role != Role::Plain {
                    // computed when read (derivatives, event indicators): never the fast path
                    return 0;
                }
                type_bit(v.ty) | if state_only { STATE_ONLY } else { 0 }
            })
            .collect();
        let step_set = vars
            .iter()
            .map(|v| {
                let settable = v.variability != Variability::Constant
                    && (v.causality == Causality::Input
                        || (v.causality == Causality::Parameter
                            && v.variability == Variability::Tunable));
                if v.ty == VarType::Real && settable {
                    (
                        v.min.unwrap_or(f64::MIN).max(f64::MIN),
                        v.max.unwrap_or(f64::MAX).min(f64::MAX),
                    )
                } else {
                    (f64::NAN, f64::NAN)
                }
            })
            .collect();
        let computed = computed_runs(vars);
        FastTable {
            get,
            step_set,
            scan: scan_groups(&computed, vars.len()),
            computed: computed.into_boxed_slice(),
        }
    }

    /// How many slots [`FastTable::computed`] covers.
    pub(super) fn n_computed(&self) -> usize {
        self.computed.iter().map(|r| r.len()).sum()
    }
}

/// Whether a model call may write `v`'s slot: every variable but the inputs and the
/// parameters (which only the master sets, checked finite and in bounds by the set).
pub(super) fn model_writes(v: &Var) -> bool {
    !matches!(v.causality, Causality::Input | Causality::Parameter) && v.role == Role::Plain
}

/// Runs of slots that cover every slot a model may write ([`model_writes`]), in order, none
/// overlapping: a gap of at most [`RUN_GAP`] slots between two is bridged (one copy fewer
/// in the backup). A slot of an input or a parameter so covered is harmless: a model call
/// does not change it (it is backed up and restored as it is).
pub(super) fn computed_runs(vars: &[Var]) -> Vec<std::ops::Range<usize>> {
    let mut runs: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, v) in vars.iter().enumerate() {
        if !model_writes(v) {
            continue;
        }
        match runs.last_mut() {
            Some(r) if i <= r.end + RUN_GAP => r.end = i + 1,
            _ => runs.push(i..i + 1),
        }
    }
    runs
}

/// The groups of [`LANES`] consecutive slots (their first slots) that the finiteness scan
/// reads to cover the runs `runs` of a table of `n` slots, and the single slots it reads
/// besides (only for a table shorter than a group). A group may reach past its run (and
/// overlap the next one) but never past the table: the slots of inputs and parameters it
/// reads besides are finite (checked when set) and unchanged by a model call.
pub(super) fn scan_groups(
    runs: &[std::ops::Range<usize>],
    n: usize,
) -> (Box<[usize]>, Box<[usize]>) {
    let (mut groups, mut singles) = (Vec::new(), Vec::new());
    for r in runs {
        if n < LANES {
            singles.extend(r.clone());
            continue;
        }
        let mut s = r.start;
        while s < r.end {
            let g = s.min(n - LANES);
            groups.push(g);
            s = g + LANES;
        }
    }
    (groups.into_boxed_slice(), singles.into_boxed_slice())
}

/// The finiteness scan's width: sixteen slots, eight SSE2 registers (fewer loop turns and
/// index loads per slot than eight).
pub(super) const LANES: usize = 16;

/// [`computed_runs`]: the longest gap of slots a model does not write that one run bridges
/// (copying a few more slots costs less than a copy more).
pub(super) const RUN_GAP: usize = 8;

/// [`FastTable::get`]: an output that depends on the state alone.
pub(super) const STATE_ONLY: u8 = 0x10;

/// [`FastTable::get`]: the bit of a variable's type (what [`Access::mask`] selects).
pub(super) fn type_bit(ty: VarType) -> u8 {
    match ty {
        VarType::Real => 0x1,
        VarType::Integer => 0x2,
        VarType::Boolean => 0x4,
        VarType::Enumeration(_) => 0x8,
    }
}

/// `true` when every slot of the groups `groups` ([`LANES`] slots from each) and of `singles`
/// is finite; `false` when one may not be: the slots summed in [`LANES`] independent lanes
/// (the loop vectorizes), and a sum is finite only if every term is (an infinite or NaN term
/// makes it infinite or NaN for good), while an overflow of finite terms (values near
/// `f64::MAX`) answers `false` too: the caller then looks at each slot. A group past the end of
/// `vals` counts as not finite.
#[inline]
pub(super) fn all_finite(vals: &[f64], groups: &[usize], singles: &[usize]) -> bool {
    let mut acc = [0.0f64; LANES];
    for &s in groups {
        let Some(c) = vals.get(s..).and_then(|v| v.first_chunk::<LANES>()) else {
            return false;
        };
        for j in 0..LANES {
            acc[j] += c[j];
        }
    }
    for &i in singles {
        acc[0] += vals.get(i).copied().unwrap_or(f64::NAN);
    }
    acc.iter().sum::<f64>().is_finite()
}
