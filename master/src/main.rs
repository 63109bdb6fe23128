//! `quadsim`: run a scenario with the native Rust master.

use std::path::PathBuf;
use std::process::ExitCode;

use master::{Algorithm, Options, Scenario};

const USAGE: &str = "\
usage: quadsim [--plant FMU] [--controller FMU] [--presets DIR] [--out DIR]
               [--algorithm gauss-seidel|jacobi] [--step H] [--fmu-logging] [--quiet]
               SCENARIO.json

Runs the quadrotor closed loop of docs/scenario-format.md and writes
OUT/<name>/trajectory.csv and OUT/<name>/summary.json.
Defaults: dist/QuadrotorPlant.fmu, dist/QuadrotorController.fmu, fmu-controller/presets,
out (relative to the repository root). Exit code 0: done; 1: an FMU returned a non-OK
status (the rows until then are written); 2: bad input.";

struct Cli {
    opts: Options,
    out: PathBuf,
    scenario: PathBuf,
    quiet: bool,
}

fn parse_args() -> Result<Option<Cli>, String> {
    let mut opts = Options::default();
    let mut out = master::repo_root().join("out");
    let mut scenario = None;
    let mut quiet = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let (key, inline) = match a.split_once('=') {
            Some((k, v)) if k.starts_with("--") => (k.to_string(), Some(v.to_string())),
            _ => (a.clone(), None),
        };
        let mut value = |name: &str| -> Result<String, String> {
            inline
                .clone()
                .or_else(|| args.next())
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match key.as_str() {
            "-h" | "--help" => return Ok(None),
            "--plant" => opts.plant = value("--plant")?.into(),
            "--controller" => opts.controller = value("--controller")?.into(),
            "--presets" => opts.presets_dir = value("--presets")?.into(),
            "--out" => out = value("--out")?.into(),
            "--algorithm" => {
                let v = value("--algorithm")?;
                opts.algorithm = Some(v.parse::<Algorithm>()?);
            }
            "--step" => {
                let v = value("--step")?;
                let h: f64 = v
                    .parse()
                    .map_err(|_| format!("--step {v:?} is not a number"))?;
                if !(h > 0.0 && h.is_finite()) {
                    return Err(format!("--step must be > 0, got {v}"));
                }
                opts.step = Some(h);
            }
            "--fmu-logging" => {
                opts.fmu_logging = true;
                opts.echo_fmu_log = true;
            }
            "--quiet" | "-q" => quiet = true,
            s if s.starts_with('-') && s.len() > 1 => {
                return Err(format!("unknown option {s}"));
            }
            _ => {
                if scenario.is_some() {
                    return Err(format!("one scenario file only (got a second: {a})"));
                }
                scenario = Some(PathBuf::from(a));
            }
        }
    }
    let scenario = scenario.ok_or("no scenario file given")?;
    Ok(Some(Cli {
        opts,
        out,
        scenario,
        quiet,
    }))
}

fn main() -> ExitCode {
    let cli = match parse_args() {
        Ok(Some(c)) => c,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("quadsim: {e}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let scenario = match Scenario::from_path(&cli.scenario) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("quadsim: {e}");
            return ExitCode::from(2);
        }
    };
    let run = match master::run(&scenario, &cli.opts) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("quadsim: {e}");
            return ExitCode::from(2);
        }
    };
    let dir = match master::write_outputs(&run, &cli.out) {
        Ok(d) => d,
        Err(e) => {
            eprintln!("quadsim: {e}");
            return ExitCode::from(2);
        }
    };
    let from = master::tracking_from(&run.scenario);
    let tr = run.tracking(from);
    if !cli.quiet {
        println!(
            "quadsim: {} ({}, h = {}): {} of {} steps, {} rows, {:.3} s wall (loop), {}",
            run.scenario.name,
            run.scenario.algorithm.as_str(),
            run.scenario.step,
            run.steps,
            run.steps_planned,
            run.nrows(),
            run.wall_time.as_secs_f64(),
            dir.join("trajectory.csv").display()
        );
        if tr.rows > 0 {
            println!(
                "quadsim: RMSE over t >= {} s: x {:.4} m, y {:.4} m, z {:.4} m",
                from, tr.rmse[0], tr.rmse[1], tr.rmse[2]
            );
        }
    }
    match &run.failure {
        None => ExitCode::SUCCESS,
        Some(f) => {
            eprintln!("quadsim: run ended early: {f}");
            ExitCode::from(1)
        }
    }
}
