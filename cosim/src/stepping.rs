//! Initialization and the stepping loop of docs/scenario-format.md ("The loop").

use crate::wiring::{Ports, C2P, CONTROLLER_OUTPUTS, NREF, P2C, PLANT_OUTPUTS};
use crate::{Algorithm, Clock, Slave, Status, Typed};

/// Which FMU of the loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
}

impl Side {
    /// "plant" or "controller".
    pub fn as_str(self) -> &'static str {
        match self {
            Side::Plant => "plant",
            Side::Controller => "controller",
        }
    }
}

/// A non-OK status (or a non-finite value) that ended the run.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub side: Side,
    /// The FMI call with its arguments.
    pub call: String,
    /// Simulation time of the call (the communication point for fmi2DoStep).
    pub time: f64,
    /// "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal", "fmi2Pending" or
    /// "non-finite value".
    pub status: &'static str,
}

/// What to run: the experiment, the algorithm and the start values.
#[derive(Clone, Copy, Debug)]
pub struct Setup<'a> {
    pub algorithm: Algorithm,
    pub clock: Clock,
    /// `start_time`.
    pub start: f64,
    /// stopTime of fmi2SetupExperiment (`start_time + duration`).
    pub stop: f64,
    /// The communication step `step`.
    pub h: f64,
    /// Number of steps N.
    pub steps: u64,
    /// Start values set before fmi2EnterInitializationMode, in order.
    pub plant_start: &'a [(u32, Typed)],
    pub controller_start: &'a [(u32, Typed)],
    /// Value references of the wiring.
    pub ports: Ports,
}

/// The values last moved between the two slaves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exchange {
    /// Plant outputs set into the controller ([`PLANT_OUTPUTS`]).
    pub to_controller: [f64; P2C],
    /// Controller outputs set into the plant ([`CONTROLLER_OUTPUTS`]).
    pub to_plant: [f64; C2P],
}

/// Whether the run goes on after an observation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// End the run here (no failure; both slaves are terminated).
    Stop,
}

/// Sees the two slaves after initialization (`steps = 0`, `t = start_time`) and after every
/// step (`steps = k + 1`, `t = t_k+1`, after the whole step).
pub trait Observer<P, C> {
    fn observe(
        &mut self,
        steps: u64,
        t: f64,
        plant: &mut P,
        controller: &mut C,
        x: &Exchange,
    ) -> Result<Flow, Failure>;
}

/// Observes nothing.
impl<P, C> Observer<P, C> for () {
    #[inline]
    fn observe(
        &mut self,
        _: u64,
        _: f64,
        _: &mut P,
        _: &mut C,
        _: &Exchange,
    ) -> Result<Flow, Failure> {
        Ok(Flow::Continue)
    }
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Steps completed.
    pub steps: u64,
    /// The call that ended the run early, if one did (fmi2Terminate included).
    pub failure: Option<Failure>,
    /// The values moved last.
    pub exchange: Exchange,
}

/// Check one call; the description is built only when it failed.
macro_rules! call {
    ($side:expr, $time:expr, $res:expr, $($desc:tt)+) => {
        match $res {
            Status::Ok => {}
            st => {
                return Err(Failure {
                    side: $side,
                    call: format!($($desc)+),
                    time: $time,
                    status: st.name(),
                })
            }
        }
    };
}

/// End the run when a value read from a slave is not finite.
macro_rules! finite {
    ($side:expr, $time:expr, $buf:expr, $names:expr, $what:expr) => {
        if !$buf.iter().all(|x: &f64| x.is_finite()) {
            return Err(non_finite($side, $time, &$buf, &$names, $what));
        }
    };
}

#[cold]
fn non_finite(side: Side, time: f64, buf: &[f64], names: &[&str], what: &str) -> Failure {
    let bad: Vec<String> = names
        .iter()
        .zip(buf)
        .filter(|(_, x)| !x.is_finite())
        .map(|(n, x)| format!("{n} = {x}"))
        .collect();
    Failure {
        side,
        call: format!("{what} gave non-finite {}", bad.join(", ")),
        time,
        status: "non-finite value",
    }
}

