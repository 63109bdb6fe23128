//! The Rust master flies short scenarios on the packed FMUs (`dist/*.fmu`, made by
//! `scripts/build_fmus.sh`; missing FMUs fail this test, they do not skip it) in both
//! algorithms and the flights are physically sane: finite, off the ground, on the reference,
//! and Jacobi close to Gauss-Seidel.

use std::path::PathBuf;

use master::{Algorithm, Options, Run, Scenario};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn options(algorithm: Algorithm) -> Options {
    let r = root();
    let opts = Options {
        fmus: vec![
            ("plant".into(), r.join("dist/QuadrotorPlant.fmu")),
            ("controller".into(), r.join("dist/QuadrotorController.fmu")),
        ],
        presets_dir: r.join("fmu-controller/presets"),
        algorithm: Some(algorithm),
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

fn scenario(json: &str) -> Scenario {
    Scenario::from_json_str(json, "test").unwrap_or_else(|e| panic!("bad test scenario: {e}"))
}

/// Hover from the ground at (0, 2, 0) to (0, 2, 1), disturbances off.
const HOVER: &str = r#"{
    "name": "test_hover", "duration": 2.0, "step": 0.001,
    "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": false}},
    "controller": {"preset": "default", "parameters": {"hover_x": 0.0, "hover_y": 2.0, "hover_z": 1.0}},
    "reference": {"kind": "hover"}
}"#;

/// The paper mission from the ground (its initial state).
const PAPER: &str = r#"{
    "name": "test_paper", "duration": 2.0, "step": 0.001,
    "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": true}},
    "controller": {"preset": "default", "parameters": {"use_disturbance_observer": true}},
    "reference": {"kind": "paper_helix"}
}"#;

/// The paper mission started on the helix (z0 = 1), so tracking is tight from the start.
const PAPER_ON_HELIX: &str = r#"{
    "name": "test_paper_on_helix", "duration": 2.0, "step": 0.001,
    "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 1.0, "disturbances": true}},
    "controller": {"preset": "default"},
    "reference": {"kind": "paper_helix"}
}"#;

fn fly(json: &str, algorithm: Algorithm) -> Run {
    let sc = scenario(json);
    let run = master::run(&sc, &options(algorithm))
        .unwrap_or_else(|e| panic!("{}: setup failed: {e}", sc.name));
    if let Some(f) = &run.failure {
        panic!("{} ({}): {f}", sc.name, algorithm.as_str());
    }
    assert_eq!(run.steps, 2000);
    assert_eq!(run.nrows(), 2001);
    assert!(
        run.data.iter().all(|x| x.is_finite()),
        "{}: a recorded value is not finite",
        sc.name
    );
    let t = run.column("time").unwrap();
    assert_eq!(t[0], 0.0);
    assert!((t[2000] - 2.0).abs() < 1e-12);
    run
}

