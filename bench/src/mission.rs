//! The paper mission's closed loop (Gauss-Seidel, `docs/scenario-format.md` "The loop") at
//! three levels of the stack: the bare models (their own loop: they are no slaves), and the
//! shared loop `cosim::run` over `fmi_cs::Instance` and over the C entry points. Each returns what the flight ended with, so that the three can
//! be checked against each other and the optimizer cannot drop the work.

use cosim::wiring::{CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, NREF, PLANT_INPUTS, PLANT_OUTPUTS};
use cosim::{typed_by_name, Algorithm, Clock, Exchange, Failure, Flow, Observer, Setup, Slave};
use fmi_cs::{Instance, Log, Model, Values};
use fmu_controller::Controller;
use fmu_plant::Plant;

use crate::abi::Fmu;
use crate::{ports, vrs, PLANT_MISSION};

/// One flight: duration, communication step, and optionally the `max_internal_step` of
/// both FMUs (`None`: their defaults, 1 ms each).
#[derive(Clone, Copy, Debug)]
pub struct Mission {
    pub t_end: f64,
    pub h: f64,
    pub max_internal_step: Option<f64>,
}

impl Default for Mission {
    /// The paper mission: 120 s at a 1 ms communication step, default internal steps.
    fn default() -> Self {
        Mission {
            t_end: 120.0,
            h: 1e-3,
            max_internal_step: None,
        }
    }
}

impl Mission {
    /// Number of communication steps.
    pub fn steps(&self) -> usize {
        (self.t_end / self.h).round() as usize
    }

    fn plant_params(&self) -> Vec<(&'static str, f64)> {
        let mut p = PLANT_MISSION.to_vec();
        if let Some(m) = self.max_internal_step {
            p.push(("max_internal_step", m));
        }
        p
    }

    fn controller_params(&self) -> Vec<(&'static str, f64)> {
        match self.max_internal_step {
            Some(m) => vec![("max_internal_step", m)],
            None => vec![],
        }
    }
}

/// What a flight ended with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    /// Communication steps completed.
    pub steps: usize,
    /// The plant's `meas_x, meas_y, meas_z` at the end.
    pub end: [f64; 3],
}

/// The two model crates' [`Model`] methods on their value stores: no FMI layer, no
/// backups, no checks (what the layer calls, in the order `Instance` calls it).
pub fn run_models(m: &Mission) -> Outcome {
    let mut pv = Values::from_start(Plant::VARIABLES);
    let mut cv = Values::from_start(Controller::VARIABLES);
    let mut plog = Log::silent(Plant::INFO.log_categories);
    let mut clog = Log::silent(Controller::INFO.log_categories);
    for (k, x) in m.plant_params() {
        pv.set_raw(vrs::<Plant, 1>(&[k])[0], x);
    }
    for (k, x) in m.controller_params() {
        cv.set_raw(vrs::<Controller, 1>(&[k])[0], x);
    }
    let p_meas = vrs::<Plant, 12>(&PLANT_OUTPUTS);
    let c_meas = vrs::<Controller, 12>(&CONTROLLER_INPUTS);
    let p_omega = vrs::<Plant, 4>(&PLANT_INPUTS);
    let c_omega = vrs::<Controller, 4>(&CONTROLLER_OUTPUTS);
    let mut plant = Plant::new();
    let mut ctrl = Controller::new();
    plant.initialize(&mut pv, 0.0, &mut plog).unwrap();
    for i in 0..12 {
        cv.set_raw(c_meas[i], pv.raw(p_meas[i]));
    }
    ctrl.initialize(&mut cv, 0.0, &mut clog).unwrap();
    let n = m.steps();
    let copy_omega = |pv: &mut Values, cv: &Values| {
        for i in 0..4 {
            pv.set_raw(p_omega[i], cv.raw(c_omega[i]));
        }
    };
    copy_omega(&mut pv, &cv);
    for k in 0..n {
        let t = k as f64 * m.h;
        plant.update_outputs(&mut pv, t, &mut plog).unwrap();
        plant.do_step(&mut pv, t, m.h, &mut plog).unwrap();
        for i in 0..12 {
            cv.set_raw(c_meas[i], pv.raw(p_meas[i]));
        }
        ctrl.update_outputs(&mut cv, t, &mut clog).unwrap();
        ctrl.do_step(&mut cv, t, m.h, &mut clog).unwrap();
        copy_omega(&mut pv, &cv);
    }
    Outcome {
        steps: n,
        end: [pv.raw(p_meas[0]), pv.raw(p_meas[1]), pv.raw(p_meas[2])],
    }
}

