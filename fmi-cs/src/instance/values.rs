//! Getting and setting values: the fast paths, every check of the standard, the refresh
//! of the outputs that depend on inputs.

use super::fast::*;
use super::*;

/// [`Instance::set_real_fast`]: up to this many values are checked and stored in one pass.
const SET_FUSED: usize = 16;

impl<M: Model> Instance<M> {
    // ---------------------------------------------------------------- get / set

    /// Bring outputs up to date after values were set.
    pub(super) fn refresh(&mut self, function: &str) -> Result<(), Status> {
        if !self.dirty {
            return Ok(());
        }
        match self.phase {
            Phase::InitializationMode => {
                if let Err(e) = self.run_initialize() {
                    // an error like any other: state Error (reset, or restore a saved state)
                    return Err(self.fail(format_args!("{function}: {}", e.message)));
                }
            }
            Phase::StepComplete => {
                let t = self.model_time;
                let r = self.run_model(
                    || format!("updating the outputs at t = {t} after a set"),
                    |m, v, log| m.update_outputs(v, t, log),
                );
                if let Err(e) = r {
                    return Err(self.fail(format_args!("{function}: {}", e.message)));
                }
            }
            Phase::EventMode | Phase::ContinuousTimeMode => {
                // Model Exchange: the outputs at the time, states and inputs as set now
                let t = self.time;
                let r = self.run_model(
                    || format!("the outputs at t = {t}"),
                    |m, v, _log| m.continuous_outputs(v, t),
                );
                if let Err(e) = r {
                    return Err(self.fail(format_args!("{function}: {}", e.message)));
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Look up `vr` for the access family, with an error naming the problem.
    #[inline]
    pub(super) fn var_for(
        &mut self,
        function: &str,
        vr: u32,
        access: Access,
    ) -> Result<&'static Var, Status> {
        // the path of every valid get and set: a table lookup and a type check
        if let Some(var) = M::VARIABLES.get(vr as usize) {
            if access.accepts(var.ty) {
                return Ok(var);
            }
        }
        self.var_for_rest(function, vr, access)
    }

    /// [`Instance::var_for`] past the fast path: FMI 3.0's `time`, or the error.
    #[cold]
    #[inline(never)]
    pub(super) fn var_for_rest(
        &mut self,
        function: &str,
        vr: u32,
        access: Access,
    ) -> Result<&'static Var, Status> {
        if self.face == Face::Fmi3 && vr == crate::model::time_vr::<M>() {
            return match access {
                Access::Real => Ok(&crate::model::TIME),
                _ => Err(self.fail(format_args!(
                    "{function}: time (value reference {vr}) is of type Float64, not {}",
                    access.name(self.face)
                ))),
            };
        }
        let Some(var) = M::VARIABLES.get(vr as usize) else {
            return Err(self.fail(format_args!("{function}: unknown value reference {vr}")));
        };
        Err(self.fail(format_args!(
            "{function}: {} (value reference {vr}) is of type {}, not {}",
            var.name,
            kind(self.face, var.ty),
            access.name(self.face)
        )))
    }

    /// The checks every get and set makes first: the state allows `function`, and there are
    /// as many values as value references.
    pub(super) fn check_call(
        &mut self,
        function: &str,
        states: &[Phase],
        n_vr: usize,
        n_values: usize,
    ) -> Result<(), Status> {
        self.allowed(function, states)?;
        if n_vr != n_values {
            return Err(self.fail(format_args!(
                "{function}: {n_vr} value references but {n_values} values"
            )));
        }
        Ok(())
    }

    pub(crate) fn get_raw(
        &mut self,
        function: &str,
        access: Access,
        vrs: &[u32],
        out: &mut [f64],
    ) -> Status {
        self.get_typed(function, access, vrs, out, |x| x)
    }

    /// Check every value reference first, bring the outputs up to date, then read them all,
    /// converting each (no allocation). In step mode a get that needs no refresh checks and
    /// reads in one pass; on an error `out` may hold values of some of the variables asked for.
    pub(crate) fn get_typed<T>(
        &mut self,
        function: &str,
        access: Access,
        vrs: &[u32],
        out: &mut [T],
        conv: impl Fn(f64) -> T,
    ) -> Status {
        // the path of the master's every step: values of the right type read in step mode,
        // up to date (no set since the outputs were computed, or outputs of the state alone:
        // the refresh is left to whatever reads an input-dependent value, or to the step)
        // One pass that checks and reads: a get that leaves it midway (a value reference it
        // does not cover) may have written the values of the ones before into `out`; the full
        // checks below then decide (and write every value, or give the error).
        let (mask, fresh) = (access.mask(), !self.dirty);
        if self.phase == Phase::StepComplete && vrs.len() == out.len() {
            // the table and the slots cut to one length: one bounds check per value
            let n = self.fast.get.len().min(self.values.len());
            let (table, slots) = (&self.fast.get[..n], &self.values.as_slice()[..n]);
            let mut all = true;
            for (o, &vr) in out.iter_mut().zip(vrs) {
                match table.get(vr as usize) {
                    Some(&g) if g & mask != 0 && (fresh || g & STATE_ONLY != 0) => {
                        *o = conv(slots[vr as usize]);
                    }
                    _ => {
                        all = false;
                        break;
                    }
                }
            }
            if all {
                return Status::Ok;
            }
        }
        self.get_checked(function, access, vrs, out, conv)
    }

    /// [`Instance::get_typed`] past its fast path: every check, the refresh, the values (out
    /// of line, so that the fast path's call stays small).
    #[inline(never)]
    pub(super) fn get_checked<T>(
        &mut self,
        function: &str,
        access: Access,
        vrs: &[u32],
        out: &mut [T],
        conv: impl Fn(f64) -> T,
    ) -> Status {
        if let Err(s) = self.check_call(function, allowed::GET, vrs.len(), out.len()) {
            return s;
        }
        for &vr in vrs {
            if let Err(s) = self.var_for(function, vr, access) {
                return s;
            }
        }
        if let Err(s) = self.refresh(function) {
            return s;
        }
        if vrs.iter().any(|&vr| self.me.is_lazy(vr)) {
            if let Err(s) = self.fill_lazy(function) {
                return s;
            }
        }
        let n = M::VARIABLES.len();
        for (o, &vr) in out.iter_mut().zip(vrs) {
            // a value reference past the table is the FMI 3.0 `time` (checked above)
            *o = conv(if (vr as usize) < n {
                self.values.raw(vr)
            } else {
                self.time
            });
        }
        Status::Ok
    }

    /// Whether `var` may be set now; `Err` holds the reason.
    #[inline]
    pub(super) fn settable(&self, var: &Var) -> Result<(), String> {
        let phase = self.phase;
        let before_init = matches!(phase, Phase::Instantiated | Phase::InitializationMode);
        // FMI 2.0 3.2.3 / FMI 3.0 3.2: in event mode inputs and tunable parameters, in
        // continuous-time mode continuous Real inputs only
        let at_point = matches!(phase, Phase::StepComplete | Phase::EventMode);
        let ok = match (var.causality, var.variability) {
            (_, Variability::Constant) => false,
            (Causality::Parameter, Variability::Fixed) => before_init,
            (Causality::Parameter, Variability::Tunable) => before_init || at_point,
            (Causality::Input, v) => {
                before_init
                    || at_point
                    || (phase == Phase::ContinuousTimeMode
                        && v == Variability::Continuous
                        && var.ty == VarType::Real)
            }
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(self.not_settable(var))
        }
    }

    /// Why `var` cannot be set now (the message of [`Instance::settable`]).
    #[cold]
    #[inline(never)]
    pub(super) fn not_settable(&self, var: &Var) -> String {
        let f = self.face.names().exit_initialization_mode;
        let phase = self.phase;
        let what = match (var.causality, var.variability) {
            (_, Variability::Constant) => "a constant".to_string(),
            (Causality::Parameter, Variability::Fixed) => {
                format!("a fixed parameter (settable only before {f})")
            }
            (Causality::Parameter, Variability::Tunable) => {
                "a tunable parameter (settable in event mode, not between events)".to_string()
            }
            (Causality::Input, _) => {
                "a discrete input (settable in event mode, not between events)".to_string()
            }
            (Causality::Output, _) => "an output".to_string(),
            (Causality::CalculatedParameter, _) => "a calculated parameter".to_string(),
            (Causality::Local, _) => "a local variable".to_string(),
            (Causality::Independent, _) => "the independent variable".to_string(),
            (c, v) => format!("{c:?}/{v:?}"),
        };
        format!("{} is {what} and cannot be set in state {phase}", var.name)
    }

    pub(crate) fn set_raw(
        &mut self,
        function: &str,
        access: Access,
        vrs: &[u32],
        vals: &[f64],
    ) -> Status {
        if access == Access::Real {
            if let Some(s) = self.set_real_fast(vrs, vals) {
                return s;
            }
        }
        self.set_typed(function, access, vrs, vals, |x| x)
    }

    /// The fast path of `fmi2SetReal`: `Some` when it stored the values (inputs set in step
    /// mode, finite, in bounds), `None` when the full checks must decide.
    #[inline]
    fn set_real_fast(&mut self, vrs: &[u32], vals: &[f64]) -> Option<Status> {
        // the path of the master's every step: inputs set in step mode, finite, in bounds
        // (finite bounds: `lo <= x <= hi` is false for an infinite or NaN `x`)
        if self.phase != Phase::StepComplete || vrs.len() != vals.len() {
            return None;
        }
        // the table and the slots cut to one length: a value reference found in the one
        // indexes the other without a second bounds check
        let n = self.fast.step_set.len().min(self.values.len());
        let bounds = &self.fast.step_set[..n];
        let slots = &mut self.values.as_mut_slice()[..n];
        let ok = |vr: u32, x: f64| {
            bounds
                .get(vr as usize)
                .is_some_and(|&(lo, hi)| x >= lo && x <= hi)
        };
        if vrs.len() <= SET_FUSED {
            // check and store in one pass, each slot's value before kept: a value that
            // fails puts back what the pass stored (in reverse, so a value reference given
            // twice gets its first value back), and the call changes nothing
            let mut before = [0.0; SET_FUSED];
            for (k, (&vr, &x)) in vrs.iter().zip(vals).enumerate() {
                if !ok(vr, x) {
                    for j in (0..k).rev() {
                        slots[vrs[j] as usize] = before[j];
                    }
                    return None;
                }
                let slot = &mut slots[vr as usize];
                before[k] = *slot;
                *slot = x;
            }
        } else {
            if !vrs.iter().zip(vals).all(|(&vr, &x)| ok(vr, x)) {
                return None;
            }
            for (&vr, &x) in vrs.iter().zip(vals) {
                slots[vr as usize] = x;
            }
        }
        if !vrs.is_empty() {
            self.dirty = true;
        }
        Some(Status::Ok)
    }

    /// Validate every value first, then store them all, converting each (no allocation).
    /// Out of line: the fast path of `fmi2SetReal` ([`Instance::set_raw`]) stays small.
    #[inline(never)]
    pub(crate) fn set_typed<T: Copy>(
        &mut self,
        function: &str,
        access: Access,
        vrs: &[u32],
        vals: &[T],
        conv: impl Fn(T) -> f64,
    ) -> Status {
        if let Err(s) = self.check_call(function, allowed::SET, vrs.len(), vals.len()) {
            return s;
        }
        // validate everything first: a rejected call changes nothing
        for (&vr, &x) in vrs.iter().zip(vals) {
            let x = conv(x);
            let var = match self.var_for(function, vr, access) {
                Ok(v) => v,
                Err(s) => return s,
            };
            if let Err(e) = self.settable(var) {
                return self.fail(format_args!("{function}: {e}"));
            }
            if let Err(e) = check_value(var, x, enum_items::<M>(var)) {
                return self.fail(format_args!("{function}: {e}; value not applied"));
            }
        }
        self.store(vrs, vals, conv);
        Status::Ok
    }

    /// Store checked values; the outputs that depend on them are stale until refreshed.
    pub(super) fn store<T: Copy>(&mut self, vrs: &[u32], vals: &[T], conv: impl Fn(T) -> f64) {
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.values.set_raw(vr, conv(x));
        }
        if !vrs.is_empty() {
            self.dirty = true;
        }
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let f = self.face.names().get_real;
        self.get_raw(f, Access::Real, vrs, out)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        if self.log.calls_enabled() {
            self.trace_set_real(vrs, vals);
        }
        if let Some(s) = self.set_real_fast(vrs, vals) {
            return s;
        }
        self.set_real_checked(vrs, vals)
    }

    /// Log `fmi2SetReal`'s call (under `logFmiCalls`).
    #[cold]
    #[inline(never)]
    fn trace_set_real(&mut self, vrs: &[u32], vals: &[f64]) {
        let f = self.face.names().set_real;
        self.trace(format_args!("{f}(vr={vrs:?}, value={vals:?})"));
    }

    /// `fmi2SetReal` past its fast path: every check ([`Instance::set_typed`]).
    #[inline(never)]
    fn set_real_checked(&mut self, vrs: &[u32], vals: &[f64]) -> Status {
        let f = self.face.names().set_real;
        self.set_typed(f, Access::Real, vrs, vals, |x| x)
    }

    /// `fmi2GetInteger` (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        let f = self.face.names().get_integer;
        self.get_typed(f, Access::Integer, vrs, out, |x| x as i32)
    }

