//! The plant inside the `fmi2-cs` layer (as a master sees it, minus the C ABI): the table
//! passes the layer's checks, the XML and documentation generate, and a run, a parameter
//! error, a diverging step and the FMU state behave as the layer promises.

use fmi2_cs::{xml, Instance, Log, LogStatus, Model, Phase, Status};
use fmu_plant::Plant;

fn instance() -> Instance<Plant> {
    Instance::new("plant", Log::capture(Plant::INFO.log_categories), false)
}

fn errors(i: &Instance<Plant>) -> Vec<String> {
    i.log()
        .captured()
        .iter()
        .filter(|m| m.0 == LogStatus::Error)
        .map(|m| m.2.clone())
        .collect()
}

#[test]
fn table_passes_the_layer_checks_and_generates() {
    Instance::<Plant>::check_table().unwrap();
    for v in Plant::VARIABLES {
        if let Some(u) = v.unit {
            xml::base_units(u).unwrap_or_else(|e| panic!("{}: {e}", v.name));
        }
    }
    let md = xml::model_description::<Plant>();
    assert!(md.contains(r#"modelIdentifier="QuadrotorPlant""#));
    assert!(md.contains(r#"name="omega1""#) && md.contains(r#"name="on_ground""#));
    assert!(md.contains(r#"<Unit name="N.m.s2">"#));
    assert!(md.contains(r#"name="logEvents""#));
    let doc = fmi2_cs::html::documentation::<Plant>();
    assert!(doc.contains("Ground contact") && doc.contains("dist_gain_psi"));
}

#[test]
fn a_run_through_the_layer() {
    let mut i = instance();
    assert_eq!(i.setup_experiment(None, 0.0, Some(120.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    // a read in initialization mode initializes (and may be repeated)
    assert_eq!(i.get_by_name("y"), Ok(2.0));
    assert_eq!(i.set_by_name("z0", 1.0), Status::Ok);
    assert_eq!(i.get_by_name("z"), Ok(1.0));
    assert_eq!(i.set_by_name("disturbances", 0.0), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let mut t = 0.0;
    for _ in 0..1000 {
        assert_eq!(i.do_step(t, 1e-3), Status::Ok);
        t += 1e-3;
    }
    assert!((i.get_by_name("z").unwrap() - 1.0).abs() < 1e-9);
    // an input set at a communication point is reflected in the direct-feedthrough outputs
    assert_eq!(i.set_by_name("omega1", 0.0), Status::Ok);
    let f1 = i.get_by_name("f1").unwrap();
    assert_eq!(f1, 0.0);
    // the layer refuses what the table declares out of range
    assert_eq!(i.set_by_name("mass", 1.0), Status::Error); // fixed after initialization
    assert_eq!(i.set_by_name("dist_gain_z", 2.0), Status::Ok); // tunable
    assert_eq!(i.phase(), Phase::StepComplete);
}

#[test]
fn invalid_parameter_fails_exit_initialization_naming_it() {
    let mut i = instance();
    i.setup_experiment(None, 0.0, None);
    i.enter_initialization_mode();
    assert_eq!(i.set_by_name("mass", -1.0), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Error);
    let e = errors(&i);
    assert!(
        e.iter().any(|m| m.contains("mass = -1 must be > 0")),
        "{e:?}"
    );
    // the noise std has a declared minimum: refused at set time
    let mut i = instance();
    assert_eq!(i.set_by_name("noise_std_pos", -1.0), Status::Error);
}

#[test]
fn diverging_step_is_an_error_and_rolled_back() {
    let mut i = instance();
    i.setup_experiment(None, 0.0, None);
    i.enter_initialization_mode();
    i.set_by_name("z0", 1.0);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(i.do_step(0.0, 0.01), Status::Ok);
    let z = i.get_by_name("z").unwrap();
    assert_eq!(i.set_by_name("d_ext_theta", 1e9), Status::Ok);
    assert_eq!(i.do_step(0.01, 0.01), Status::Error);
    let e = errors(&i);
    assert!(
        e.iter()
            .any(|m| m.contains("state theta_dot") && m.contains("diverged")),
        "{e:?}"
    );
    assert_eq!(i.get_by_name("z"), Ok(z));
}

#[test]
fn fmu_state_round_trip_through_the_layer() {
    let mut i = instance();
    i.setup_experiment(None, 0.0, None);
    i.enter_initialization_mode();
    i.set_by_name("z0", 3.0);
    i.set_by_name("noise_std_pos", 0.01);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let mut t = 0.0;
    for _ in 0..500 {
        assert_eq!(i.do_step(t, 0.01), Status::Ok);
        t += 0.01;
    }
    let snap = i.snapshot().unwrap();
    let bytes = i.serialize(&snap).unwrap();
    let mut ahead = Vec::new();
    for _ in 0..300 {
        assert_eq!(i.do_step(t, 0.01), Status::Ok);
        t += 0.01;
        ahead.push((
            i.get_by_name("meas_x").unwrap(),
            i.get_by_name("d_psi").unwrap(),
        ));
    }
    let back = i.deserialize(&bytes).unwrap();
    assert_eq!(i.restore(&back), Status::Ok);
    let mut t = i.time();
    for a in ahead {
        assert_eq!(i.do_step(t, 0.01), Status::Ok);
        t += 0.01;
        let b = (
            i.get_by_name("meas_x").unwrap(),
            i.get_by_name("d_psi").unwrap(),
        );
        assert_eq!(a.0.to_bits(), b.0.to_bits());
        assert_eq!(a.1.to_bits(), b.1.to_bits());
    }
}
