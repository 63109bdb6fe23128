//! The FMI 2.0 co-simulation calls the loop makes, as a trait.

/// The status of an FMI call (`fmi2Status`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    /// The standard's name (`fmi2OK`, `fmi2Warning`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// A start value to set, already type-checked against the variable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Typed {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One FMU instance as the loop drives it. Every call returns its status; the loop goes on
/// only on [`Status::Ok`] (docs/scenario-format.md: any other status ends the run).
pub trait Slave {
    /// `fmi2SetupExperiment(toleranceDefined = false, start, stopTimeDefined = true, stop)`.
    fn setup_experiment(&mut self, start: f64, stop: f64) -> Status;
    /// `fmi2SetReal`, `fmi2SetInteger` or `fmi2SetBoolean` of one value.
    fn set_start(&mut self, vr: u32, value: Typed) -> Status;
    /// `fmi2EnterInitializationMode`.
    fn enter_initialization_mode(&mut self) -> Status;
    /// `fmi2ExitInitializationMode`.
    fn exit_initialization_mode(&mut self) -> Status;
    /// `fmi2GetReal` (`out.len() == vrs.len()`).
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status;
    /// `fmi2SetReal` (`values.len() == vrs.len()`).
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status;
    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    fn do_step(&mut self, t: f64, h: f64) -> Status;
    /// `fmi2Terminate`.
    fn terminate(&mut self) -> Status;
}
