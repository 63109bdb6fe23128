//! Stepping: instantiate both FMUs through the `fmi` crate and run the shared loop of the
//! `cosim` crate (docs/scenario-format.md "The loop") with the [`Recorder`] of the output
//! rows; a non-OK status ends the run as a [`Failure`] with the FMU's log lines.

use std::fmt;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use crate::output::{OutSet, Recorder};
use crate::plan::Plan;
use crate::{fmulog, Error, Fmu, Options, Scenario};

/// A non-OK status that ended the run.
#[derive(Clone, Debug)]
pub struct Failure {
    /// "plant" or "controller".
    pub fmu: String,
    /// The FMI call with its arguments.
    pub call: String,
    /// Simulation time of the call (the communication point for fmi2DoStep).
    pub time: f64,
    /// "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal" or "fmi2Pending".
    pub status: String,
    /// The FMU's log lines (last ones, of that instance).
    pub log: Vec<String>,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} {} returned {} at t = {}",
            self.fmu, self.call, self.status, self.time
        )?;
        for l in &self.log {
            write!(f, "\n  {} log: {l}", self.fmu)?;
        }
        Ok(())
    }
}

/// The result of a run (complete or ended by a non-OK status).
#[derive(Clone, Debug)]
pub struct Run {
    /// The scenario as run (command-line overrides applied).
    pub scenario: Scenario,
    pub plant_path: PathBuf,
    pub controller_path: PathBuf,
    /// `time`, `plant.<output>`..., `controller.<output>`...
    pub header: Vec<String>,
    /// Rows, row-major, `header.len()` values each.
    pub data: Vec<f64>,
    /// Steps completed.
    pub steps: u64,
    /// Steps the scenario asks for.
    pub steps_planned: u64,
    pub failure: Option<Failure>,
    /// `fmi2Warning` messages of the plant and of the controller during the run.
    pub warnings: [usize; 2],
    /// Unzipping and parsing both FMUs.
    pub load_time: Duration,
    /// Instantiation, initialization and the stepping loop.
    pub wall_time: Duration,
}

impl Run {
    pub fn ok(&self) -> bool {
        self.failure.is_none()
    }

    pub fn ncols(&self) -> usize {
        self.header.len()
    }

    pub fn nrows(&self) -> usize {
        self.data.len() / self.ncols().max(1)
    }

    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.ncols();
        &self.data[i * n..(i + 1) * n]
    }

    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The values of a column (e.g. "plant.z").
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some((0..self.nrows()).map(|i| self.row(i)[j]).collect())
    }
}

/// Instances of this process so far: the second run's instances are "plant-2",
/// "controller-2", ... so that their log lines stay apart.
static RUNS: AtomicUsize = AtomicUsize::new(0);

/// Run a scenario. Setup problems are `Err`; a non-OK FMI status ends the run and is reported
/// in [`Run::failure`], with the rows recorded until then.
pub fn run(scenario: &Scenario, opts: &Options) -> Result<Run, Error> {
    fmulog::install();
    if opts.echo_fmu_log {
        fmulog::set_echo(true);
    }
    let sc = Plan::scenario(scenario, opts)?;

    let t_load = Instant::now();
    let plant = Fmu::load("plant", &opts.plant)?;
    let ctrl = Fmu::load("controller", &opts.controller)?;
    let load_time = t_load.elapsed();

    let plan = Plan::new(sc, opts, &plant, &ctrl)?;
    let setup = plan.setup();

    let mut header = vec!["time".to_string()];
    let p_out = OutSet::new(&plant, &mut header);
    let c_out = OutSet::new(&ctrl, &mut header);
    let ncols = header.len();
    let every = plan.sc.output_every();
    let rows = 1 + setup.steps / every;
    let mut rec = Recorder {
        plant: p_out,
        controller: c_out,
        data: Vec::with_capacity(rows as usize * ncols),
        header: &header,
        every,
    };

    let id = RUNS.fetch_add(1, Ordering::Relaxed);
    let suffix = if id == 0 {
        String::new()
    } else {
        format!("-{}", id + 1)
    };
    let p_name = format!("plant{suffix}");
    let c_name = format!("controller{suffix}");

    let t_run = Instant::now();
    let inst_err = |f: &Fmu| Error::Fmu {
        path: f.path.clone(),
        msg: format!(
            "fmi2Instantiate failed (returned NULL){}",
            fmulog::take(if f.role == "plant" { &p_name } else { &c_name })
                .iter()
                .map(|l| format!("\n  log: {l}"))
                .collect::<String>()
        ),
    };
    let mut p = plant
        .import
        .instantiate_cs(&p_name, false, opts.fmu_logging)
        .map_err(|_| inst_err(&plant))?;
    let mut c = ctrl
        .import
        .instantiate_cs(&c_name, false, opts.fmu_logging)
        .map_err(|_| inst_err(&ctrl))?;

    let reference = &plan.sc.reference;
    let external = |t: f64| reference.eval(t);
    let outcome = cosim::run(
        &setup,
        &mut p,
        &mut c,
        reference.is_external().then_some(&external),
        &mut rec,
    );
    let wall_time = t_run.elapsed();
    drop(p);
    drop(c);
    let failure = outcome.failure.map(|f| Failure {
        fmu: f.side.as_str().into(),
        call: f.call,
        time: f.time,
        status: f.status.into(),
        log: fmulog::take(match f.side {
            cosim::Side::Plant => &p_name,
            cosim::Side::Controller => &c_name,
        }),
    });
    let _ = fmulog::take(&p_name);
    let _ = fmulog::take(&c_name);
    let warnings = [
        fmulog::take_warnings(&p_name),
        fmulog::take_warnings(&c_name),
    ];
    let data = rec.data;

    Ok(Run {
        steps_planned: setup.steps,
        scenario: plan.sc,
        plant_path: plant.path.clone(),
        controller_path: ctrl.path.clone(),
        header,
        data,
        steps: outcome.steps,
        failure,
        warnings,
        load_time,
        wall_time,
    })
}
