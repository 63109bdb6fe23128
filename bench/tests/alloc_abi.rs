//! No heap allocation in `fmi2DoStep`, `fmi2SetReal` and `fmi2GetReal` of either FMU after
//! initialization, through the C entry points (`fmi2_cs::abi`, the functions the exported
//! `fmi2*` symbols call), in the paper mission's closed loop (Gauss-Seidel) with a C logger
//! installed. Counted with a global allocator counting the current thread's allocations.
//!
//! Self-contained (it uses only `fmi2_cs`, `fmu_plant` and `fmu_controller`), so that it can
//! move as is to `fmi2-cs/tests/alloc_abi.rs` once `fmi2-cs` has the two model crates as
//! dev-dependencies.

use fmi2_cs::sys::*;
use fmu_controller::Controller;
use fmu_plant::Plant;

#[global_allocator]
static GLOBAL: fmi2_cs::testing::CountingAlloc = fmi2_cs::testing::CountingAlloc;

use fmi2_cs::testing::allocs;

// The C-side driver is the benchmark crate's (bench::abi): the same entry points, a quiet logger.
use bench::abi::{Fmu, OK};
use bench::{vrs, OMEGA, WIRED};

const PLANT_MISSION: [(&str, f64); 3] = [("x0", 0.0), ("y0", 2.0), ("z0", 0.0)];

// ------------------------------------------------------------------------------ tests

/// Allocations counted in each call kind: `[plant DoStep, plant SetReal, plant GetReal,
/// controller DoStep, controller SetReal, controller GetReal]`.
type Counts = [u64; 6];

fn count(c: &mut u64, f: impl FnOnce() -> u32) {
    let before = allocs();
    let s = f();
    *c += allocs() - before;
    assert_eq!(s, OK);
}

/// Fly `steps` steps of `h` through the C entry points; the plant and controller parameters
/// are applied in initialization mode.
fn fly(plant_params: &[(&str, f64)], ctrl_params: &[(&str, f64)], h: f64, steps: usize) -> Counts {
    let t_end = h * steps as f64;
    let mut plant = Fmu::<Plant>::instantiate("plant");
    let mut ctrl = Fmu::<Controller>::instantiate("controller");
    plant.setup(0.0, Some(t_end));
    ctrl.setup(0.0, Some(t_end));
    plant.enter_init();
    ctrl.enter_init();
    for (k, x) in PLANT_MISSION.iter().chain(plant_params) {
        plant.set_by_name(k, *x);
    }
    for (k, x) in ctrl_params {
        ctrl.set_by_name(k, *x);
    }
    let p_meas = vrs::<Plant, 12>(&WIRED);
    let c_meas = vrs::<Controller, 12>(&WIRED);
    let p_omega = vrs::<Plant, 4>(&OMEGA);
    let c_omega = vrs::<Controller, 4>(&OMEGA);
    // the truth and the observers, read as a logging master would (more GetReal)
    let p_truth = vrs::<Plant, 6>(&["x", "y", "z", "phi", "theta", "psi"]);
    let c_obs = vrs::<Controller, 6>(&["d_hat_x", "d_hat_y", "d_hat_z", "x_hat", "y_hat", "z_hat"]);
    let (mut meas, mut w, mut six) = ([0.0; 12], [0.0; 4], [0.0; 6]);
    assert_eq!(plant.get_real(&p_meas, &mut meas), OK);
    assert_eq!(ctrl.set_real(&c_meas, &meas), OK);
    plant.exit_init();
    ctrl.exit_init();
    assert_eq!(ctrl.get_real(&c_omega, &mut w), OK);
    assert_eq!(plant.set_real(&p_omega, &w), OK);
    let mut n: Counts = [0; 6];
    for k in 0..steps {
        let t = k as f64 * h;
        let [pd, ps, pg, cd, cs, cg] = &mut n;
        count(pd, || plant.do_step(t, h));
        count(pg, || plant.get_real(&p_meas, &mut meas));
        count(pg, || plant.get_real(&p_truth, &mut six));
        count(cs, || ctrl.set_real(&c_meas, &meas));
        count(cd, || ctrl.do_step(t, h));
        count(cg, || ctrl.get_real(&c_omega, &mut w));
        count(cg, || ctrl.get_real(&c_obs, &mut six));
        count(ps, || plant.set_real(&p_omega, &w));
        // a set followed by a get: the plant's direct-feedthrough outputs are refreshed
        count(pg, || plant.get_real(&p_truth, &mut six));
    }
    let mut z = [0.0];
    plant.get_real(&vrs::<Plant, 1>(&["z"]), &mut z);
    // (tracking is tested elsewhere: here only that the flight took off and stayed up)
    assert!(
        z[0] > 0.9 && z[0] < 1.0 + t_end / 10.0 + 1.0,
        "the flight should follow the helix (t = {t_end}, h = {h}: z = {})",
        z[0]
    );
    n
}

