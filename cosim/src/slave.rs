//! The co-simulation calls the loop makes, as a trait (FMI 2.0 names; an FMI 3.0 slave sets
//! [`Slave::FMI3`] and a failure is then reported with FMI 3.0 names, [`fmi3_names`]).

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
    /// The slave speaks FMI 3.0 (failures are reported with FMI 3.0 names).
    const FMI3: bool = false;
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

/// A failed call's description and status in FMI 3.0 names: `fmi2GetReal` is
/// `fmi3GetFloat64`, `fmi2SetReal` `fmi3SetFloat64`, `fmi2SetupExperiment` (whose times
/// FMI 3.0 passes to it) `fmi3EnterInitializationMode`, every other `fmi2X` `fmi3X`; the
/// statuses `fmi3OK` ... `fmi3Fatal`.
pub fn fmi3_names(call: &str, status: &'static str) -> (String, &'static str) {
    let call = call
        .replace("fmi2GetReal", "fmi3GetFloat64")
        .replace("fmi2SetReal", "fmi3SetFloat64")
        .replace("fmi2GetInteger", "fmi3GetInt32")
        .replace("fmi2SetupExperiment", "fmi3EnterInitializationMode")
        .replace("fmi2", "fmi3");
    let status = match status {
        "fmi2OK" => "fmi3OK",
        "fmi2Warning" => "fmi3Warning",
        "fmi2Discard" => "fmi3Discard",
        "fmi2Error" => "fmi3Error",
        "fmi2Fatal" => "fmi3Fatal",
        s => s,
    };
    (call, status)
}
