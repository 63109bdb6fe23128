//! The plant flown as Model Exchange (`"interface": "model-exchange"`, `cosim::MeSlave`)
//! against the same binary's Co-Simulation (its fixed-step RK4 at 1 ms, converged there to
//! 1e-13 m: tests/test_model_exchange.py), on the packed FMUs (`dist/`, made by
//! `scripts/build_fmus.sh`; missing FMUs fail these tests): the paper mission in the closed
//! loop in both FMI versions, the refusal of Model Exchange for the controller, the plant alone
//! through the ME slave from the ground (take-off, landing: a state event), and the pitch limit's
//! terminateSimulation ending the ME flight as CS's discard ends it.

use std::path::PathBuf;

use cosim::{MeSlave, Slave, Status};
use master::{Error, Fmu, Import, Interface, Options, Run, Scenario};
use serde_json::json;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn dist(version: u8) -> PathBuf {
    if version == 3 {
        root().join("dist/fmi3")
    } else {
        root().join("dist")
    }
}

fn options(version: u8) -> Options {
    let d = dist(version);
    let opts = Options {
        fmus: vec![
            ("plant".into(), d.join("QuadrotorPlant.fmu")),
            ("controller".into(), d.join("QuadrotorController.fmu")),
        ],
        presets_dir: root().join("fmu-controller/presets"),
        ..Options::default()
    };
    for (_, p) in &opts.fmus {
        assert!(
            p.is_file(),
            "{} not found: run scripts/build_fmus.sh first (this test flies the packed FMUs)",
            p.display()
        );
    }
    opts
}

fn fly(file: &str, version: u8) -> Run {
    let sc = Scenario::from_path(root().join("scenarios").join(file)).expect("scenario");
    let run = master::run(&sc, &options(version)).expect("flight");
    assert!(run.ok(), "{file}: {:?}", run.failure);
    run
}

/// `(max |d|, RMSE)` of column `name` between two flights on the same grid.
fn diff(a: &Run, b: &Run, name: &str) -> (f64, f64) {
    let (x, y) = (a.column(name).unwrap(), b.column(name).unwrap());
    assert_eq!(x.len(), y.len());
    let (mut max, mut sq) = (0.0f64, 0.0);
    for (p, q) in x.iter().zip(&y) {
        let d = (p - q).abs();
        max = max.max(d);
        sq += d * d;
    }
    (max, (sq / x.len() as f64).sqrt())
}

/// The paper mission (120 s) with the plant as ME stays on the all-CS flight: well inside
/// 0.1 mm RMSE per axis (measured: max |d| 2e-12 m; one Dormand-Prince step per 1 ms sample,
/// as accurate there as the plant's RK4), with every input, time and state event counted.
fn paper_mission(version: u8) {
    let cs = fly("paper_mission.json", version);
    let me = fly("paper_mission_me.json", version);
    assert_eq!(cs.interfaces[0], Interface::CoSimulation);
    assert!(matches!(
        me.interfaces[0],
        Interface::ModelExchange { tolerance } if tolerance == 1e-10
    ));
    assert_eq!(me.interfaces[1], Interface::CoSimulation);
    for axis in ["plant.x", "plant.y", "plant.z"] {
        let (max, rmse) = diff(&cs, &me, axis);
        assert!(rmse < 1e-4, "{axis}: RMSE {rmse} m");
        assert!(max < 1e-9, "{axis}: max |d| {max} m");
    }
    let st = me.me_stats[0].expect("the plant flew as ME");
    assert!(me.me_stats[1].is_none() && cs.me_stats[0].is_none());
    // the inputs set at initialization and at each of the 120000 points
    assert_eq!(st.input_events, 120_001, "{st:?}");
    // the held random samples every 1 s (the 15 s ones and the jumps at 50 s and 100 s fall on
    // them)
    assert!(st.time_events >= 119, "{st:?}");
    assert!(
        st.steps >= 120_000 && st.evaluations > 6 * st.steps,
        "{st:?}"
    );
    assert_eq!(st.step_events, 0, "{st:?}");
}

