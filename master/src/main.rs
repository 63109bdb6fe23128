//! `quadsim`: run a scenario with the native Rust master.

use std::path::PathBuf;
use std::process::ExitCode;

use master::{Algorithm, Options, Scenario};

const USAGE: &str = "\
usage: quadsim [--fmu NAME=FMU]... [--plant FMU] [--controller FMU] [--fmi-version 2.0|3.0]
               [--presets DIR] [--out DIR] [--algorithm gauss-seidel|jacobi] [--step H]
               [--fmu-logging] [--quiet] SCENARIO.json...

Runs the closed loop of docs/scenario-format.md for each scenario, on the scenario's system
(docs/system-format.md; default systems/quadrotor.json: the plant and the controller), and
writes OUT/<name>/trajectory.csv and OUT/<name>/summary.json (with the verdict: tracked or
failed, against the scenario's \"limits\").
--fmu NAME=FMU flies the file FMU as the system's component NAME (repeatable); --plant FMU and
--controller FMU are --fmu plant=FMU and --fmu controller=FMU.
Defaults: the system's own files, else the repository's dist/<model>.fmu (dist/fmi3/<model>.fmu
with --fmi-version 3.0 or the scenario's \"fmi_version\": \"3.0\"; a given FMU flies in its own
FMI version), and fmu-controller/presets; --out: out/ of the working folder. A
relative SCENARIO.json is looked up in the working folder, then in the repository. A run that
ended early is written to OUT/<name>.failed/ and leaves OUT/<name>/ alone. Exit code 0: every
flight tracked; 1: a flight ended early (an FMU returned a non-OK status or a value was not
finite; the rows until then are written); 2: bad input (nothing flown; a broken FMU, a start
value the FMUs refuse, two files of one name); 3: every flight completed, one failed its
limits.";

struct Cli {
    opts: Options,
    out: PathBuf,
    scenarios: Vec<PathBuf>,
    quiet: bool,
}

fn parse_args() -> Result<Option<Cli>, String> {
    let mut opts = Options::default();
    let mut out = PathBuf::from("out"); // the working folder's
    let mut scenarios = vec![];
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
            "--plant" => opts.fmus.push(("plant".into(), value("--plant")?.into())),
            "--controller" => opts
                .fmus
                .push(("controller".into(), value("--controller")?.into())),
            "--fmu" => {
                let v = value("--fmu")?;
                match v.split_once('=') {
                    Some((name, file)) if !name.is_empty() && !file.is_empty() => {
                        opts.fmus.push((name.into(), file.into()))
                    }
                    _ => return Err(format!("--fmu needs NAME=FILE, got {v:?}")),
                }
            }
            "--fmi-version" => {
                opts.fmi_version = Some(match value("--fmi-version")?.as_str() {
                    "2.0" | "2" => 2,
                    "3.0" | "3" => 3,
                    v => return Err(format!("--fmi-version must be 2.0 or 3.0, got {v:?}")),
                })
            }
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
            _ => scenarios.push(PathBuf::from(a)),
        }
    }
    if scenarios.is_empty() {
        return Err("no scenario file given".into());
    }
    Ok(Some(Cli {
        opts,
        out,
        scenarios,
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
            eprintln!("quadsim: error: {e}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    // every file checked before the first flight (docs/scenario-format.md "Exit codes"); a
    // relative path: the working folder's, then the repository's
    let mut cli = cli;
    for path in cli.scenarios.iter_mut() {
        let in_repo = master::repo_root().join(&*path);
        if !path.is_file() && path.is_relative() && in_repo.is_file() {
            *path = in_repo;
        }
    }
    let mut scenarios = vec![];
    for path in &cli.scenarios {
        match Scenario::from_path(path) {
            Ok(s) => scenarios.push(s),
            Err(e) => {
                eprintln!("quadsim: error: {e}");
                return ExitCode::from(2);
            }
        }
    }
    // two flights of one name would write the same folder
    for (i, s) in scenarios.iter().enumerate() {
        if let Some(j) = scenarios[..i].iter().position(|t| t.name == s.name) {
            eprintln!(
                "quadsim: error: {} and {} both name their flight {:?}: their results would go \
                 to the same folder ({}); give one of them another \"name\"",
                cli.scenarios[j].display(),
                cli.scenarios[i].display(),
                s.name,
                cli.out.join(&s.name).display()
            );
            return ExitCode::from(2);
        }
    }
    // what the FMUs refuse at initialization (a start value out of range) is bad input too
    for (path, scenario) in cli.scenarios.iter().zip(&scenarios) {
        let why = match master::initialization_failure(scenario, &cli.opts) {
            Ok(None) => continue,
            Ok(Some(f)) => format!("the FMUs refuse it at initialization: {f}"),
            Err(e) => e.to_string(),
        };
        eprintln!("quadsim: error: {}: {why}", path.display());
        return ExitCode::from(2);
    }
    let (mut ended_early, mut failed) = (false, false);
    for scenario in &scenarios {
        match fly(scenario, &cli) {
            Ok(run) => {
                ended_early |= !run.ok();
                failed |= !run.verdict().tracked();
            }
            Err(e) => {
                eprintln!("quadsim: error: {e}");
                return ExitCode::from(2);
            }
        }
    }
    ExitCode::from(if ended_early {
        1
    } else if failed {
        3
    } else {
        0
    })
}

/// Fly one scenario, write its outputs, print its lines (the verdict and a failure always).
fn fly(scenario: &Scenario, cli: &Cli) -> Result<master::Run, master::Error> {
    let run = master::run(scenario, &cli.opts)?;
    let dir = master::write_outputs(&run, &cli.out)?;
    let from = master::tracking_from(&run.scenario);
    let tr = run.tracking(from);
    let verdict = master::verdict_line(&run);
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
        if tr.rows > 0 && tr.rmse.iter().all(|e| e.is_finite()) {
            println!(
                "quadsim: RMSE over t >= {} s: x {:.4} m, y {:.4} m, z {:.4} m",
                from, tr.rmse[0], tr.rmse[1], tr.rmse[2]
            );
        }
        let each: Vec<String> = run
            .names
            .iter()
            .zip(&run.warnings)
            .map(|(n, w)| format!("{n} {w}"))
            .collect();
        println!(
            "quadsim: FMU warnings: {} ({})",
            run.warnings.iter().sum::<usize>(),
            each.join(", ")
        );
        for ((n, st), itf) in run.names.iter().zip(&run.me_stats).zip(&run.interfaces) {
            if let (Some(st), master::Interface::ModelExchange { tolerance }) = (st, itf) {
                println!(
                    "quadsim: {n} as Model Exchange (tolerance {tolerance:e}): {} solver steps \
                     ({} rejected), {} derivative evaluations, events: {} input, {} time, {} \
                     state, {} step",
                    st.steps,
                    st.rejected,
                    st.evaluations,
                    st.input_events,
                    st.time_events,
                    st.state_events,
                    st.step_events
                );
            }
        }
        println!("quadsim: {}: verdict: {verdict}", run.scenario.name);
    } else if !run.verdict().tracked() {
        eprintln!("quadsim: {}: verdict: {verdict}", run.scenario.name);
    }
    if let Some(f) = &run.failure {
        eprintln!("quadsim: {}: run ended early: {f}", run.scenario.name);
    }
    Ok(run)
}
