//! Nanoseconds per `fmi2DoStep` of each FMU at default settings, through the C entry points
//! (`fmi_cs::abi`, in process, no dlopen), on the paper mission's own trajectory: each FMU
//! is stepped alone with the inputs it received at that step of a recorded closed-loop
//! flight (120 s at 1 ms), so every branch it takes in the mission is exercised.
//!
//! `set_real+fmi2DoStep`: the master's work for one FMU step: `fmi2SetReal` of its wired
//! inputs, then `fmi2DoStep` (which brings direct-feedthrough outputs up to date first).
//! The `fmi2SetReal`/`fmi2GetReal` benches give the cost of those calls alone.

use std::hint::black_box;
use std::time::{Duration, Instant};

use bench::abi::{Fmu, OK};
use bench::mission::{record, Mission, Recording};
use bench::{ports, PLANT_MISSION};
use criterion::{criterion_group, criterion_main, Criterion};
use fmu_controller::Controller;
use fmu_plant::Plant;

fn plant_at_start(stop: f64) -> Fmu<Plant> {
    Fmu::<Plant>::initialized("plant", stop, &PLANT_MISSION)
}

fn controller_at_start(rec: &Recording, stop: f64) -> Fmu<Controller> {
    let mut c = Fmu::<Controller>::instantiate("controller");
    c.setup(0.0, Some(stop));
    c.enter_init();
    let v = ports().controller_in;
    assert_eq!(c.set_real(&v, &rec.meas0), OK);
    c.exit_init();
    c
}

fn steps(c: &mut Criterion) {
    let m = Mission::default();
    let h = m.h;
    let rec = record(&m);
    let n = rec.omega.len();
    let w = ports();
    let (p_omega, c_meas, p_meas, c_omega) =
        (w.plant_in, w.controller_in, w.plant_out, w.controller_out);

    let mut g = c.benchmark_group("fmi2DoStep");
    g.measurement_time(Duration::from_secs(8));
    // The flight is replayed in pieces of the mission: a fresh instance (not timed) whenever
    // the mission's 120 000 steps are used up.
    g.bench_function("plant/set_real+fmi2DoStep", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut left = iters as usize;
            while left > 0 {
                let chunk = left.min(n);
                let mut p = plant_at_start(m.t_end);
                let t0 = Instant::now();
                for k in 0..chunk {
                    let s =
                        p.set_real(&p_omega, black_box(&rec.omega[k])) | p.do_step(k as f64 * h, h);
                    debug_assert_eq!(s, OK);
                    black_box(s);
                }
                total += t0.elapsed();
                drop(p);
                left -= chunk;
            }
            total
        })
    });
    g.bench_function("controller/set_real+fmi2DoStep", |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            let mut left = iters as usize;
            while left > 0 {
                let chunk = left.min(n);
                let mut ctl = controller_at_start(&rec, m.t_end);
                let t0 = Instant::now();
                for k in 0..chunk {
                    let s = ctl.set_real(&c_meas, black_box(&rec.meas[k]))
                        | ctl.do_step(k as f64 * h, h);
                    debug_assert_eq!(s, OK);
                    black_box(s);
                }
                total += t0.elapsed();
                drop(ctl);
                left -= chunk;
            }
            total
        })
    });
    g.finish();

    let mut g = c.benchmark_group("get_set");
    let mut p = plant_at_start(m.t_end);
    let mut ctl = controller_at_start(&rec, m.t_end);
    let (mut out12, mut out4) = ([0.0; 12], [0.0; 4]);
    g.bench_function("plant/fmi2SetReal(omega1..4)", |b| {
        b.iter(|| p.set_real(&p_omega, black_box(&rec.omega[100])))
    });
    // no value set since the last get: no output refresh, the plain read
    g.bench_function("plant/fmi2GetReal(12 wired outputs)", |b| {
        b.iter(|| p.get_real(&p_meas, black_box(&mut out12)))
    });
    g.bench_function("controller/fmi2SetReal(12 wired inputs)", |b| {
        b.iter(|| ctl.set_real(&c_meas, black_box(&rec.meas[100])))
    });
    g.bench_function("controller/fmi2GetReal(omega1..4)", |b| {
        b.iter(|| ctl.get_real(&c_omega, black_box(&mut out4)))
    });
    g.finish();
}

criterion_group!(benches, steps);
criterion_main!(benches);
