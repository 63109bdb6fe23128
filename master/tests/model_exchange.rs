//! The plant flown as Model Exchange (`"interface": "model-exchange"`, `cosim::MeSlave`)
//! against the same binary's Co-Simulation (its fixed-step RK4 at 1 ms, converged there to
//! 1e-13 m: tests/test_model_exchange.py), on the packed FMUs (`dist/`, made by
//! `scripts/build_fmus.sh`; missing FMUs fail these tests): the paper mission in the closed
//! loop in both FMI versions, the refusal of Model Exchange for the controller, and the plant
//! alone through the ME slave from the ground (take-off, landing: two state events).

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

/// The plant alone from the ground, rotor commands piecewise constant (0.9 hover speed:
/// resting; 1.05 from 0.5 s: lift-off; 0.95 from 2 s: descent, touchdown near 4.96 s),
/// stepped at 1 ms through `MeSlave` and as Co-Simulation: the touchdown is a state event of
/// the ME slave, located by bisection (the lift-off happens in the event iteration of the input
/// event at 0.5 s, where the commands jump), and the positions agree to 1e-6 m throughout
/// (vertical flight: both land at z = 0).
#[test]
fn take_off_and_landing_through_the_me_slave() {
    for version in [2u8, 3] {
        let path = dist(version).join("QuadrotorPlant.fmu");
        let fmu = Fmu::load("plant", &path).expect("plant");
        let me_info = fmu.me.expect("the plant has Model Exchange");
        assert_eq!((me_info.states, me_info.event_indicators), (16, 3));
        let w0 = (0.650f64 * 9.81 / (4.0 * 2.980e-6)).sqrt();
        let level = |t: f64| {
            w0 * if t < 0.5 {
                0.9
            } else if t < 2.0 {
                1.05
            } else {
                0.95
            }
        };
        let vr = |n: &str| fmu.var(n).unwrap_or_else(|| panic!("{n}")).vr;
        let omegas = ["omega1", "omega2", "omega3", "omega4"].map(vr);
        let outs = ["x", "y", "z", "vz"].map(vr);
        let starts: Vec<_> = [
            ("disturbances", json!(false)),
            ("x0", json!(0.0)),
            ("y0", json!(0.0)),
            ("z0", json!(0.0)),
        ]
        .iter()
        .map(|(n, v)| fmu.typed(n, v, "test").unwrap())
        .collect();
        let (mut cs, mut me): (Box<dyn Slave>, Box<dyn StatsSlave>) = match &fmu.import {
            Import::V2(imp) => (
                Box::new(imp.instantiate_cs("cs", false, false).unwrap()),
                Box::new(MeSlave::new(
                    imp.instantiate_me("me", false, false).unwrap(),
                    16,
                    3,
                    1e-8,
                    true,
                )),
            ),
            Import::V3(imp) => {
                use fmi::fmi3::Fmi3Model;
                (
                    Box::new(cosim::Fmi3Slave::new(
                        imp.instantiate_cs("cs", false, false, false, false, &[])
                            .unwrap(),
                        1001,
                        vec![],
                    )),
                    Box::new(MeSlave::new(
                        cosim::Fmi3Me::new(
                            imp.instantiate_me("me", false, false).unwrap(),
                            1002,
                            vec![],
                        ),
                        16,
                        3,
                        1e-8,
                        true,
                    )),
                )
            }
        };
        let (h, n) = (1e-3, 6000);
        for s in [&mut *cs as &mut dyn Slave, me.slave()] {
            assert_eq!(s.setup_experiment(0.0, n as f64 * h), Status::Ok);
            for &(vr, v) in &starts {
                assert_eq!(s.set_start(vr, v), Status::Ok);
            }
            assert_eq!(s.set_real(&omegas, &[level(0.0); 4]), Status::Ok);
            assert_eq!(s.enter_initialization_mode(), Status::Ok);
            assert_eq!(s.exit_initialization_mode(), Status::Ok);
        }
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        let (mut max_d, mut z_max, mut landed_at) = (0.0f64, 0.0f64, None);
        for k in 0..n {
            let t = k as f64 * h;
            for s in [&mut *cs as &mut dyn Slave, me.slave()] {
                assert_eq!(s.set_real(&omegas, &[level(t); 4]), Status::Ok);
                assert_eq!(s.do_step(t, h), Status::Ok, "t = {t}");
            }
            assert_eq!(cs.get_real(&outs, &mut a), Status::Ok);
            assert_eq!(me.slave().get_real(&outs, &mut b), Status::Ok);
            for i in 0..3 {
                max_d = max_d.max((a[i] - b[i]).abs());
            }
            z_max = z_max.max(b[2]);
            if t > 2.0 && b[2] == 0.0 && landed_at.is_none() {
                landed_at = Some(t + h);
            }
        }
        assert!(z_max > 0.5, "it flew: z max {z_max}");
        assert!(max_d < 1e-6, "FMI {version}: max |d position| {max_d} m");
        let landed = landed_at.expect("it landed");
        assert!((4.9..5.0).contains(&landed), "touchdown at {landed}");
        assert_eq!(b[2], 0.0, "on the ground at the end");
        let st = me.stats();
        // the touchdown, and the first step after the lift-off: event_ground is z = 0 exactly
        // there (domain z <= 0) and z > 0 one step later, a change of domain by FMI's rule
        // (CVode's root finding, fmpy's master, ignores a root at the start of an interval)
        assert_eq!(st.state_events, 2, "{st:?}");
        cs.terminate();
        me.slave().terminate();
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
