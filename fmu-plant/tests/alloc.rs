//! `do_step` (and `update_outputs`) allocate nothing after `initialize`: counted with a
//! global allocator that counts the allocations of the current thread.

use fmi_cs::{find_var, Log, Model, Values};
use fmu_plant::{Plant, HOVER_OMEGA};

#[global_allocator]
static GLOBAL: fmi_cs::testing::CountingAlloc = fmi_cs::testing::CountingAlloc;

use fmi_cs::testing::allocs;

#[test]
fn do_step_does_not_allocate() {
    let vars = Plant::VARIABLES;
    let vr = |n: &str| find_var(vars, n).unwrap().vr;
    let mut v = Values::from_start(vars);
    // everything on: disturbances, noise, ground contact with a lift-off and a touchdown
    v.set_real(vr("noise_std_pos"), 0.01);
    v.set_real(vr("noise_std_att"), 0.001);
    let (w1, w2, w3, w4) = (vr("omega1"), vr("omega2"), vr("omega3"), vr("omega4"));
    let mut log = Log::silent(Plant::INFO.log_categories);
    // a capturing logger with the category off must not allocate either
    let mut cap = Log::capture(Plant::INFO.log_categories);
    let mut p = Plant::new();
    p.initialize(&mut v, 0.0, &mut log).unwrap();

    let before = allocs();
    let mut t = 0.0;
    let h = 7e-3;
    for n in 0..3000 {
        // climb for 1 s, then fall back to the ground
        let w = if n < 150 { 1.2 * HOVER_OMEGA } else { 0.0 };
        for r in [w1, w2, w3, w4] {
            v.set_real(r, w);
        }
        p.update_outputs(&mut v, t, &mut log).unwrap();
        let l = if n % 2 == 0 { &mut log } else { &mut cap };
        p.do_step(&mut v, t, h, l).unwrap();
        t += h;
    }
    let after = allocs();
    assert_eq!(
        after - before,
        0,
        "do_step allocated {} times",
        after - before
    );
    assert!(p.on_ground(), "the flight should have landed");
    assert!(cap.captured().is_empty());
    // the counter does see allocations
    let probe = std::hint::black_box(vec![0u8; 16]);
    assert!(allocs() > after);
    drop(probe);
}

#[test]
fn do_step_with_rotor_lag_and_sensor_delay_does_not_allocate() {
    let vars = Plant::VARIABLES;
    let vr = |n: &str| find_var(vars, n).unwrap().vr;
    let mut v = Values::from_start(vars);
    v.set_real(vr("noise_std_pos"), 0.01);
    v.set_real(vr("motor_tau"), 0.04);
    v.set_int(vr("sensor_delay_samples"), 1000);
    let ws = [vr("omega1"), vr("omega2"), vr("omega3"), vr("omega4")];
    let mut log = Log::silent(Plant::INFO.log_categories);
    let mut p = Plant::new();
    p.initialize(&mut v, 0.0, &mut log).unwrap();
    // the layer's backup before every step: clone_from reuses the delay line's buffer
    // once it has its length (the first backup allocates it)
    let mut backup = Plant::new();
    backup.clone_from(&p);

    let before = allocs();
    let mut t = 0.0;
    let h = 1e-3;
    for n in 0..3000 {
        // climb, then a clamped command (the warning goes to a silent log)
        let w = if n < 300 { 1.2 * HOVER_OMEGA } else { -1.0 };
        for &r in &ws {
            v.set_real(r, w);
        }
        p.update_outputs(&mut v, t, &mut log).unwrap();
        backup.clone_from(&p);
        p.do_step(&mut v, t, h, &mut log).unwrap();
        t += h;
    }
    let after = allocs();
    assert_eq!(
        after - before,
        0,
        "do_step allocated {} times",
        after - before
    );
}