/// Run the loop on two instantiated slaves: setup, start values, initialization, `steps`
/// steps, fmi2Terminate. `reference` (an external reference `[x, y, z, psi]` of `t`) is set
/// into the controller's reference inputs when given. A non-OK status, a non-finite value
/// moved, or an observer's error ends the run and is the outcome's failure; no allocation and
/// no formatting unless that happens.
pub fn run<P, C, R, O>(
    setup: &Setup<'_>,
    plant: &mut P,
    controller: &mut C,
    reference: Option<R>,
    observer: &mut O,
) -> Outcome
where
    P: Slave,
    C: Slave,
    R: Fn(f64) -> [f64; NREF],
    O: Observer<P, C>,
{
    let mut steps = 0u64;
    let mut x = Exchange {
        to_controller: [0.0; P2C],
        to_plant: [0.0; C2P],
    };
    let r = stepping(
        setup,
        plant,
        controller,
        reference.as_ref(),
        observer,
        &mut steps,
        &mut x,
    );
    let failure = match r {
        Ok(()) => {
            // the end of the last step (as the master reported it before the clock existed)
            let t_end = if steps == setup.steps {
                setup.start + setup.steps as f64 * setup.h
            } else {
                setup.clock.point(setup.start, setup.h, steps)
            };
            let p = plant.terminate();
            let c = controller.terminate();
            [(Side::Plant, p), (Side::Controller, c)]
                .into_iter()
                .find(|(_, s)| *s != Status::Ok)
                .map(|(side, s)| Failure {
                    side,
                    call: "fmi2Terminate()".into(),
                    time: t_end,
                    status: s.name(),
                })
        }
        Err(f) => Some(f),
    };
    Outcome {
        steps,
        failure,
        exchange: x,
    }
}