/// The paper mission's run of the shared loop (`cosim::run`): Gauss-Seidel, `[0, t_end]`,
/// the start values of `m` set before initialization.
fn flight<P: Slave, C: Slave, O: Observer<P, C>>(
    m: &Mission,
    plant: &mut P,
    ctrl: &mut C,
    observer: &mut O,
) -> cosim::Outcome {
    let typed = |k: &str, x: f64, p: bool| {
        if p {
            typed_by_name::<Plant>(k, x)
        } else {
            typed_by_name::<Controller>(k, x)
        }
        .unwrap_or_else(|| panic!("no variable {k}"))
    };
    let ps: Vec<_> = m
        .plant_params()
        .into_iter()
        .map(|(k, x)| typed(k, x, true))
        .collect();
    let cs: Vec<_> = m
        .controller_params()
        .into_iter()
        .map(|(k, x)| typed(k, x, false))
        .collect();
    let setup = Setup {
        algorithm: Algorithm::GaussSeidel,
        clock: Clock::Exact,
        start: 0.0,
        stop: m.t_end,
        h: m.h,
        steps: m.steps() as u64,
        plant_start: &ps,
        controller_start: &cs,
        ports: ports(),
    };
    let o = cosim::run(&setup, plant, ctrl, NO_REFERENCE, observer);
    if let Some(f) = &o.failure {
        panic!(
            "{} {} returned {} at t = {}",
            f.side.as_str(),
            f.call,
            f.status,
            f.time
        );
    }
    o
}

/// No external reference (the controller's own helix).
const NO_REFERENCE: Option<fn(f64) -> [f64; NREF]> = None;

/// The plant's `meas_x, meas_y, meas_z` among the values moved last.
fn end_point(o: &cosim::Outcome) -> [f64; 3] {
    ["meas_x", "meas_y", "meas_z"].map(|n| {
        let i = PLANT_OUTPUTS
            .iter()
            .position(|w| *w == n)
            .unwrap_or_else(|| panic!("wiring.json does not wire {n}"));
        o.exchange.to_controller[i]
    })
}

/// Through `fmi_cs::Instance` (every FMI rule, rollback backups, finiteness checks), no
/// FFI: the shared loop, as the controller's closed-loop tests fly it, without the figures.
pub fn run_instance(m: &Mission) -> Outcome {
    let mut plant = Instance::<Plant>::new("plant", Log::silent(Plant::INFO.log_categories), false);
    let mut ctrl = Instance::<Controller>::new(
        "controller",
        Log::silent(Controller::INFO.log_categories),
        false,
    );
    let o = flight(m, &mut plant, &mut ctrl, &mut ());
    Outcome {
        steps: o.steps as usize,
        end: end_point(&o),
    }
}

/// Through the FMI 2.0 C entry points (`fmi_cs::abi`), in process: what a native master
/// does with the packed `.so`s, without `dlopen`; the shared loop.
pub fn run_abi(m: &Mission) -> Outcome {
    let mut plant = Fmu::<Plant>::instantiate("plant");
    let mut ctrl = Fmu::<Controller>::instantiate("controller");
    let o = flight(m, &mut plant, &mut ctrl, &mut ());
    Outcome {
        steps: o.steps as usize,
        end: end_point(&o),
    }
}

/// The inputs each FMU received in a flight through [`run_abi`]'s loop, for benchmarks that
/// step one FMU alone on the mission's trajectory.
pub struct Recording {
    /// The plant's wired outputs at the start (the controller's inputs at initialization).
    pub meas0: [f64; 12],
    /// The plant's `omega1..4` before step `k`.
    pub omega: Vec<[f64; 4]>,
    /// The controller's wired inputs before its step `k`.
    pub meas: Vec<[f64; 12]>,
}

/// Keeps the values the loop moves (Gauss-Seidel: after step `j`, the controller's inputs of
/// its step `j - 1` and the plant's inputs of its step `j`).
struct Recorder {
    n: u64,
    rec: Recording,
}

impl<P, C> Observer<P, C> for Recorder {
    fn observe(
        &mut self,
        steps: u64,
        _: f64,
        _: &mut P,
        _: &mut C,
        x: &Exchange,
    ) -> Result<Flow, Failure> {
        if steps == 0 {
            self.rec.meas0 = x.to_controller;
        } else {
            self.rec.meas.push(x.to_controller);
        }
        if steps < self.n {
            self.rec.omega.push(x.to_plant);
        }
        Ok(Flow::Continue)
    }
}

/// Fly `m` once and keep every FMU's inputs ([`Recording`]).
pub fn record(m: &Mission) -> Recording {
    let mut plant = Fmu::<Plant>::instantiate("plant");
    let mut ctrl = Fmu::<Controller>::instantiate("controller");
    let n = m.steps();
    let mut r = Recorder {
        n: n as u64,
        rec: Recording {
            meas0: [0.0; 12],
            omega: Vec::with_capacity(n),
            meas: Vec::with_capacity(n),
        },
    };
    flight(m, &mut plant, &mut ctrl, &mut r);
    r.rec
}

/// Which loop of this module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Models,
    Instance,
    Abi,
}

impl Level {
    pub const ALL: [Level; 3] = [Level::Models, Level::Instance, Level::Abi];

    pub fn name(self) -> &'static str {
        match self {
            Level::Models => "models",
            Level::Instance => "instance",
            Level::Abi => "abi",
        }
    }

    pub fn parse(s: &str) -> Option<Level> {
        Level::ALL.into_iter().find(|l| l.name() == s)
    }

    pub fn run(self, m: &Mission) -> Outcome {
        match self {
            Level::Models => run_models(m),
            Level::Instance => run_instance(m),
            Level::Abi => run_abi(m),
        }
    }
}