fn col(run: &Run, name: &str) -> Vec<f64> {
    run.column(name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", run.header))
}

fn last(run: &Run, name: &str) -> f64 {
    *col(run, name).last().unwrap()
}

fn max_abs_diff(a: &Run, b: &Run, name: &str) -> f64 {
    col(a, name)
        .iter()
        .zip(col(b, name))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn header_is_time_plant_controller() {
    let run = fly(HOVER, Algorithm::GaussSeidel);
    assert_eq!(run.header[0], "time");
    assert_eq!(run.header[1], "plant.x");
    let first_ctrl = run
        .header
        .iter()
        .position(|h| h.starts_with("controller."))
        .unwrap();
    assert!(run.header[1..first_ctrl]
        .iter()
        .all(|h| h.starts_with("plant.")));
    assert_eq!(run.header[first_ctrl], "controller.omega1");
    for n in ["plant.on_ground", "controller.ref_x", "controller.ref_z"] {
        assert!(run.column_index(n).is_some(), "no column {n}");
    }
}

#[test]
fn hover_lifts_off_and_holds_both_algorithms() {
    let gs = fly(HOVER, Algorithm::GaussSeidel);
    let ja = fly(HOVER, Algorithm::Jacobi);
    for run in [&gs, &ja] {
        let alg = run.scenario.algorithm.as_str();
        let z = col(run, "plant.z");
        assert!(
            z[0].abs() < 1e-12,
            "{alg}: starts on the ground, z0 = {}",
            z[0]
        );
        assert!(
            z.iter().all(|&z| z > -1e-9),
            "{alg}: the vehicle went below the ground"
        );
        assert!(
            last(run, "plant.z") > 0.5,
            "{alg}: no lift-off in 2 s: z = {}",
            last(run, "plant.z")
        );
        assert_eq!(
            last(run, "plant.on_ground"),
            0.0,
            "{alg}: still on the ground"
        );
        // the reference is the hover point; no disturbances: x and y stay within a few cm
        assert!((last(run, "controller.ref_z") - 1.0).abs() < 1e-12);
        for a in ["x", "y"] {
            let e = col(run, &format!("plant.{a}"))
                .iter()
                .zip(col(run, &format!("controller.ref_{a}")))
                .map(|(p, r)| (p - r).abs())
                .fold(0.0, f64::max);
            assert!(e < 0.03, "{alg}: |{a} - ref_{a}| reached {e} m in hover");
        }
        let omega = col(run, "controller.omega1");
        assert!(omega.iter().all(|&w| (0.0..=1500.0).contains(&w)));
    }
    let dz = max_abs_diff(&gs, &ja, "plant.z");
    assert!(dz < 0.02, "Jacobi and Gauss-Seidel differ by {dz} m in z");
}

#[test]
fn paper_mission_takes_off_and_tracks_both_algorithms() {
    for alg in [Algorithm::GaussSeidel, Algorithm::Jacobi] {
        let run = fly(PAPER, alg);
        let z = col(&run, "plant.z");
        assert!(
            z[2000] > 0.3,
            "{}: no lift-off: z(2 s) = {}",
            alg.as_str(),
            z[2000]
        );
        // the helix starts at (0, 2, 1): horizontally the vehicle is on it from the start
        for a in ["x", "y"] {
            let e = (last(&run, &format!("plant.{a}"))
                - last(&run, &format!("controller.ref_{a}")))
            .abs();
            assert!(e < 0.05, "{}: {a} error {e} m at 2 s", alg.as_str());
        }
    }
}

#[test]
fn paper_mission_on_the_helix_within_a_few_cm() {
    let gs = fly(PAPER_ON_HELIX, Algorithm::GaussSeidel);
    let ja = fly(PAPER_ON_HELIX, Algorithm::Jacobi);
    for run in [&gs, &ja] {
        let tr = run.tracking(0.0);
        assert_eq!(tr.rows, 2001);
        for (a, e) in ["x", "y", "z"].iter().zip(tr.max_abs) {
            assert!(
                e < 0.05,
                "{}: max |{a} - ref_{a}| = {e} m over 2 s on the helix",
                run.scenario.algorithm.as_str()
            );
        }
    }
    for a in ["plant.x", "plant.y", "plant.z"] {
        let d = max_abs_diff(&gs, &ja, a);
        assert!(d < 0.01, "Jacobi and Gauss-Seidel differ by {d} m in {a}");
    }
}

#[test]
fn figure_eight_external_reference_reaches_the_controller() {
    let json = r#"{
        "name": "test_figure8", "duration": 2.0, "step": 0.001,
        "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 1.5, "disturbances": false}},
        "controller": {"preset": "default"},
        "reference": {"kind": "figure_eight", "center": [0.0, 2.0, 1.5], "a": 3.0, "b": 1.0,
                      "period": 40.0, "climb": 0.0, "psi": 0.0}
    }"#;
    for alg in [Algorithm::GaussSeidel, Algorithm::Jacobi] {
        let run = fly(json, alg);
        let sc = &run.scenario;
        let t = col(&run, "time");
        let rx = col(&run, "controller.ref_x");
        // Gauss-Seidel gives the controller the reference at t_k+1, Jacobi at t_k (held)
        for i in [0usize, 1000, 2000] {
            let t_in = match alg {
                Algorithm::Jacobi if i > 0 => t[i - 1],
                _ => t[i],
            };
            let want = sc.reference.eval(t_in)[0];
            assert!(
                (rx[i] - want).abs() < 1e-12,
                "{}: ref_x({}) = {} but the figure-eight gives {want}",
                alg.as_str(),
                t[i],
                rx[i]
            );
        }
        // it starts at rest while the reference moves at a w = 0.47 m/s: a lag of some cm
        let tr = run.tracking(0.0);
        assert!(tr.max_abs.iter().all(|&e| e < 0.2), "{tr:?}");
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let opts = options(Algorithm::GaussSeidel);
    let msg = |json: &str| -> String {
        match Scenario::from_json_str(json, "bad").and_then(|s| master::run(&s, &opts)) {
            Ok(_) => panic!("accepted: {json}"),
            Err(e) => e.to_string(),
        }
    };
    let m = msg(r#"{"durration": 1.0}"#);
    assert!(m.contains("unknown key \"durration\""), "{m}");
    let m = msg(r#"{"duration": 0.01, "plant": {"parameters": {"mas": 1.0}}}"#);
    assert!(m.contains("no variable \"mas\""), "{m}");
    let m = msg(r#"{"duration": 0.01, "plant": {"parameters": {"disturbances": 1}}}"#);
    assert!(m.contains("Boolean"), "{m}");
    let m = msg(r#"{"duration": 0.01, "controller": {"parameters": {"control_law": "lqr"}}}"#);
    assert!(m.contains("backstepping") && m.contains("pid"), "{m}");
    let m = msg(r#"{"duration": 0.01, "controller": {"parameters": {"x": 1.0}}}"#);
    assert!(m.contains("no variable \"x\""), "{m}");
    let m = msg(r#"{"duration": 0.01, "controller": {"preset": "nope"}}"#);
    assert!(m.contains("default"), "{m}");
    let m = msg(r#"{"duration": 0.01, "reference": {"kind": "circle"}}"#);
    assert!(m.contains("unknown reference kind"), "{m}");
    let m = msg(r#"{"duration": 0.01, "limits": {"max_rmse_m": 1.0}}"#);
    assert!(m.contains("unknown key \"max_rmse_m\""), "{m}");
    let m = msg(r#"{"duration": 0.01, "limits": {"max_saturation_fraction": 1.5}}"#);
    assert!(m.contains("0 .. 1"), "{m}");
    let m = msg(r#"{"duration": 0.01, "limits": {"after": -1}}"#);
    assert!(m.contains("limits.after"), "{m}");
    let m = msg(r#"{"duration": 0.01, "limits": {"max_position_error": 0}}"#);
    assert!(m.contains("limits.max_position_error must be > 0"), "{m}");
    // an Enumeration by item name or by integer is fine
    for v in ["\"pid\"", "2"] {
        let s = scenario(&format!(
            r#"{{"duration": 0.01, "controller": {{"parameters": {{"control_law": {v}}}}}}}"#
        ));
        let run = master::run(&s, &opts).expect("control_law by name or integer");
        assert!(run.ok());
    }
}

#[test]
fn a_non_ok_status_ends_the_run_and_is_reported() {
    // mass = 0 passes the declared min="0"; the plant rejects it in initialization mode
    // (fmi2Error naming mass). A negative mass is refused by the master's own check against
    // the modelDescription before any FMU call (below).
    let bad = scenario(
        r#"{"name": "test_failure", "duration": 0.5, "plant": {"parameters": {"mass": -1.0}}}"#,
    );
    let e = master::run(&bad, &options(Algorithm::GaussSeidel)).unwrap_err();
    assert!(
        e.to_string().contains("mass = -1 is below its minimum 0"),
        "{e}"
    );
    let sc = scenario(
        r#"{"name": "test_failure", "duration": 0.5, "plant": {"parameters": {"mass": 0.0}}}"#,
    );
    let run = master::run(&sc, &options(Algorithm::GaussSeidel)).expect("setup is fine");
    let f = run.failure.as_ref().expect("the run must fail");
    assert_eq!(f.fmu, "plant");
    assert_eq!(f.status, "fmi2Error");
    assert_eq!(f.time, 0.0);
    assert!(f.call.starts_with("fmi2"), "{f}");
    assert!(
        f.log.iter().any(|l| l.contains("mass")),
        "the FMU's log lines are reported: {:?}",
        f.log
    );
    assert_eq!(run.steps, 0);
    // the CSV is still written (header only) and summary.json says what failed
    let out = std::env::temp_dir().join(format!("quadsim-test-{}", std::process::id()));
    let dir = master::write_outputs(&run, &out).expect("write_outputs");
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1);
    assert!(csv.starts_with("time,plant.x,"));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    assert_eq!(summary["failure"]["status"], "fmi2Error");
    // the verdict: failed, an FMU error (not a divergence), no limit checked
    assert_eq!(summary["verdict"]["status"], "failed");
    assert_eq!(summary["verdict"]["reasons"][0]["kind"], "fmu_error");
    assert_eq!(summary["verdict"]["checks"], serde_json::json!({}));
    assert_eq!(run.verdict().early.map(|e| e.kind), Some("fmu_error"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn verdict_of_a_flight_against_its_limits() {
    // on the helix from the start: tracked with the default limits over t >= 0.5 s
    let json = PAPER_ON_HELIX.replace(
        r#""reference": {"kind": "paper_helix"}"#,
        r#""reference": {"kind": "paper_helix"}, "limits": {"after": 0.5}"#,
    );
    let run = fly(&json, Algorithm::GaussSeidel);
    let v = run.verdict();
    assert!(v.tracked(), "{v:?}");
    assert_eq!(v.status(), "tracked");
    assert_eq!(v.window_start, 0.5);
    assert_eq!(v.window_rows, 1501);
    let kinds: Vec<_> = v.checks.iter().map(|c| c.kind).collect();
    assert_eq!(
        kinds,
        ["max_position_error", "max_rmse", "max_saturation_fraction"]
    );
    assert!(v.checks[0].value < 0.1 && v.checks[1].value <= v.checks[0].value);
    assert_eq!(master::verdict_line(&run), "tracked");
    assert_eq!(run.warnings, [0, 0]);

    // the same flight against limits it cannot hold: failed, each failing limit named
    let json = PAPER_ON_HELIX.replace(
        r#""reference": {"kind": "paper_helix"}"#,
        r#""reference": {"kind": "paper_helix"},
           "limits": {"after": 0.5, "max_position_error": 1e-6, "max_rmse": null}"#,
    );
    let run = fly(&json, Algorithm::GaussSeidel);
    let v = run.verdict();
    assert_eq!(v.status(), "failed");
    let failing: Vec<_> = v.failing().map(|c| c.kind).collect();
    assert_eq!(failing, ["max_position_error"]);
    assert_eq!(v.checks.len(), 2, "max_rmse = null is not checked");
    let line = master::verdict_line(&run);
    assert!(
        line.starts_with("FAILED: max_position_error: position error ")
            && line.ends_with("> 1e-06 m"),
        "{line}"
    );
    let j = master::verdict_json(&run);
    assert_eq!(j["reasons"][0]["kind"], "max_position_error");
    assert_eq!(j["reasons"][0]["limit"], 1e-6);
    assert!(j["reasons"][0]["value"].as_f64().unwrap() > 1e-6);
}

/// The FMI 3.0 pair (`dist/fmi3/`, the same model code behind the other face of the layer)
/// gives the FMI 2.0 pair's trajectory to the last bit, in both algorithms and with a mixed
/// pair; the scenario key `fmi_version` picks the pair.
#[test]
fn the_fmi3_pair_flies_the_fmi2_trajectory_bit_for_bit() {
    let r = root();
    let fmi3 = |id: &str| r.join(format!("dist/fmi3/{id}.fmu"));
    for p in [fmi3("QuadrotorPlant"), fmi3("QuadrotorController")] {
        assert!(
            p.is_file(),
            "{} not found: run scripts/build_fmus.sh",
            p.display()
        );
    }
    let bits = |run: &Run| run.data.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
    for algorithm in [Algorithm::GaussSeidel, Algorithm::Jacobi] {
        let two = fly(PAPER, algorithm);
        assert_eq!(two.fmi_versions, [2, 2]);
        // by the scenario key, default FMUs
        let sc = scenario(&PAPER.replacen('{', r#"{"fmi_version": "3.0", "#, 1));
        assert_eq!(sc.fmi_version, 3);
        let opts = Options {
            algorithm: Some(algorithm),
            presets_dir: r.join("fmu-controller/presets"),
            ..Options::default()
        };
        let three = master::run(&sc, &opts).expect("the FMI 3.0 pair flies");
        assert!(three.failure.is_none(), "{:?}", three.failure);
        assert_eq!(three.fmi_versions, [3, 3]);
        assert_eq!(three.header, two.header);
        assert!(
            bits(&three) == bits(&two),
            "FMI 3.0 differs from FMI 2.0 ({algorithm:?})"
        );
        // a mixed pair: the FMI 2.0 plant with the FMI 3.0 controller
        let mut mixed = options(algorithm);
        mixed
            .fmus
            .push(("controller".into(), fmi3("QuadrotorController")));
        let m = master::run(&scenario(PAPER), &mixed).expect("the mixed pair flies");
        assert_eq!(m.fmi_versions, [2, 3]);
        assert!(
            bits(&m) == bits(&two),
            "the mixed pair differs ({algorithm:?})"
        );
    }
}

/// Under FMI 3.0 a failure is reported in FMI 3.0 names and classified as under FMI 2.0.
#[test]
fn an_fmi3_failure_is_told_in_fmi3_names() {
    let sc = scenario(
        r#"{"name": "t", "duration": 5.0, "step": 0.1, "fmi_version": "3.0",
            "plant": {"parameters": {"motor_tau": 0.05}}}"#,
    );
    let opts = Options {
        presets_dir: root().join("fmu-controller/presets"),
        ..Options::default()
    };
    let run = master::run(&sc, &opts).expect("setup");
    let f = run
        .failure
        .as_ref()
        .expect("h = 0.1 s with rotor lag diverges");
    assert_eq!(f.fmu, "plant");
    assert_eq!(f.status, "fmi3Discard");
    assert!(f.call.starts_with("fmi3DoStep("), "{}", f.call);
    assert!(
        f.log.iter().any(|l| l.contains("max_pitch")),
        "the plant's own message is filed under the plant: {:?}",
        f.log
    );
    assert_eq!(run.verdict().early.map(|e| e.kind), Some("divergence"));
    let bad = Scenario::from_json_str(r#"{"fmi_version": "3"}"#, "t").unwrap_err();
    assert!(bad.to_string().contains("\"2.0\" or \"3.0\""), "{bad}");
}

/// Every clock of one 1 ms grid flies the same bits (fmi-cs/src/clock.rs): the exact points,
/// the accumulated ones (PyFMI's `t += h`) and libcosim's nanoseconds (`h_k` off by ulps), over
/// the whole 120 s paper mission, in both FMI versions; only the time column is the master's.
#[test]
fn every_clock_flies_the_paper_mission_in_the_same_bits() {
    let bits = |run: &Run| {
        let n = run.header.len();
        run.data
            .chunks(n)
            .flat_map(|row| row[1..].iter().map(|x| x.to_bits()))
            .collect::<Vec<u64>>()
    };
    for version in ["2.0", "3.0"] {
        let fly_on = |clock: &str| {
            let json = PAPER
                .replacen("\"duration\": 2.0", "\"duration\": 120.0", 1)
                .replacen(
                    '{',
                    &format!(r#"{{"clock": "{clock}", "fmi_version": "{version}", "#),
                    1,
                );
            let sc = scenario(&json);
            let opts = Options {
                presets_dir: root().join("fmu-controller/presets"),
                ..Options::default()
            };
            let run = master::run(&sc, &opts).expect("the pair flies");
            assert!(run.failure.is_none(), "{clock}: {:?}", run.failure);
            assert_eq!(run.nrows(), 120_001);
            run
        };
        let exact = fly_on("exact");
        for clock in ["accumulated", "nanoseconds"] {
            let other = fly_on(clock);
            assert_eq!(other.header, exact.header);
            let (t0, t1) = (col(&exact, "time"), col(&other, "time"));
            assert!(
                t0.iter().zip(&t1).any(|(a, b)| a != b),
                "{clock}: same points"
            );
            assert!(t0.iter().zip(&t1).all(|(a, b)| (a - b).abs() < 1e-9));
            assert!(
                bits(&other) == bits(&exact),
                "FMI {version}: the {clock} clock flies other bits"
            );
        }
    }
}