#[allow(clippy::too_many_arguments)] // the loop's state, borrowed separately
#[inline(always)]
fn stepping<P, C, R, O>(
    setup: &Setup<'_>,
    p: &mut P,
    c: &mut C,
    reference: Option<&R>,
    observer: &mut O,
    steps: &mut u64,
    x: &mut Exchange,
) -> Result<(), Failure>
where
    P: Slave,
    C: Slave,
    R: Fn(f64) -> [f64; NREF],
    O: Observer<P, C>,
{
    const P_: Side = Side::Plant;
    const C_: Side = Side::Controller;
    let (start, h, stop) = (setup.start, setup.h, setup.stop);
    let ports = &setup.ports;

    // 1. setup
    call!(P_, start, p.setup_experiment(start, stop),
        "fmi2SetupExperiment(toleranceDefined = false, startTime = {start}, stopTimeDefined = true, stopTime = {stop})");
    call!(C_, start, c.setup_experiment(start, stop),
        "fmi2SetupExperiment(toleranceDefined = false, startTime = {start}, stopTimeDefined = true, stopTime = {stop})");
    // 2. start values
    for &(vr, v) in setup.plant_start {
        call!(
            P_,
            start,
            p.set_start(vr, v),
            "fmi2Set (vr = {vr}, value = {v:?})"
        );
    }
    for &(vr, v) in setup.controller_start {
        call!(
            C_,
            start,
            c.set_start(vr, v),
            "fmi2Set (vr = {vr}, value = {v:?})"
        );
    }
    // 3.
    call!(
        P_,
        start,
        p.enter_initialization_mode(),
        "fmi2EnterInitializationMode()"
    );
    call!(
        C_,
        start,
        c.enter_initialization_mode(),
        "fmi2EnterInitializationMode()"
    );
    // 4.
    call!(
        P_,
        start,
        p.get_real(&ports.plant_out, &mut x.to_controller),
        "fmi2GetReal(meas_* and rates, in initialization mode)"
    );
    finite!(
        P_,
        start,
        x.to_controller,
        PLANT_OUTPUTS,
        "fmi2GetReal(meas_* and rates)"
    );
    call!(
        C_,
        start,
        c.set_real(&ports.controller_in, &x.to_controller),
        "fmi2SetReal(meas_* and rates = {:?}, in initialization mode)",
        x.to_controller
    );
    if let Some(f) = reference {
        let r = f(start);
        call!(
            C_,
            start,
            c.set_real(&ports.reference_in, &r),
            "fmi2SetReal(x_ref y_ref z_ref psi_ref = {r:?})"
        );
    }
    // 5.
    call!(
        P_,
        start,
        p.exit_initialization_mode(),
        "fmi2ExitInitializationMode()"
    );
    call!(
        C_,
        start,
        c.exit_initialization_mode(),
        "fmi2ExitInitializationMode()"
    );
    // 6.
    call!(
        C_,
        start,
        c.get_real(&ports.controller_out, &mut x.to_plant),
        "fmi2GetReal(omega1..4)"
    );
    finite!(
        C_,
        start,
        x.to_plant,
        CONTROLLER_OUTPUTS,
        "fmi2GetReal(omega1..4)"
    );
    call!(
        P_,
        start,
        p.set_real(&ports.plant_in, &x.to_plant),
        "fmi2SetReal(omega1..4 = {:?})",
        x.to_plant
    );
    // 7.
    if observer.observe(0, start, p, c, x)? == Flow::Stop {
        return Ok(());
    }

    for k in 0..setup.steps {
        let t = setup.clock.point(start, h, k);
        let t1 = setup.clock.point(start, h, k + 1);
        let h = setup.clock.step(start, h, k);
        match setup.algorithm {
            Algorithm::GaussSeidel => {
                call!(P_, t, p.do_step(t, h),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                call!(
                    P_,
                    t1,
                    p.get_real(&ports.plant_out, &mut x.to_controller),
                    "fmi2GetReal(meas_* and rates)"
                );
                finite!(
                    P_,
                    t1,
                    x.to_controller,
                    PLANT_OUTPUTS,
                    "fmi2GetReal(meas_* and rates)"
                );
                call!(
                    C_,
                    t1,
                    c.set_real(&ports.controller_in, &x.to_controller),
                    "fmi2SetReal(meas_* and rates = {:?})",
                    x.to_controller
                );
                if let Some(f) = reference {
                    let r = f(t1);
                    call!(
                        C_,
                        t1,
                        c.set_real(&ports.reference_in, &r),
                        "fmi2SetReal(x_ref y_ref z_ref psi_ref = {r:?})"
                    );
                }
                call!(C_, t, c.do_step(t, h),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                call!(
                    C_,
                    t1,
                    c.get_real(&ports.controller_out, &mut x.to_plant),
                    "fmi2GetReal(omega1..4)"
                );
                finite!(
                    C_,
                    t1,
                    x.to_plant,
                    CONTROLLER_OUTPUTS,
                    "fmi2GetReal(omega1..4)"
                );
                call!(
                    P_,
                    t1,
                    p.set_real(&ports.plant_in, &x.to_plant),
                    "fmi2SetReal(omega1..4 = {:?})",
                    x.to_plant
                );
            }
            Algorithm::Jacobi => {
                call!(
                    P_,
                    t,
                    p.get_real(&ports.plant_out, &mut x.to_controller),
                    "fmi2GetReal(meas_* and rates)"
                );
                finite!(
                    P_,
                    t,
                    x.to_controller,
                    PLANT_OUTPUTS,
                    "fmi2GetReal(meas_* and rates)"
                );
                call!(
                    C_,
                    t,
                    c.get_real(&ports.controller_out, &mut x.to_plant),
                    "fmi2GetReal(omega1..4)"
                );
                finite!(
                    C_,
                    t,
                    x.to_plant,
                    CONTROLLER_OUTPUTS,
                    "fmi2GetReal(omega1..4)"
                );
                call!(
                    C_,
                    t,
                    c.set_real(&ports.controller_in, &x.to_controller),
                    "fmi2SetReal(meas_* and rates = {:?})",
                    x.to_controller
                );
                call!(
                    P_,
                    t,
                    p.set_real(&ports.plant_in, &x.to_plant),
                    "fmi2SetReal(omega1..4 = {:?})",
                    x.to_plant
                );
                if let Some(f) = reference {
                    let r = f(t);
                    call!(
                        C_,
                        t,
                        c.set_real(&ports.reference_in, &r),
                        "fmi2SetReal(x_ref y_ref z_ref psi_ref = {r:?})"
                    );
                }
                call!(P_, t, p.do_step(t, h),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                call!(C_, t, c.do_step(t, h),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
            }
        }
        *steps = k + 1;
        if observer.observe(k + 1, t1, p, c, x)? == Flow::Stop {
            return Ok(());
        }
    }
    Ok(())
}
