//! Stepping: `fmi2DoStep` and the step status.

use super::*;

impl<M: Model> Instance<M> {
    // ---------------------------------------------------------------- stepping

    /// `fmi2DoStep`: advance from `t` to `t + h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if self.log.calls_enabled() {
            self.trace_do_step(t, h);
        }
        // the path of every good step: the conditions of the checks below, in one test (the
        // checks, out of line, give the refusal of the first that fails)
        let stop_ok = |t_end: f64| match self.stop_time {
            Some(stop) => t_end <= stop + TIME_RTOL * stop.abs().max(1.0),
            None => true,
        };
        let good = self.interface != Interface::ModelExchange
            && allowed::DO_STEP.contains(&self.phase)
            && t.is_finite()
            && h.is_finite()
            && h > 0.0
            && (t - self.time).abs() <= TIME_RTOL * self.time.abs().max(1.0)
            && t + h > t
            && stop_ok(t + h);
        if !good {
            if let Err(s) = self.do_step_checks(t, h) {
                return s;
            }
        }
        self.do_step_checked(t, h)
    }

    /// Log `fmi2DoStep`'s call (under `logFmiCalls`).
    #[cold]
    #[inline(never)]
    fn trace_do_step(&mut self, t: f64, h: f64) {
        let f = self.face.names().do_step;
        self.trace(format_args!(
            "{f}(currentCommunicationPoint={t}, communicationStepSize={h})"
        ));
    }

    /// [`Instance::do_step`]'s checks, in the order they are reported: the first that fails is
    /// the error.
    #[cold]
    #[inline(never)]
    fn do_step_checks(&mut self, t: f64, h: f64) -> Result<(), Status> {
        let f = self.face.names().do_step;
        let g = self.face.names().setup_experiment;
        self.allowed_cs(f, allowed::DO_STEP)?;
        if !t.is_finite() || !h.is_finite() {
            return Err(self.fail(format_args!(
                "{f}: currentCommunicationPoint = {t} and communicationStepSize = {h} must be finite"
            )));
        }
        if h <= 0.0 {
            return Err(self.fail(format_args!("{f}: communicationStepSize = {h} must be > 0")));
        }
        let tol = TIME_RTOL * self.time.abs().max(1.0);
        if (t - self.time).abs() > tol {
            let now = self.time;
            return Err(self.fail(format_args!(
                "{f}: currentCommunicationPoint = {t} does not match the end of the last step (t = {now})"
            )));
        }
        let t_end = t + h;
        if t_end <= t {
            return Err(self.fail(format_args!(
                "{f}: communicationStepSize = {h} is too small to advance from t = {t}"
            )));
        }
        if let Some(stop) = self.stop_time {
            if t_end > stop + TIME_RTOL * stop.abs().max(1.0) {
                return Err(self.fail(format_args!(
                    "{f}: the step to t = {t_end} goes beyond the stop time {stop} set in {g}"
                )));
            }
        }
        Ok(())
    }

    /// [`Instance::do_step`] past its checks.
    #[inline]
    fn do_step_checked(&mut self, t: f64, h: f64) -> Status {
        let t_end = t + h;
        // Inputs set since the last point need no refresh of the direct-feedthrough outputs
        // first: the step leaves every output at t + h ([`Model::do_step`]), computed from the
        // inputs as set now.
        // the model computes on the FMU's own grid (clock.rs): the master's point is the
        // clock's, a step within STEP_RTOL of the previous one is that one
        let t_model = self.clock.now();
        let (h_model, clock) = self.clock.advance(h);
        let r = self.run_model(
            || format!("the step to t = {t_end}"),
            |m, v, log| m.do_step(v, t_model, h_model, log),
        );
        match r {
            Ok(()) => {
                self.time = t_end;
                self.model_time = t_model + h_model;
                self.clock = clock;
                self.last_successful_time = t_end;
                self.dirty = false;
                Status::Ok
            }
            Err(e) => {
                // nothing half-computed (run_model restored model and values): the outputs
                // keep the values of the last good communication point
                let f = self.face.names().do_step;
                self.last_successful_time = self.time;
                if e.discard {
                    self.phase = Phase::StepFailed;
                    self.log.discard(format_args!("{f}: {}", e.message));
                    Status::Discard
                } else {
                    self.phase = Phase::Error;
                    self.fail(format_args!("{f}: {}", e.message))
                }
            }
        }
    }

    /// `fmi2CancelStep`: never valid (steps are synchronous, never pending).
    pub fn cancel_step(&mut self) -> Status {
        let phase = self.phase;
        self.fail(format_args!(
            "fmi2CancelStep: not allowed in state {phase}: fmi2DoStep is synchronous and never returns fmi2Pending"
        ))
    }

    /// `fmi2GetRealStatus`: only `fmi2LastSuccessfulTime`.
    pub fn last_successful_time(&mut self) -> Result<f64, Status> {
        self.allowed_cs("fmi2GetRealStatus", allowed::STATUS)?;
        Ok(self.last_successful_time)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: true after a step was discarded.
    pub fn terminated(&mut self) -> Result<bool, Status> {
        self.allowed_cs("fmi2GetBooleanStatus", allowed::STATUS)?;
        Ok(self.phase == Phase::StepFailed)
    }
}