    /// `fmi2SetInteger` (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        let f = self.face.names().set_integer;
        self.trace(format_args!("{f}(vr={vrs:?}, value={vals:?})"));
        self.set_typed(f, Access::Integer, vrs, vals, f64::from)
    }

    /// `fmi3GetInt32` (Integer variables).
    pub fn get_int32(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        let f = self.face.names().get_integer;
        self.get_typed(f, Access::Int32, vrs, out, |x| x as i32)
    }

    /// `fmi3SetInt32` (Integer variables).
    pub fn set_int32(&mut self, vrs: &[u32], vals: &[i32]) -> Status {
        let f = self.face.names().set_integer;
        self.trace(format_args!("{f}(vr={vrs:?}, value={vals:?})"));
        self.set_typed(f, Access::Int32, vrs, vals, f64::from)
    }

    /// `fmi3GetInt64` (Enumeration variables, as FMI 3.0 reads them).
    pub fn get_int64(&mut self, vrs: &[u32], out: &mut [i64]) -> Status {
        let f = self.face.names().get_enumeration;
        self.get_typed(f, Access::Int64, vrs, out, |x| x as i64)
    }

    /// `fmi3SetInt64` (Enumeration variables). A value beyond the 32-bit items is refused
    /// by the item check (no item has it).
    pub fn set_int64(&mut self, vrs: &[u32], vals: &[i64]) -> Status {
        let f = self.face.names().set_enumeration;
        self.trace(format_args!("{f}(vr={vrs:?}, value={vals:?})"));
        self.set_typed(f, Access::Int64, vrs, vals, |x| x as f64)
    }

    /// After `fmi3DoStep`: whether the FMU asks the master to end the simulation (a step was
    /// discarded: the instance is back at the last good point, see [`Instance::terminated`]),
    /// and the time of the last successful step.
    pub fn step_outcome(&self) -> (bool, f64) {
        (self.phase == Phase::StepFailed, self.last_successful_time)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        let f = self.face.names().get_boolean;
        self.get_typed(f, Access::Boolean, vrs, out, |x| x != 0.0)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[bool]) -> Status {
        let f = self.face.names().set_boolean;
        self.trace(format_args!("{f}(vr={vrs:?}, value={vals:?})"));
        self.set_typed(f, Access::Boolean, vrs, vals, |b| f64::from(u8::from(b)))
    }

    /// `fmi2GetString`: this layer's models have no String variables, so any value
    /// reference is unknown.
    pub fn get_string(&mut self, vrs: &[u32]) -> Status {
        let f = self.face.names().get_string;
        self.no_variables_of(f, true, vrs, "String")
    }

    /// `fmi2SetString`: see [`Instance::get_string`].
    pub fn set_string(&mut self, vrs: &[u32]) -> Status {
        let f = self.face.names().set_string;
        self.no_variables_of(f, false, vrs, "String")
    }

    /// A getter (`get`) or setter of a type the model has no variables of: allowed where
    /// every getter (setter) is, `Ok` for no value references, else an unknown one.
    pub fn no_variables_of(&mut self, function: &str, get: bool, vrs: &[u32], ty: &str) -> Status {
        let states = if get { allowed::GET } else { allowed::SET };
        if let Err(s) = self.allowed(function, states) {
            return s;
        }
        match vrs.first() {
            Some(vr) => self.fail(format_args!(
                "{function}: unknown value reference {vr} (the model has no {ty} variables)"
            )),
            None => Status::Ok,
        }
    }

    /// Set a variable by name (Real, Integer, Enumeration or Boolean as f64) — a convenience
    /// for in-process masters and tests; the same rules as the typed setters apply.
    pub fn set_by_name(&mut self, name: &str, x: f64) -> Status {
        let Some(var) = crate::model::find_var(M::VARIABLES, name) else {
            return self.fail(format_args!("set_by_name: unknown variable {name}"));
        };
        let access = match var.ty {
            VarType::Real => Access::Real,
            VarType::Integer | VarType::Enumeration(_) => Access::Integer,
            VarType::Boolean => Access::Boolean,
        };
        self.set_raw("set_by_name", access, &[var.vr], &[x])
    }

    /// Get a variable by name as f64 (see [`Instance::set_by_name`]).
    pub fn get_by_name(&mut self, name: &str) -> Result<f64, Status> {
        let Some(var) = crate::model::find_var(M::VARIABLES, name) else {
            return Err(self.fail(format_args!("get_by_name: unknown variable {name}")));
        };
        let access = match var.ty {
            VarType::Real => Access::Real,
            VarType::Integer | VarType::Enumeration(_) => Access::Integer,
            VarType::Boolean => Access::Boolean,
        };
        let mut out = [0.0];
        match self.get_raw("get_by_name", access, &[var.vr], &mut out) {
            Status::Ok => Ok(out[0]),
            s => Err(s),
        }
    }
}
