//! The paper mission (120 s at a 1 ms communication step, Gauss-Seidel) at three levels of
//! the stack (`bench::mission`): the model crates alone, through `fmi_cs::Instance`, and
//! through the C entry points; then how the cost grows with the internal step count
//! (`max_internal_step` of both FMUs) and with the mission length.
//!
//! The native master (`quadsim`) and the fmpy master are timed by `scripts/bench.sh`.

use std::hint::black_box;
use std::time::Duration;

use bench::mission::{Level, Mission};
use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};

fn mission(c: &mut Criterion) {
    let paper = Mission::default();
    let mut g = c.benchmark_group("mission_120s_1ms");
    // one iteration is a whole mission (0.1 to 0.4 s): flat sampling, 10 samples
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(15));
    g.throughput(Throughput::Elements(paper.steps() as u64));
    for l in Level::ALL {
        g.bench_function(l.name(), |b| b.iter(|| l.run(black_box(&paper))));
    }
    g.finish();

    // internal steps per communication step: 1, 2, 4, 10 (10 s of the mission)
    let mut g = c.benchmark_group("internal_steps_10s_1ms");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(6));
    for n in [1u32, 2, 4, 10] {
        let m = Mission {
            t_end: 10.0,
            h: 1e-3,
            max_internal_step: Some(1e-3 / n as f64),
        };
        g.throughput(Throughput::Elements(m.steps() as u64));
        g.bench_with_input(BenchmarkId::new("abi", n), &m, |b, m| {
            b.iter(|| Level::Abi.run(black_box(m)))
        });
    }
    g.finish();

    // mission length at 1 ms: 10, 30, 60, 120 s
    let mut g = c.benchmark_group("mission_length_1ms");
    g.sampling_mode(SamplingMode::Flat);
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(8));
    for t_end in [10.0, 30.0, 60.0, 120.0] {
        let m = Mission {
            t_end,
            ..Mission::default()
        };
        g.throughput(Throughput::Elements(m.steps() as u64));
        g.bench_with_input(BenchmarkId::new("abi", t_end as u32), &m, |b, m| {
            b.iter(|| Level::Abi.run(black_box(m)))
        });
    }
    g.finish();
}

criterion_group!(benches, mission);
criterion_main!(benches);
