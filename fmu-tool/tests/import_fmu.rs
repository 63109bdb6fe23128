//! An independent importer accepts the packed plant: rust-fmi (`fmi` 0.8) unzips
//! `dist/QuadrotorPlant.fmu`, parses its modelDescription.xml with its own schema, loads the
//! shared library, instantiates it for co-simulation and flies 1 s at hover.
//!
//! The FMU is made by `scripts/build_fmus.sh` (scripts/test.sh runs this test after it); when
//! it is missing this test fails rather than skips.

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::schema::ScalarVariableElement;
use fmi::fmi2::Fmi2Res;
use fmi::traits::FmiImport;

const H: f64 = 1e-3;
const STEPS: usize = 1000;

fn fmu_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("dist")
        .join("QuadrotorPlant.fmu")
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|e| panic!("QuadrotorPlant.fmu has no variable {name}: {e}"))
        .value_reference
}

fn real_start(import: &Fmi2Import, name: &str) -> f64 {
    let v = import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|e| panic!("QuadrotorPlant.fmu has no variable {name}: {e}"));
    match &v.elem {
        ScalarVariableElement::Real(r) => r
            .start
            .unwrap_or_else(|| panic!("{name} has no start value")),
        other => panic!("{name} is not a Real: {other:?}"),
    }
}

#[test]
fn plant_fmu_hovers_under_rust_fmi() {
    let path = fmu_path();
    assert!(
        path.is_file(),
        "{} not found: run scripts/build_fmus.sh first (this test loads the packed FMU)",
        path.display()
    );

    let import: Fmi2Import = fmi::import::from_path(&path)
        .unwrap_or_else(|e| panic!("rust-fmi cannot import {}: {e}", path.display()));
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    let cs = md.co_simulation.as_ref().expect("no CoSimulation element");
    assert_eq!(cs.model_identifier, "QuadrotorPlant");

    let hover = (real_start(&import, "mass") * real_start(&import, "g")
        / (4.0 * real_start(&import, "thrust_coeff")))
    .sqrt();
    let omegas = [
        vr(&import, "omega1"),
        vr(&import, "omega2"),
        vr(&import, "omega3"),
        vr(&import, "omega4"),
    ];
    let (vr_x, vr_y, vr_z, vr_vz) = (
        vr(&import, "x"),
        vr(&import, "y"),
        vr(&import, "z"),
        vr(&import, "vz"),
    );
    let (x0, y0, z0) = (0.25, -0.5, 1.0);

    let mut inst = import
        .instantiate_cs("plant", false, true)
        .expect("fmi2Instantiate returned NULL");
    assert_eq!(Common::get_version(&inst), "2.0");

    inst.setup_experiment(None, 0.0, Some(STEPS as f64 * H))
        .expect("fmi2SetupExperiment");
    inst.set_boolean(&[vr(&import, "disturbances")], &[0])
        .expect("fmi2SetBoolean disturbances = false");
    inst.set_real(
        &[vr(&import, "x0"), vr(&import, "y0"), vr(&import, "z0")],
        &[x0, y0, z0],
    )
    .expect("fmi2SetReal x0, y0, z0");
    inst.enter_initialization_mode()
        .expect("fmi2EnterInitializationMode");
    inst.set_real(&omegas, &[hover; 4])
        .expect("fmi2SetReal omega1..4 = hover speed");
    inst.exit_initialization_mode()
        .expect("fmi2ExitInitializationMode");

    let mut pos = [0.0; 4];
    for k in 0..STEPS {
        let t = k as f64 * H;
        match inst.do_step(t, H, true) {
            Ok(Fmi2Res::OK) => {}
            other => panic!("fmi2DoStep({t}, {H}) returned {other:?}, expected fmi2OK"),
        }
        inst.get_real(&[vr_x, vr_y, vr_z, vr_vz], &mut pos)
            .expect("fmi2GetReal");
        for (name, got, want) in [("x", pos[0], x0), ("y", pos[1], y0), ("z", pos[2], z0)] {
            assert!(
                (got - want).abs() <= 1e-9,
                "hover: {name} = {got} at t = {} s, started at {want}",
                t + H
            );
        }
        assert!(
            pos[3].abs() <= 1e-9,
            "hover: vz = {} at t = {} s",
            pos[3],
            t + H
        );
    }
    match inst.terminate() {
        Ok(Fmi2Res::OK) => {}
        other => panic!("fmi2Terminate returned {other:?}"),
    }
}
