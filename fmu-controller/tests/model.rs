//! The controller as an FMU instance (through `fmi_cs::Instance`): sampled-data timing,
//! parameter validation, mixing against the plant, FMU state.

mod common;

use common::*;
use fmi_cs::{Instance, Log, LogStatus, Model, Status};
use fmu_controller::{vr, Controller};
use fmu_plant::Plant;

fn controller() -> Instance<Controller> {
    let mut c =
        Instance::<Controller>::new("c", Log::capture(Controller::INFO.log_categories), false);
    assert_eq!(c.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(c.enter_initialization_mode(), Status::Ok);
    c
}

fn outputs(c: &mut Instance<Controller>) -> Vec<f64> {
    let vrs: Vec<u32> = Controller::VARIABLES
        .iter()
        .filter(|v| v.causality == fmi_cs::Causality::Output && v.ty == fmi_cs::VarType::Real)
        .map(|v| v.vr)
        .collect();
    let mut out = vec![0.0; vrs.len()];
    assert_eq!(c.get_real(&vrs, &mut out), Status::Ok);
    out
}

#[test]
fn table_passes_the_layer_checks() {
    Instance::<Controller>::check_table().unwrap();
}

#[test]
fn outputs_change_only_in_do_step() {
    let mut c = controller();
    assert_eq!(c.set_real(&[vr::meas_y], &[2.0]), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    let before = outputs(&mut c);
    // new measurements and references: no direct feedthrough
    assert_eq!(
        c.set_real(
            &[vr::meas_x, vr::meas_z, vr::vx, vr::x_ref],
            &[0.5, 0.3, 1.0, 4.0]
        ),
        Status::Ok
    );
    assert_eq!(outputs(&mut c), before);
    assert_eq!(c.do_step(0.0, 1e-3), Status::Ok);
    assert_ne!(outputs(&mut c), before);
}

#[test]
fn initial_command_starts_the_filters_on_the_reference() {
    let mut c = controller();
    assert_eq!(c.set_real(&[vr::meas_y], &[2.0]), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    let mut v = [0.0; 8];
    let vrs = [
        vr::z1_x,
        vr::z1_y,
        vr::z1_z,
        vr::z2_x,
        vr::z2_y,
        vr::z2_z,
        vr::ref_z,
        vr::U_z,
    ];
    assert_eq!(c.get_real(&vrs, &mut v), Status::Ok);
    assert_eq!(&v[..3], &[0.0, 2.0, 1.0]);
    assert_eq!(&v[3..6], &[0.0, 0.0, 0.0]);
    assert_eq!(v[6], 1.0);
    // 1 m below the reference at rest: climb (U_z = -xi1 + k p xi1 ... > 0)
    assert!(v[7] > 0.0);
}

#[test]
fn parameter_validation_names_the_parameter() {
    let cases: &[(&str, f64)] = &[
        ("mass", 0.0),
        ("Ix", 0.0),
        ("Iz", 0.0),
        ("eps_z", 0.0),
        ("eps_phi", 0.0),
        ("tau", 0.0),
        ("lambda_x", 0.0),
        ("p_theta", 0.0),
        ("m2_y", 0.0),
        ("thrust_coeff", 0.0),
        ("max_internal_step", 0.0),
        ("accel_z_min", 0.0),
    ];
    for &(name, x) in cases {
        let mut c = controller();
        assert_eq!(c.set_by_name(name, x), Status::Ok, "{name}");
        assert_eq!(c.exit_initialization_mode(), Status::Error, "{name}");
        let msg = &c.log().captured().last().unwrap().2;
        assert!(msg.contains(name), "{name}: {msg}");
    }
    // omega_max <= omega_min
    let mut c = controller();
    assert_eq!(c.set_by_name("omega_min", 1500.0), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Error);
    assert!(c.log().captured().last().unwrap().2.contains("omega_max"));
    // negative values are refused when set (table minimum)
    let mut c = controller();
    assert_eq!(c.set_by_name("mass", -1.0), Status::Error);
    // the enumerations accept only their items
    assert_eq!(c.set_by_name("control_law", 3.0), Status::Error);
    assert_eq!(c.set_by_name("reference", 0.0), Status::Error);
}

/// The controller's U_p, U_phi, U_theta, U_psi (from its commanded speeds) equal what the
/// plant reports for the same speeds: the inversion round-trips with the plant's mixing.
#[test]
fn mixing_round_trips_with_the_plant() {
    let mut c = controller();
    // a tilted, yawed, off-reference state so that all four inputs are non-zero
    let vrs = [
        vr::meas_x,
        vr::meas_y,
        vr::meas_z,
        vr::meas_phi,
        vr::meas_theta,
        vr::meas_psi,
    ];
    assert_eq!(
        c.set_real(&vrs, &[0.3, 1.8, 0.5, 0.05, -0.04, 0.1]),
        Status::Ok
    );
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    let mut p = Instance::<Plant>::new("p", Log::silent(Plant::INFO.log_categories), false);
    assert_eq!(p.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(p.enter_initialization_mode(), Status::Ok);
    assert_eq!(p.set_by_name("z0", 5.0), Status::Ok);
    assert_eq!(p.exit_initialization_mode(), Status::Ok);
    let omega = ["omega1", "omega2", "omega3", "omega4"].map(|n| Instance::<Plant>::vr(n).unwrap());
    let u_names = ["U_p", "U_phi", "U_theta", "U_psi"];
    let pu = u_names.map(|n| Instance::<Plant>::vr(n).unwrap());
    let cu = u_names.map(|n| Instance::<Controller>::vr(n).unwrap());
    for k in 0..20 {
        let mut w = [0.0; 4];
        assert_eq!(
            c.get_real(&[vr::omega1, vr::omega2, vr::omega3, vr::omega4], &mut w),
            Status::Ok
        );
        let mut want = [0.0; 4];
        assert_eq!(c.get_real(&cu, &mut want), Status::Ok);
        assert_eq!(p.set_real(&omega, &w), Status::Ok);
        assert_eq!(p.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
        let mut got = [0.0; 4];
        assert_eq!(p.get_real(&pu, &mut got), Status::Ok);
        for i in 0..4 {
            assert!(
                (got[i] - want[i]).abs() <= 1e-12 * want[i].abs().max(1e-3),
                "{}: {} vs {}",
                u_names[i],
                got[i],
                want[i]
            );
        }
        assert!(want[1] != 0.0 && want[2] != 0.0 && want[3] != 0.0);
        assert_eq!(c.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
}

#[test]
fn fmu_state_restores_bit_for_bit() {
    let mut c = controller();
    assert_eq!(c.set_real(&[vr::meas_y], &[2.0]), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    for k in 0..100 {
        assert_eq!(c.set_real(&[vr::meas_z], &[k as f64 * 1e-4]), Status::Ok);
        assert_eq!(c.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
    }
    let snap = c.snapshot().unwrap();
    let bytes = c.serialize(&snap).unwrap();
    let run = |c: &mut Instance<Controller>| {
        for k in 100..200 {
            assert_eq!(c.set_real(&[vr::meas_z], &[k as f64 * 1e-4]), Status::Ok);
            assert_eq!(c.do_step(k as f64 * 1e-3, 1e-3), Status::Ok);
        }
        outputs(c)
    };
    let a = run(&mut c);
    assert_eq!(c.restore(&snap), Status::Ok);
    let b = run(&mut c);
    let snap2 = c.deserialize(&bytes).unwrap();
    assert_eq!(c.restore(&snap2), Status::Ok);
    let d = run(&mut c);
    assert_eq!(a, b);
    assert_eq!(a, d);
}

#[test]
fn saturation_warns_at_a_limited_rate() {
    // omega_max below hover: every command saturates; the warning comes once per second.
    let mut c = controller();
    assert_eq!(c.set_by_name("omega_max", 500.0), Status::Ok);
    assert_eq!(c.exit_initialization_mode(), Status::Ok);
    for k in 0..2500 {
        let s = c.do_step(k as f64 * 1e-3, 1e-3);
        assert!(matches!(s, Status::Ok | Status::Warning));
    }
    let warnings = c
        .log()
        .captured()
        .iter()
        .filter(|m| m.0 == LogStatus::Warning)
        .count();
    assert_eq!(warnings, 3, "{:?}", c.log().captured());
    let mut sat = [false];
    assert_eq!(c.get_boolean(&[vr::rotor_saturated], &mut sat), Status::Ok);
    assert!(sat[0]);
}

#[test]
fn hover_reference_holds_the_hover_point() {
    fn hover(_: f64) -> [f64; 4] {
        [0.5, 1.5, 2.0, 0.0]
    }
    let f = fly(&Config {
        t_end: 30.0,
        compare: Some(hover),
        ..Config::default()
            .ctrl("reference", 3.0)
            .ctrl("hover_x", 0.5)
            .ctrl("hover_y", 1.5)
            .ctrl("hover_z", 2.0)
            .plant("disturbances", 0.0)
    });
    println!("{}", report("hover", &f));
    assert!(f.failed_at.is_none());
    assert!(f.max_max_err() < 1e-3, "{:?}", f.max_err);
}

#[test]
fn coarse_communication_steps_still_fly() {
    // 5 ms communication steps with 1 ms internal steps: a slower sampled-data loop.
    let f = fly(&Config {
        h: 5e-3,
        t_end: 60.0,
        ..Config::default()
    });
    println!("{}", report("h = 5 ms", &f));
    assert!(f.failed_at.is_none());
    assert!(f.rmse.iter().all(|&e| e < 0.03), "{:?}", f.rmse);
}

#[test]
fn model_description_generates_with_every_unit() {
    for v in Controller::VARIABLES {
        if let Some(u) = v.unit {
            fmi_cs::xml::base_units(u).unwrap_or_else(|e| panic!("{}: {e}", v.name));
        }
    }
    let xml = fmi_cs::xml::model_description::<Controller>();
    assert!(xml.contains("modelIdentifier=\"QuadrotorController\""));
    assert!(xml.contains("name=\"omega1\""));
}