fn assert_none(what: &str, n: Counts) {
    let names = [
        "plant fmi2DoStep",
        "plant fmi2SetReal",
        "plant fmi2GetReal",
        "controller fmi2DoStep",
        "controller fmi2SetReal",
        "controller fmi2GetReal",
    ];
    for (c, name) in n.iter().zip(names) {
        assert_eq!(*c, 0, "{what}: {name} allocated {c} times");
    }
}

#[test]
fn hot_path_does_not_allocate() {
    // 20 s of the paper mission at 1 ms (take-off, d_psi jumps, the 15 s jumps)
    assert_none("defaults", fly(&[], &[], 1e-3, 20_000));
    // sensor noise on, several internal steps per communication step in both FMUs
    assert_none(
        "noise, 4 internal steps",
        fly(
            &[
                ("noise_std_pos", 1e-3),
                ("noise_std_att", 1e-4),
                ("max_internal_step", 2.5e-4),
            ],
            &[("max_internal_step", 2.5e-4)],
            1e-3,
            20_000,
        ),
    );
    // a 10 ms communication step: 10 internal steps, steps that straddle jump instants
    assert_none("h = 10 ms", fly(&[], &[], 1e-2, 2_000));
    // the counter does see allocations
    let before = allocs();
    let probe = std::hint::black_box(vec![0u8; 16]);
    assert!(allocs() > before);
    drop(probe);
}

/// `fmi2GetBoolean` (e.g. `rotor_saturated`, `on_ground` read every step) does not allocate
/// either (it converts through a stack buffer).
#[test]
fn get_boolean_does_not_allocate() {
    let mut ctrl = Fmu::<Controller>::instantiate("controller");
    ctrl.setup(0.0, None);
    ctrl.enter_init();
    ctrl.exit_init();
    let vr = vrs::<Controller, 1>(&["rotor_saturated"]);
    let mut b: fmi2Boolean = 0;
    let before = allocs();
    for _ in 0..100 {
        // SAFETY: live component, one-element arrays.
        let s = unsafe {
            fmi2_cs::abi::get_boolean::<Controller>(ctrl.component(), vr.as_ptr(), 1, &mut b)
        };
        assert_eq!(s, OK);
    }
    assert_eq!(allocs() - before, 0, "fmi2GetBoolean allocated");
}

/// `fmi2SetBoolean` and `fmi2SetInteger` convert value by value inside the set: no allocation
/// (a master may set a switch or a seed before every run of a campaign).
#[test]
fn set_boolean_and_set_integer_do_not_allocate() {
    let plant = Fmu::<Plant>::instantiate("plant");
    let vb = vrs::<Plant, 1>(&["disturbances"]);
    let vi = vrs::<Plant, 1>(&["disturbance_seed"]);
    let before = allocs();
    for k in 0..100 {
        let b: fmi2Boolean = k % 2;
        let i: fmi2Integer = k;
        // SAFETY: live component, one-element arrays.
        let (sb, si) = unsafe {
            (
                fmi2_cs::abi::set_boolean::<Plant>(plant.component(), vb.as_ptr(), 1, &b),
                fmi2_cs::abi::set_integer::<Plant>(plant.component(), vi.as_ptr(), 1, &i),
            )
        };
        assert_eq!((sb, si), (OK, OK));
    }
    assert_eq!(
        allocs() - before,
        0,
        "fmi2SetBoolean/fmi2SetInteger allocated"
    );
}
