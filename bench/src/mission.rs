//! The paper mission's closed loop (Gauss-Seidel, `docs/scenario-format.md` "The loop") at
//! three levels of the stack. Each returns what the flight ended with, so that the three can
//! be checked against each other and the optimizer cannot drop the work.

use fmi2_cs::{Instance, Log, Model, Status, Values};
use fmu_controller::Controller;
use fmu_plant::Plant;

use crate::abi::{Fmu, OK};
use crate::{vrs, OMEGA, PLANT_MISSION, WIRED};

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

fn ok(s: Status, what: &str) {
    assert!(matches!(s, Status::Ok | Status::Warning), "{what}: {s:?}");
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
    let p_meas = vrs::<Plant, 12>(&WIRED);
    let c_meas = vrs::<Controller, 12>(&WIRED);
    let p_omega = vrs::<Plant, 4>(&OMEGA);
    let c_omega = vrs::<Controller, 4>(&OMEGA);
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

/// Through `fmi2_cs::Instance` (every FMI rule, rollback backups, finiteness checks), no
/// FFI: the wiring of `fmu-controller/tests/common/mod.rs` without its figures.
pub fn run_instance(m: &Mission) -> Outcome {
    let mut plant = Instance::<Plant>::new("plant", Log::silent(Plant::INFO.log_categories), false);
    let mut ctrl = Instance::<Controller>::new(
        "controller",
        Log::silent(Controller::INFO.log_categories),
        false,
    );
    ok(plant.setup_experiment(None, 0.0, Some(m.t_end)), "setup");
    ok(ctrl.setup_experiment(None, 0.0, Some(m.t_end)), "setup");
    ok(plant.enter_initialization_mode(), "init");
    ok(ctrl.enter_initialization_mode(), "init");
    for (k, x) in m.plant_params() {
        ok(plant.set_by_name(k, x), k);
    }
    for (k, x) in m.controller_params() {
        ok(ctrl.set_by_name(k, x), k);
    }
    let p_meas = vrs::<Plant, 12>(&WIRED);
    let c_meas = vrs::<Controller, 12>(&WIRED);
    let p_omega = vrs::<Plant, 4>(&OMEGA);
    let c_omega = vrs::<Controller, 4>(&OMEGA);
    let mut meas = [0.0; 12];
    let mut w = [0.0; 4];
    ok(plant.get_real(&p_meas, &mut meas), "get meas");
    ok(ctrl.set_real(&c_meas, &meas), "set meas");
    ok(plant.exit_initialization_mode(), "exit init");
    ok(ctrl.exit_initialization_mode(), "exit init");
    ok(ctrl.get_real(&c_omega, &mut w), "get omega");
    ok(plant.set_real(&p_omega, &w), "set omega");
    let n = m.steps();
    for k in 0..n {
        let t = k as f64 * m.h;
        ok(plant.do_step(t, m.h), "plant step");
        ok(plant.get_real(&p_meas, &mut meas), "get meas");
        ok(ctrl.set_real(&c_meas, &meas), "set meas");
        ok(ctrl.do_step(t, m.h), "controller step");
        ok(ctrl.get_real(&c_omega, &mut w), "get omega");
        ok(plant.set_real(&p_omega, &w), "set omega");
    }
    Outcome {
        steps: n,
        end: [meas[0], meas[1], meas[2]],
    }
}

/// Through the FMI 2.0 C entry points (`fmi2_cs::abi`), in process: what a native master
/// does with the packed `.so`s, without `dlopen`.
pub fn run_abi(m: &Mission) -> Outcome {
    let mut plant = Fmu::<Plant>::instantiate("plant");
    let mut ctrl = Fmu::<Controller>::instantiate("controller");
    plant.setup(0.0, Some(m.t_end));
    ctrl.setup(0.0, Some(m.t_end));
    plant.enter_init();
    ctrl.enter_init();
    for (k, x) in m.plant_params() {
        plant.set_by_name(k, x);
    }
    for (k, x) in m.controller_params() {
        ctrl.set_by_name(k, x);
    }
    let p_meas = vrs::<Plant, 12>(&WIRED);
    let c_meas = vrs::<Controller, 12>(&WIRED);
    let p_omega = vrs::<Plant, 4>(&OMEGA);
    let c_omega = vrs::<Controller, 4>(&OMEGA);
    let mut meas = [0.0; 12];
    let mut w = [0.0; 4];
    assert_eq!(plant.get_real(&p_meas, &mut meas), OK);
    assert_eq!(ctrl.set_real(&c_meas, &meas), OK);
    plant.exit_init();
    ctrl.exit_init();
    assert_eq!(ctrl.get_real(&c_omega, &mut w), OK);
    assert_eq!(plant.set_real(&p_omega, &w), OK);
    let n = m.steps();
    for k in 0..n {
        let t = k as f64 * m.h;
        let s = plant.do_step(t, m.h)
            | plant.get_real(&p_meas, &mut meas)
            | ctrl.set_real(&c_meas, &meas)
            | ctrl.do_step(t, m.h)
            | ctrl.get_real(&c_omega, &mut w)
            | plant.set_real(&p_omega, &w);
        assert_eq!(s, OK, "step {k}");
    }
    Outcome {
        steps: n,
        end: [meas[0], meas[1], meas[2]],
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

/// Fly `m` once and keep every FMU's inputs ([`Recording`]).
pub fn record(m: &Mission) -> Recording {
    let mut plant = Fmu::<Plant>::instantiate("plant");
    let mut ctrl = Fmu::<Controller>::instantiate("controller");
    plant.setup(0.0, Some(m.t_end));
    ctrl.setup(0.0, Some(m.t_end));
    plant.enter_init();
    ctrl.enter_init();
    for (k, x) in m.plant_params() {
        plant.set_by_name(k, x);
    }
    for (k, x) in m.controller_params() {
        ctrl.set_by_name(k, x);
    }
    let p_meas = vrs::<Plant, 12>(&WIRED);
    let c_meas = vrs::<Controller, 12>(&WIRED);
    let p_omega = vrs::<Plant, 4>(&OMEGA);
    let c_omega = vrs::<Controller, 4>(&OMEGA);
    let mut meas = [0.0; 12];
    let mut w = [0.0; 4];
    plant.get_real(&p_meas, &mut meas);
    let meas0 = meas;
    ctrl.set_real(&c_meas, &meas);
    plant.exit_init();
    ctrl.exit_init();
    ctrl.get_real(&c_omega, &mut w);
    plant.set_real(&p_omega, &w);
    let n = m.steps();
    let (mut ws, mut ms) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let t = k as f64 * m.h;
        ws.push(w);
        assert_eq!(plant.do_step(t, m.h), OK);
        plant.get_real(&p_meas, &mut meas);
        ms.push(meas);
        ctrl.set_real(&c_meas, &meas);
        assert_eq!(ctrl.do_step(t, m.h), OK);
        ctrl.get_real(&c_omega, &mut w);
        plant.set_real(&p_omega, &w);
    }
    Recording {
        meas0,
        omega: ws,
        meas: ms,
    }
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
