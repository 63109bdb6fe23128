//! The life cycle: setup, initialization, terminate, reset, debug logging.

use super::*;

impl<M: Model> Instance<M> {
    // ---------------------------------------------------------------- life cycle

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let f = self.face.names().setup_experiment;
        self.trace(format_args!(
            "{f}(tolerance={tolerance:?}, startTime={start}, stopTime={stop:?})"
        ));
        if let Err(s) = self.allowed(f, allowed::SETUP) {
            return s;
        }
        if !start.is_finite() {
            return self.fail(format_args!("{f}: startTime = {start} is not finite"));
        }
        if let Some(tol) = tolerance {
            if !tol.is_finite() || tol <= 0.0 {
                return self.fail(format_args!(
                    "{f}: tolerance = {tol} must be finite and > 0"
                ));
            }
        }
        if let Some(stop) = stop {
            if !stop.is_finite() || stop < start {
                return self.fail(format_args!(
                    "{f}: stopTime = {stop} must be finite and >= startTime = {start}"
                ));
            }
        }
        self.tolerance = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.model_time = start;
        self.clock = StepClock::start(start);
        self.last_successful_time = start;
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        let f = self.face.names().enter_initialization_mode;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.allowed(f, allowed::SETUP) {
            return s;
        }
        self.phase = Phase::InitializationMode;
        self.dirty = true;
        Status::Ok
    }

    /// `fmi3EnterInitializationMode`: the experiment (checked as by
    /// [`Instance::setup_experiment`]) and the change to initialization mode in one call.
    pub fn enter_initialization_mode_with(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        match self.setup_experiment(tolerance, start, stop) {
            Status::Ok => {
                self.phase = Phase::InitializationMode;
                self.dirty = true;
                Status::Ok
            }
            s => s,
        }
    }

    /// `fmi2ExitInitializationMode`: validates the parameters and computes the outputs.
    pub fn exit_initialization_mode(&mut self) -> Status {
        let f = self.face.names().exit_initialization_mode;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.allowed(f, allowed::EXIT_INIT) {
            return s;
        }
        match self.run_initialize() {
            Ok(()) if self.interface == Interface::ModelExchange => {
                self.enter_initial_event_mode();
                Status::Ok
            }
            Ok(()) => {
                self.phase = Phase::StepComplete;
                self.time = self.start_time;
                self.model_time = self.start_time;
                self.clock = StepClock::start(self.start_time);
                self.last_successful_time = self.start_time;
                Status::Ok
            }
            Err(e) => {
                self.phase = Phase::Error;
                self.fail(format_args!("{f}: {}", e.message))
            }
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        let f = self.face.names().terminate;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.allowed(f, allowed::TERMINATE) {
            return s;
        }
        self.phase = Phase::Terminated;
        Status::Ok
    }

    /// `fmi2Reset`: back to the condition right after `fmi2Instantiate`, every start value
    /// restored.
    pub fn reset(&mut self) -> Status {
        let f = self.face.names().reset;
        self.trace(format_args!("{f}()"));
        if let Err(s) = self.allowed(f, allowed::ANY) {
            return s;
        }
        self.model = M::new();
        self.values.reset(M::VARIABLES);
        self.phase = Phase::Instantiated;
        self.error_cause = None;
        self.time = 0.0;
        self.model_time = 0.0;
        self.clock = StepClock::start(0.0);
        self.start_time = 0.0;
        self.stop_time = None;
        self.tolerance = None;
        self.last_successful_time = 0.0;
        self.dirty = true;
        self.log
            .at_instantiation(self.face, self.logging_on_at_instantiate);
        Status::Ok
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        let f = self.face.names().set_debug_logging;
        self.trace(format_args!(
            "{f}(loggingOn={on}, categories={categories:?})"
        ));
        if let Err(s) = self.allowed(f, allowed::ANY) {
            return s;
        }
        if categories.is_empty() {
            self.log.set_all(on);
            return Status::Ok;
        }
        // check all names first so that an unknown one changes nothing
        if let Some(bad) = categories.iter().find(|c| !self.log.names.contains(c)) {
            let known = self.log.names.join(", ");
            return self.fail(format_args!(
                "{f}: unknown log category \"{bad}\" (known: {known})"
            ));
        }
        for c in categories {
            self.log.set(c, on);
        }
        Status::Ok
    }
}
