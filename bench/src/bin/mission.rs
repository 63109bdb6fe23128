//! Time the closed loop of `bench::mission` (a plain timer for scripts: `scripts/bench.sh`
//! and `scripts/peers/run_peers.sh`; the statistics live in `cargo bench -p bench`).
//!
//! `mission [LEVEL...] [--t-end S] [--h S] [--max-internal-step S] [--repeat N]`
//! LEVEL: models, instance, abi (default: all). Prints one JSON object per level:
//! the best and the median wall time of N runs, per communication step in microseconds.

use std::time::Instant;

use bench::mission::{Level, Mission};

const USAGE: &str =
    "usage: mission [models|instance|abi ...] [--t-end S] [--h S] [--max-internal-step S] [--repeat N]";

/// A command-line mistake: the reason and the usage on stderr, exit status 2.
fn usage_error(why: &str) -> ! {
    eprintln!("mission: {why}\n{USAGE}");
    std::process::exit(2)
}

fn main() {
    let mut m = Mission::default();
    let mut repeat = 5usize;
    let mut levels = vec![];
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut num = |what: &str| -> f64 {
            match args.next().map(|x| x.parse::<f64>()) {
                Some(Ok(x)) if x.is_finite() && x > 0.0 => x,
                _ => usage_error(&format!("{what} needs a number > 0")),
            }
        };
        match a.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}");
                return;
            }
            "--t-end" => m.t_end = num("--t-end"),
            "--h" => m.h = num("--h"),
            "--max-internal-step" => m.max_internal_step = Some(num("--max-internal-step")),
            "--repeat" => repeat = num("--repeat") as usize,
            l => levels.push(
                Level::parse(l).unwrap_or_else(|| usage_error(&format!("unknown level {l:?}"))),
            ),
        }
    }
    if levels.is_empty() {
        levels = Level::ALL.to_vec();
    }
    let mut ends = vec![];
    for l in levels {
        let mut times = vec![];
        let mut out = None;
        for _ in 0..repeat.max(1) {
            let t0 = Instant::now();
            let o = std::hint::black_box(l.run(std::hint::black_box(&m)));
            times.push(t0.elapsed().as_secs_f64());
            out = Some(o);
        }
        let o = out.unwrap();
        times.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let n = o.steps as f64;
        println!(
            "{{\"level\": \"{}\", \"t_end\": {}, \"h\": {}, \"max_internal_step\": {}, \"steps\": {}, \
             \"runs\": {}, \"best_s\": {:.6}, \"median_s\": {:.6}, \"us_per_step_best\": {:.4}, \
             \"us_per_step_median\": {:.4}, \"end\": [{:.9}, {:.9}, {:.9}]}}",
            l.name(),
            m.t_end,
            m.h,
            m.max_internal_step.map_or("null".into(), |x| x.to_string()),
            o.steps,
            times.len(),
            times[0],
            times[times.len() / 2],
            times[0] / n * 1e6,
            times[times.len() / 2] / n * 1e6,
            o.end[0],
            o.end[1],
            o.end[2]
        );
        ends.push(o.end);
    }
    // the levels fly the same flight: same end point to the last bit
    for e in &ends[1..] {
        assert_eq!(e, &ends[0], "the levels disagree: {ends:?}");
    }
}