#[test]
fn paper_mission_with_the_plant_as_me_stays_on_the_cs_flight_fmi2() {
    paper_mission(2);
}

#[test]
fn paper_mission_with_the_plant_as_me_stays_on_the_cs_flight_fmi3() {
    paper_mission(3);
}

#[test]
fn model_exchange_for_the_controller_is_refused() {
    for version in [2, 3] {
        let sc = Scenario::from_json_str(
            r#"{"duration": 0.01, "controller": {"preset": "default",
                "interface": "model-exchange"}}"#,
            "refused",
        )
        .unwrap();
        match master::run(&sc, &options(version)) {
            Err(Error::Scenario(msg)) => {
                assert!(msg.contains("QuadrotorController.fmu: component"), "{msg}");
                assert!(
                    msg.contains("\"controller\"")
                        && msg.contains("QuadrotorController")
                        && msg.contains("no ModelExchange"),
                    "{msg}"
                );
            }
            other => panic!("not refused: {:?}", other.map(|r| r.steps)),
        }
    }
}

#[test]
fn the_interface_keys_are_checked() {
    for (json, what) in [
        (r#"{"plant": {"interface": "me"}}"#, "plant.interface"),
        (
            r#"{"plant": {"interface": "model-exchange", "tolerance": 0}}"#,
            "plant.tolerance",
        ),
        (
            r#"{"plant": {"interface": "model-exchange", "tolerance": 1}}"#,
            "plant.tolerance",
        ),
        (r#"{"plant": {"tolerance": 1e-6}}"#, "plant.tolerance"),
    ] {
        let e = Scenario::from_json_str(json, "bad").expect_err(json);
        assert!(e.to_string().contains(what), "{json}: {e}");
    }
    let sc =
        Scenario::from_json_str(r#"{"plant": {"interface": "model-exchange"}}"#, "ok").unwrap();
    assert_eq!(
        sc.section("plant").unwrap().interface,
        Interface::ModelExchange { tolerance: 1e-8 }
    );
}

/// The hover rotor speed (Table 1: mass, gravity, thrust coefficient).
fn w0() -> f64 {
    (0.650f64 * 9.81 / (4.0 * 2.980e-6)).sqrt()
}

/// What a flight of the plant alone did, CS and ME side by side.
struct Alone {
    /// Max |d| of x, y, z over the points both completed.
    max_d: f64,
    /// The ME flight's z at each completed point.
    z: Vec<f64>,
    /// Where each flight ended early: (point, status) of the step that did not return OK.
    end_cs: Option<(usize, Status)>,
    end_me: Option<(usize, Status)>,
    stats: cosim::MeStats,
}

/// The plant alone (FMI `version`) with start values `starts` and rotor commands `w(t)`,
/// stepped at 1 ms for `n` points as Co-Simulation and through `MeSlave` (tolerance `tol`).
fn fly_alone(
    version: u8,
    starts: &[(&str, serde_json::Value)],
    w: impl Fn(f64) -> [f64; 4],
    n: usize,
    tol: f64,
) -> Alone {
    let path = dist(version).join("QuadrotorPlant.fmu");
    let fmu = Fmu::load("plant", &path).expect("plant");
    let me_info = fmu.me.expect("the plant has Model Exchange");
    assert_eq!((me_info.states, me_info.event_indicators), (16, 3));
    let vr = |n: &str| fmu.var(n).unwrap_or_else(|| panic!("{n}")).vr;
    let omegas = ["omega1", "omega2", "omega3", "omega4"].map(vr);
    let outs = ["x", "y", "z"].map(vr);
    let starts: Vec<_> = starts
        .iter()
        .map(|(n, v)| fmu.typed(n, v, "test").unwrap())
        .collect();
    let (nx, nz, needs) = (
        me_info.states,
        me_info.event_indicators,
        me_info.needs_completed_step,
    );
    let (mut cs, mut me): (Box<dyn Slave>, Box<dyn StatsSlave>) = match &fmu.import {
        Import::V2(imp) => (
            Box::new(imp.instantiate_cs("cs", false, false).unwrap()),
            Box::new(MeSlave::new(
                imp.instantiate_me("me", false, false).unwrap(),
                nx,
                nz,
                tol,
                needs,
            )),
        ),
        Import::V3(imp) => {
            use fmi::fmi3::Fmi3Model;
            let cs = imp
                .instantiate_cs("cs", false, false, false, false, &[])
                .unwrap();
            let me = imp.instantiate_me("me", false, false).unwrap();
            (
                Box::new(cosim::Fmi3Slave::new(cs, 1001, vec![])),
                Box::new(MeSlave::new(
                    cosim::Fmi3Me::new(me, 1002, vec![]),
                    nx,
                    nz,
                    tol,
                    needs,
                )),
            )
        }
    };
    let h = 1e-3;
    for s in [&mut *cs as &mut dyn Slave, me.slave()] {
        assert_eq!(s.setup_experiment(0.0, n as f64 * h), Status::Ok);
        for &(vr, v) in &starts {
            assert_eq!(s.set_start(vr, v), Status::Ok);
        }
        assert_eq!(s.set_real(&omegas, &w(0.0)), Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Status::Ok);
        assert_eq!(s.exit_initialization_mode(), Status::Ok);
    }
    let mut out = Alone {
        max_d: 0.0,
        z: vec![],
        end_cs: None,
        end_me: None,
        stats: Default::default(),
    };
    let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
    for k in 0..n {
        let t = k as f64 * h;
        if out.end_cs.is_none() {
            assert_eq!(cs.set_real(&omegas, &w(t)), Status::Ok);
            match cs.do_step(t, h) {
                Status::Ok => assert_eq!(cs.get_real(&outs, &mut a), Status::Ok),
                s => out.end_cs = Some((k, s)),
            }
        }
        if out.end_me.is_none() {
            let m = me.slave();
            assert_eq!(m.set_real(&omegas, &w(t)), Status::Ok);
            match m.do_step(t, h) {
                Status::Ok => {
                    assert_eq!(m.get_real(&outs, &mut b), Status::Ok);
                    out.z.push(b[2]);
                }
                s => out.end_me = Some((k, s)),
            }
        }
        if out.end_cs.is_some() || out.end_me.is_some() {
            if out.end_cs.is_some() && out.end_me.is_some() {
                break;
            }
            continue;
        }
        for i in 0..3 {
            out.max_d = out.max_d.max((a[i] - b[i]).abs());
        }
    }
    out.stats = me.stats();
    if out.end_cs.is_none() {
        cs.terminate();
    }
    if out.end_me.is_none() {
        me.slave().terminate();
    }
    out
}

/// The plant alone from the ground, rotor commands piecewise constant (0.9 hover speed:
/// resting; 1.05 from 0.5 s: lift-off; 0.95 from 2 s: descent, touchdown near 4.96 s),
/// stepped at 1 ms through `MeSlave` and as Co-Simulation: the touchdown is a state event of
/// the ME slave, located by bisection (the lift-off happens in the event iteration of the input
/// event at 0.5 s, where the commands jump), and the positions agree to 1e-6 m throughout
/// (vertical flight: both land at z = 0).
#[test]
fn take_off_and_landing_through_the_me_slave() {
    let level = |t: f64| {
        [w0() * if t < 0.5 {
            0.9
        } else if t < 2.0 {
            1.05
        } else {
            0.95
        }; 4]
    };
    let starts = [
        ("disturbances", json!(false)),
        ("x0", json!(0.0)),
        ("y0", json!(0.0)),
        ("z0", json!(0.0)),
    ];
    for version in [2u8, 3] {
        let r = fly_alone(version, &starts, level, 6000, 1e-8);
        assert!(r.end_cs.is_none() && r.end_me.is_none());
        let z_max = r.z.iter().cloned().fold(0.0, f64::max);
        assert!(z_max > 0.5, "it flew: z max {z_max}");
        assert!(
            r.max_d < 1e-6,
            "FMI {version}: max |d position| {} m",
            r.max_d
        );
        let landed = (2000..6000).find(|&k| r.z[k] == 0.0).expect("it landed") as f64 * 1e-3;
        assert!((4.9..5.0).contains(&landed), "touchdown at {landed}");
        assert_eq!(*r.z.last().unwrap(), 0.0, "on the ground at the end");
        // the touchdown, and the first step after the lift-off: event_ground is z = 0 exactly
        // there (domain z <= 0) and z > 0 one step later, a change of domain by FMI's rule
        // (CVode's root finding, fmpy's master, ignores a root at the start of an interval)
        assert_eq!(r.stats.state_events, 2, "{:?}", r.stats);
    }
}

/// terminateSimulation ends the flight as a discarded step does: open loop from 5 km up with
/// the disturbances on (held random samples: time events), the roll doublet of the plant demo
/// (omega4 +1 and omega2 -1 rad/s for 0.5 s at 2 s, then the opposite), the held pitch
/// disturbance turns the vehicle over until |theta| reaches max_pitch near 5.76 s: CS
/// discards the step that reaches it, the ME slave's event update asks to terminate and its
/// step returns Discard, within one communication step of each other; until then the
/// positions agree to 1e-6 m (tolerance 1e-10, as tests/test_model_exchange.py).
#[test]
fn the_pitch_limit_ends_the_me_flight_as_a_discard() {
    let doublet = |t: f64| {
        let d = if (2.0..2.5).contains(&t) {
            1.0
        } else if (2.5..3.0).contains(&t) {
            -1.0
        } else {
            0.0
        };
        let w = w0();
        [w, w - d, w, w + d]
    };
    let starts = [
        ("disturbances", json!(true)),
        ("x0", json!(0.0)),
        ("y0", json!(0.0)),
        ("z0", json!(5000.0)),
    ];
    for version in [2u8, 3] {
        let r = fly_alone(version, &starts, doublet, 20_000, 1e-10);
        let (k_cs, s_cs) = r.end_cs.expect("CS reaches the pitch limit");
        let (k_me, s_me) = r.end_me.expect("ME reaches the pitch limit");
        assert_eq!((s_cs, s_me), (Status::Discard, Status::Discard));
        assert!((5000..6500).contains(&k_me), "ended at point {k_me}");
        assert!(k_cs.abs_diff(k_me) <= 1, "CS at {k_cs}, ME at {k_me}");
        assert!(
            r.max_d < 1e-6,
            "FMI {version}: max |d position| {} m",
            r.max_d
        );
        assert!(
            r.stats.state_events >= 1 && r.stats.time_events >= 5,
            "{:?}",
            r.stats
        );
    }
}

/// A boxed ME slave of either version with its statistics.
trait StatsSlave {
    fn slave(&mut self) -> &mut dyn Slave;
    fn stats(&self) -> cosim::MeStats;
}

impl<I: cosim::MeInstance + 'static> StatsSlave for MeSlave<I> {
    fn slave(&mut self) -> &mut dyn Slave {
        self
    }
    fn stats(&self) -> cosim::MeStats {
        MeSlave::stats(self)
    }
}

/// The plant's true state depends on no input (FMI 2.0 and 3.0, both interfaces declare it);
/// its thrust depends on the rotor speeds; the controller's outputs are all computed in its
/// step from its inputs.
#[test]
fn outputs_free_of_inputs_are_read_from_the_model_structure() {
    let root = master::repo_root();
    for dir in ["dist", "dist/fmi3"] {
        let plant = master::Fmu::load("plant", &root.join(dir).join("QuadrotorPlant.fmu")).unwrap();
        for name in ["x", "y", "z", "phi", "theta", "psi"] {
            assert!(
                plant.depends_on_no_input(plant.var(name).unwrap()),
                "{dir} {name}"
            );
        }
        for name in ["U_p", "omega1"] {
            if let Some(v) = plant.var(name) {
                assert!(!plant.depends_on_no_input(v), "{dir} {name}");
            }
        }
    }
}
