//! Native Rust FMI 2.0 co-simulation master of the quadrotor closed loop.
//!
//! Loads `QuadrotorPlant.fmu` and `QuadrotorController.fmu` through the `fmi` crate and runs the
//! loop of `docs/scenario-format.md` (the contract shared with the fmpy master in
//! `scripts/quadsim/`): initialization, Gauss-Seidel (plant first) or Jacobi stepping with
//! `t_k = start_time + k * step`, rows recorded into a preallocated buffer, and
//! `out/<name>/trajectory.csv` + `summary.json` written at the end.
//!
//! ```no_run
//! let scenario = master::Scenario::from_path("scenarios/paper_mission.json")?;
//! let run = master::run(&scenario, &master::Options::default())?;
//! master::write_outputs(&run, std::path::Path::new("out"))?;
//! # Ok::<(), master::Error>(())
//! ```

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::Causality;
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use serde_json::{json, Value};

mod fmu;
mod fmulog;
pub mod g17;
pub mod scenario;

pub use fmu::{Fmu, Kind, Typed, Var};
pub use scenario::{Algorithm, Clock, Reference, Scenario};

/// Plant outputs wired to the controller inputs of the same names. (The same list as
/// `fmu_controller::FROM_PLANT`, written here on purpose: this master binds to the FMUs by
/// their names, as any other master does, and links no model crate.)
pub const WIRED: [&str; 12] = [
    "meas_x",
    "meas_y",
    "meas_z",
    "meas_phi",
    "meas_theta",
    "meas_psi",
    "vx",
    "vy",
    "vz",
    "phi_dot",
    "theta_dot",
    "psi_dot",
];
/// Controller outputs wired to the plant inputs of the same names.
pub const OMEGAS: [&str; 4] = ["omega1", "omega2", "omega3", "omega4"];
/// Controller inputs of an external reference.
pub const REF_INPUTS: [&str; 4] = ["x_ref", "y_ref", "z_ref", "psi_ref"];

/// Errors before the loop runs: bad input, missing or unreadable FMUs.
#[derive(Debug)]
pub enum Error {
    /// The scenario file is malformed.
    Scenario(String),
    /// A parameter does not exist or has the wrong type.
    Parameter(String),
    /// An FMU cannot be loaded or does not have what the loop needs.
    Fmu { path: PathBuf, msg: String },
    /// A file cannot be read or written.
    Io {
        path: PathBuf,
        what: String,
        source: std::io::Error,
    },
}

impl Error {
    /// The message without its kind.
    pub fn message(&self) -> String {
        match self {
            Error::Scenario(m) | Error::Parameter(m) => m.clone(),
            Error::Fmu { path, msg } => format!("{}: {msg}", path.display()),
            Error::Io { path, what, source } => format!("{what} {}: {source}", path.display()),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Scenario(m) => write!(f, "scenario: {m}"),
            Error::Parameter(m) => write!(f, "parameter: {m}"),
            Error::Fmu { .. } | Error::Io { .. } => write!(f, "{}", self.message()),
        }
    }
}

impl std::error::Error for Error {}

/// Where the FMUs and presets are, and command-line overrides of the scenario.
#[derive(Clone, Debug)]
pub struct Options {
    pub plant: PathBuf,
    pub controller: PathBuf,
    /// Folder of the controller presets `<name>.json`.
    pub presets_dir: PathBuf,
    /// Overrides the scenario's algorithm.
    pub algorithm: Option<Algorithm>,
    /// Overrides the scenario's step.
    pub step: Option<f64>,
    /// `loggingOn` of fmi2Instantiate (every category; warnings and errors are delivered anyway).
    pub fmu_logging: bool,
    /// Print the FMUs' messages to stderr as they arrive.
    pub echo_fmu_log: bool,
}

/// The repository root: the working directory when it holds `fmu-controller/presets`,
/// otherwise the workspace this crate was built in.
pub fn repo_root() -> PathBuf {
    if Path::new("fmu-controller/presets").is_dir() {
        PathBuf::from(".")
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }
}

impl Default for Options {
    fn default() -> Self {
        let root = repo_root();
        Options {
            plant: root.join("dist/QuadrotorPlant.fmu"),
            controller: root.join("dist/QuadrotorController.fmu"),
            presets_dir: root.join("fmu-controller/presets"),
            algorithm: None,
            step: None,
            fmu_logging: false,
            echo_fmu_log: false,
        }
    }
}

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

/// Position tracking against the controller's `ref_x ref_y ref_z`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tracking {
    /// Rows in the window.
    pub rows: usize,
    /// RMSE of x, y, z (NaN with no rows).
    pub rmse: [f64; 3],
    /// RMS of the 3-D position error.
    pub rmse_pos: f64,
    /// Max |error| of x, y, z.
    pub max_abs: [f64; 3],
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

    /// Tracking errors over the rows with `time >= t_from`.
    pub fn tracking(&self, t_from: f64) -> Tracking {
        let cols = ["x", "y", "z"].map(|a| {
            (
                self.column_index(&format!("plant.{a}")),
                self.column_index(&format!("controller.ref_{a}")),
            )
        });
        let mut sq = [0.0f64; 3];
        let mut max_abs = [0.0f64; 3];
        let mut rows = 0usize;
        for i in 0..self.nrows() {
            let r = self.row(i);
            if r[0] < t_from - 1e-9 {
                continue;
            }
            rows += 1;
            for (a, &(p, q)) in cols.iter().enumerate() {
                let e = match (p, q) {
                    (Some(p), Some(q)) => r[p] - r[q],
                    _ => f64::NAN,
                };
                sq[a] += e * e;
                max_abs[a] = if e.is_nan() {
                    f64::NAN
                } else {
                    max_abs[a].max(e.abs())
                };
            }
        }
        if rows == 0 {
            return Tracking {
                rows,
                rmse: [f64::NAN; 3],
                rmse_pos: f64::NAN,
                max_abs: [f64::NAN; 3],
            };
        }
        let n = rows as f64;
        Tracking {
            rows,
            rmse: sq.map(|s| (s / n).sqrt()),
            rmse_pos: ((sq[0] + sq[1] + sq[2]) / n).sqrt(),
            max_abs,
        }
    }
}

/// The outputs of one FMU as CSV columns, read with one Get call per type.
struct OutSet {
    real_vrs: Vec<u32>,
    int_vrs: Vec<u32>,
    bool_vrs: Vec<u32>,
    rbuf: Vec<f64>,
    ibuf: Vec<i32>,
    bbuf: Vec<i32>,
    /// Per column in order: (0 real | 1 integer | 2 boolean, index in its buffer).
    cols: Vec<(u8, usize)>,
}

impl OutSet {
    fn new(f: &Fmu, header: &mut Vec<String>) -> OutSet {
        let mut s = OutSet {
            real_vrs: vec![],
            int_vrs: vec![],
            bool_vrs: vec![],
            rbuf: vec![],
            ibuf: vec![],
            bbuf: vec![],
            cols: vec![],
        };
        for v in f.outputs() {
            let col = match v.kind {
                Kind::Real => {
                    s.real_vrs.push(v.vr);
                    (0, s.real_vrs.len() - 1)
                }
                Kind::Integer | Kind::Enumeration(_) => {
                    s.int_vrs.push(v.vr);
                    (1, s.int_vrs.len() - 1)
                }
                Kind::Boolean => {
                    s.bool_vrs.push(v.vr);
                    (2, s.bool_vrs.len() - 1)
                }
                Kind::String => continue, // not a number: no column
            };
            s.cols.push(col);
            header.push(format!("{}.{}", f.role, v.name));
        }
        s.rbuf = vec![0.0; s.real_vrs.len()];
        s.ibuf = vec![0; s.int_vrs.len()];
        s.bbuf = vec![0; s.bool_vrs.len()];
        s
    }

    /// Read every output and append them to `data`.
    fn read_into(
        &mut self,
        inst: &mut InstanceCS,
        data: &mut Vec<f64>,
    ) -> Result<(), (&'static str, &'static str)> {
        if !self.real_vrs.is_empty() {
            if let Some(st) = status(inst.get_real(&self.real_vrs, &mut self.rbuf)) {
                return Err(("fmi2GetReal(all outputs)", st));
            }
        }
        if !self.int_vrs.is_empty() {
            if let Some(st) = status(inst.get_integer(&self.int_vrs, &mut self.ibuf)) {
                return Err(("fmi2GetInteger(all outputs)", st));
            }
        }
        if !self.bool_vrs.is_empty() {
            if let Some(st) = status(inst.get_boolean(&self.bool_vrs, &mut self.bbuf)) {
                return Err(("fmi2GetBoolean(all outputs)", st));
            }
        }
        for &(ty, i) in &self.cols {
            data.push(match ty {
                0 => self.rbuf[i],
                1 => self.ibuf[i] as f64,
                _ => (self.bbuf[i] != 0) as i32 as f64,
            });
        }
        Ok(())
    }
}

/// `None` for fmi2OK, else the status name.
fn status(r: Result<Fmi2Res, Fmi2Error>) -> Option<&'static str> {
    match r {
        Ok(Fmi2Res::OK) => None,
        Ok(Fmi2Res::Warning) => Some("fmi2Warning"),
        Ok(Fmi2Res::Pending) => Some("fmi2Pending"),
        Err(Fmi2Error::Discard) => Some("fmi2Discard"),
        Err(Fmi2Error::Error) => Some("fmi2Error"),
        Err(Fmi2Error::Fatal) => Some("fmi2Fatal"),
        Err(Fmi2Error::TypesPlatformMismatch(_)) => Some("fmi2Error (types platform mismatch)"),
    }
}

/// A failed call, before its log lines are attached.
struct Fail {
    plant: bool,
    call: String,
    time: f64,
    status: &'static str,
}

/// Check one FMI call; the description is built only when it failed.
macro_rules! call {
    ($plant:expr, $time:expr, $res:expr, $($desc:tt)+) => {
        if let Some(st) = status($res) {
            return Err(Fail {
                plant: $plant,
                call: format!($($desc)+),
                time: $time,
                status: st,
            });
        }
    };
}

/// End the run when a value read from an FMU is not finite.
macro_rules! finite {
    ($plant:expr, $time:expr, $buf:expr, $names:expr, $what:expr) => {
        if !$buf.iter().all(|x: &f64| x.is_finite()) {
            let bad: Vec<String> = $names
                .iter()
                .zip($buf.iter())
                .filter(|(_, x)| !x.is_finite())
                .map(|(n, x)| format!("{n} = {x}"))
                .collect();
            return Err(Fail {
                plant: $plant,
                call: format!("{} gave non-finite {}", $what, bad.join(", ")),
                time: $time,
                status: "non-finite value",
            });
        }
    };
}

/// Load a controller preset `{"name": ..., "parameters": {...}}`.
fn load_preset(dir: &Path, name: &str) -> Result<(PathBuf, Vec<(String, Value)>), Error> {
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        return Err(Error::Scenario(format!(
            "controller.preset {name:?} is not a preset name"
        )));
    }
    let path = dir.join(format!("{name}.json"));
    if !path.is_file() {
        let mut known: Vec<String> = std::fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|e| e.ok())
                    .filter_map(|e| {
                        let p = e.path();
                        (p.extension()? == "json")
                            .then(|| p.file_stem().map(|s| s.to_string_lossy().into_owned()))?
                    })
                    .collect()
            })
            .unwrap_or_default();
        known.sort();
        return Err(Error::Scenario(format!(
            "controller.preset {name:?}: no file {} (presets: {})",
            path.display(),
            if known.is_empty() {
                "none found".to_string()
            } else {
                known.join(", ")
            }
        )));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::Io {
        path: path.clone(),
        what: "cannot read the preset".into(),
        source: e,
    })?;
    let bad = |m: String| Error::Scenario(format!("preset {}: {m}", path.display()));
    let v: Value = serde_json::from_str(&text).map_err(|e| bad(format!("invalid JSON: {e}")))?;
    let obj = v
        .as_object()
        .ok_or_else(|| bad("not a JSON object".into()))?;
    for k in obj.keys() {
        if !["name", "description", "parameters"].contains(&k.as_str()) {
            return Err(bad(format!(
                "unknown key {k:?} (known: name, description, parameters)"
            )));
        }
    }
    let params = obj
        .get("parameters")
        .and_then(Value::as_object)
        .ok_or_else(|| bad("needs \"parameters\": {...}".into()))?;
    let list = params.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
    Ok((path, list))
}

static RUNS: AtomicUsize = AtomicUsize::new(0);

/// Everything the loop needs, resolved once.
struct Plan {
    algorithm: Algorithm,
    clock: Clock,
    start: f64,
    /// stopTime of fmi2SetupExperiment: `start_time + duration`.
    stop: f64,
    h: f64,
    n: u64,
    every: u64,
    reference: Reference,
    plant_params: Vec<(u32, Typed)>,
    ctrl_params: Vec<(u32, Typed)>,
    p_wired: [u32; 12],
    c_wired: [u32; 12],
    c_omega: [u32; 4],
    p_omega: [u32; 4],
    c_ref: [u32; 4],
}

/// Run a scenario. Setup problems are `Err`; a non-OK FMI status ends the run and is reported
/// in [`Run::failure`], with the rows recorded until then.
pub fn run(scenario: &Scenario, opts: &Options) -> Result<Run, Error> {
    fmulog::install();
    if opts.echo_fmu_log {
        fmulog::set_echo(true);
    }
    let mut sc = scenario.clone();
    if let Some(a) = opts.algorithm {
        sc.algorithm = a;
    }
    if let Some(h) = opts.step {
        sc.step = h;
    }
    sc.validate()?;

    let t_load = Instant::now();
    let plant = Fmu::load("plant", &opts.plant)?;
    let ctrl = Fmu::load("controller", &opts.controller)?;
    let load_time = t_load.elapsed();

    // parameters, typed by name (preset first, then the scenario's)
    let driven = |role: &str, name: &str, origin: &str| -> Result<(), Error> {
        let wired = match role {
            "plant" => OMEGAS.contains(&name),
            _ => WIRED.contains(&name) || REF_INPUTS.contains(&name),
        };
        if wired {
            return Err(Error::Parameter(format!(
                "{origin}: {name:?} is an input the master drives every step (it cannot take a start value)"
            )));
        }
        if role == "controller" && name == "reference" {
            return Err(Error::Parameter(format!(
                "{origin}: the controller's reference is chosen by the scenario's \"reference\" key \
                 ({{\"kind\": \"paper_helix\" | \"hover\" | \"figure_eight\" | \"table\"}}), not as a parameter"
            )));
        }
        Ok(())
    };
    let mut plant_params = Vec::new();
    for (name, v) in &sc.plant_parameters {
        plant_params.push(plant.typed(name, v, "plant.parameters")?);
        driven("plant", name, "plant.parameters")?;
    }
    let mut ctrl_params = Vec::new();
    if let Some(preset) = &sc.controller_preset {
        let (path, list) = load_preset(&opts.presets_dir, preset)?;
        let origin = format!("preset {}", path.display());
        for (name, v) in &list {
            ctrl_params.push(ctrl.typed(name, v, &origin)?);
            driven("controller", name, &origin)?;
        }
    }
    let reference_var = ctrl.var("reference").ok_or_else(|| Error::Fmu {
        path: ctrl.path.clone(),
        msg: "the controller has no parameter \"reference\"".into(),
    })?;
    let ref_vr = reference_var.vr;
    let want_ref = sc.reference.enum_value();
    for (name, v) in &sc.controller_parameters {
        ctrl_params.push(ctrl.typed(name, v, "controller.parameters")?);
        driven("controller", name, "controller.parameters")?;
    }
    // the reference kind decides the controller's `reference` enumeration
    ctrl_params.push((ref_vr, Typed::Integer(want_ref)));

    let mut p_wired = [0; 12];
    let mut c_wired = [0; 12];
    for (i, n) in WIRED.iter().enumerate() {
        p_wired[i] = plant.wired_real(n, Causality::Output)?;
        c_wired[i] = ctrl.wired_real(n, Causality::Input)?;
    }
    let mut c_omega = [0; 4];
    let mut p_omega = [0; 4];
    for (i, n) in OMEGAS.iter().enumerate() {
        c_omega[i] = ctrl.wired_real(n, Causality::Output)?;
        p_omega[i] = plant.wired_real(n, Causality::Input)?;
    }
    let mut c_ref = [0; 4];
    if sc.reference.is_external() {
        for (i, n) in REF_INPUTS.iter().enumerate() {
            c_ref[i] = ctrl.wired_real(n, Causality::Input)?;
        }
    }

    let mut header = vec!["time".to_string()];
    let mut p_out = OutSet::new(&plant, &mut header);
    let mut c_out = OutSet::new(&ctrl, &mut header);
    let ncols = header.len();

    let plan = Plan {
        algorithm: sc.algorithm,
        clock: sc.clock,
        start: sc.start_time,
        stop: sc.start_time + sc.duration,
        h: sc.step,
        n: sc.num_steps(),
        every: sc.output_every(),
        reference: sc.reference.clone(),
        plant_params,
        ctrl_params,
        p_wired,
        c_wired,
        c_omega,
        p_omega,
        c_ref,
    };
    let rows = 1 + plan.n / plan.every;
    let mut data: Vec<f64> = Vec::with_capacity(rows as usize * ncols);

    let id = RUNS.fetch_add(1, Ordering::Relaxed);
    let suffix = if id == 0 {
        String::new()
    } else {
        format!("-{}", id + 1)
    };
    let p_name = format!("plant{suffix}");
    let c_name = format!("controller{suffix}");

    let t_run = Instant::now();
    let mut steps = 0u64;
    let mut failure = None;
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

    let result = simulate(
        &plan, &mut p, &mut c, &mut p_out, &mut c_out, &mut data, &mut steps, &header,
    );
    match result {
        Ok(()) => {
            let t_end = plan.start + plan.n as f64 * plan.h;
            for (is_plant, inst) in [(true, &mut p), (false, &mut c)] {
                if let Some(st) = status(Common::terminate(inst)) {
                    if failure.is_none() {
                        failure = Some(Fail {
                            plant: is_plant,
                            call: "fmi2Terminate()".into(),
                            time: t_end,
                            status: st,
                        });
                    }
                }
            }
        }
        Err(f) => failure = Some(f),
    }
    let wall_time = t_run.elapsed();
    drop(p);
    drop(c);
    let failure = failure.map(|f| Failure {
        fmu: if f.plant { "plant" } else { "controller" }.into(),
        call: f.call,
        time: f.time,
        status: f.status.into(),
        log: fmulog::take(if f.plant { &p_name } else { &c_name }),
    });
    let _ = fmulog::take(&p_name);
    let _ = fmulog::take(&c_name);

    Ok(Run {
        scenario: sc,
        plant_path: plant.path.clone(),
        controller_path: ctrl.path.clone(),
        header,
        data,
        steps,
        steps_planned: plan.n,
        failure,
        load_time,
        wall_time,
    })
}

/// Initialization and the stepping loop. No allocation and no formatting unless a call fails.
#[allow(clippy::too_many_arguments)] // the loop's state, borrowed separately
fn simulate(
    plan: &Plan,
    p: &mut InstanceCS,
    c: &mut InstanceCS,
    p_out: &mut OutSet,
    c_out: &mut OutSet,
    data: &mut Vec<f64>,
    steps: &mut u64,
    header: &[String],
) -> Result<(), Fail> {
    const P: bool = true;
    const C: bool = false;
    let (start, h) = (plan.start, plan.h);
    let ext = plan.reference.is_external();
    let mut wired = [0.0f64; 12];
    let mut om = [0.0f64; 4];

    macro_rules! record {
        ($t:expr) => {{
            let t = $t;
            let row_start = data.len();
            data.push(t);
            if let Err((what, st)) = p_out.read_into(p, data) {
                return Err(Fail {
                    plant: P,
                    call: what.into(),
                    time: t,
                    status: st,
                });
            }
            if let Err((what, st)) = c_out.read_into(c, data) {
                return Err(Fail {
                    plant: C,
                    call: what.into(),
                    time: t,
                    status: st,
                });
            }
            let row = &data[row_start..];
            if !row.iter().all(|x| x.is_finite()) {
                let first = row.iter().position(|x| !x.is_finite()).unwrap_or(0);
                let bad: Vec<&str> = header
                    .iter()
                    .zip(row)
                    .filter(|(_, x)| !x.is_finite())
                    .map(|(n, _)| n.as_str())
                    .take(8)
                    .collect();
                return Err(Fail {
                    plant: header[first].starts_with("plant."),
                    call: format!(
                        "fmi2GetReal(all outputs) gave non-finite {}",
                        bad.join(", ")
                    ),
                    time: t,
                    status: "non-finite value",
                });
            }
        }};
    }
    // 1. setup
    let stop_exp = plan.stop;
    call!(P, start, Common::setup_experiment(p, None, start, Some(stop_exp)),
        "fmi2SetupExperiment(toleranceDefined = false, startTime = {start}, stopTimeDefined = true, stopTime = {stop_exp})");
    call!(C, start, Common::setup_experiment(c, None, start, Some(stop_exp)),
        "fmi2SetupExperiment(toleranceDefined = false, startTime = {start}, stopTimeDefined = true, stopTime = {stop_exp})");
    // 2. parameters
    for &(vr, v) in &plan.plant_params {
        call!(
            P,
            start,
            fmu::set_typed(p, vr, v),
            "fmi2Set (vr = {vr}, value = {v:?})"
        );
    }
    for &(vr, v) in &plan.ctrl_params {
        call!(
            C,
            start,
            fmu::set_typed(c, vr, v),
            "fmi2Set (vr = {vr}, value = {v:?})"
        );
    }
    // 3.
    call!(
        P,
        start,
        Common::enter_initialization_mode(p),
        "fmi2EnterInitializationMode()"
    );
    call!(
        C,
        start,
        Common::enter_initialization_mode(c),
        "fmi2EnterInitializationMode()"
    );
    // 4.
    call!(
        P,
        start,
        p.get_real(&plan.p_wired, &mut wired),
        "fmi2GetReal(meas_* and rates, in initialization mode)"
    );
    finite!(P, start, wired, WIRED, "fmi2GetReal(meas_* and rates)");
    call!(
        C,
        start,
        c.set_real(&plan.c_wired, &wired),
        "fmi2SetReal(meas_* and rates = {wired:?}, in initialization mode)"
    );
    if ext {
        let r = plan.reference.eval(start);
        call!(
            C,
            start,
            c.set_real(&plan.c_ref, &r),
            "fmi2SetReal(x_ref y_ref z_ref psi_ref = {r:?})"
        );
    }
    // 5.
    call!(
        P,
        start,
        Common::exit_initialization_mode(p),
        "fmi2ExitInitializationMode()"
    );
    call!(
        C,
        start,
        Common::exit_initialization_mode(c),
        "fmi2ExitInitializationMode()"
    );
    // 6.
    call!(
        C,
        start,
        c.get_real(&plan.c_omega, &mut om),
        "fmi2GetReal(omega1..4)"
    );
    finite!(C, start, om, OMEGAS, "fmi2GetReal(omega1..4)");
    call!(
        P,
        start,
        p.set_real(&plan.p_omega, &om),
        "fmi2SetReal(omega1..4 = {om:?})"
    );
    // 7.
    record!(start);

    for k in 0..plan.n {
        let t = plan.clock.point(start, h, k);
        let t1 = plan.clock.point(start, h, k + 1);
        let h = plan.clock.step(start, h, k);
        match plan.algorithm {
            Algorithm::GaussSeidel => {
                call!(P, t, p.do_step(t, h, true),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                call!(
                    P,
                    t1,
                    p.get_real(&plan.p_wired, &mut wired),
                    "fmi2GetReal(meas_* and rates)"
                );
                finite!(P, t1, wired, WIRED, "fmi2GetReal(meas_* and rates)");
                call!(
                    C,
                    t1,
                    c.set_real(&plan.c_wired, &wired),
                    "fmi2SetReal(meas_* and rates = {wired:?})"
                );
                if ext {
                    let r = plan.reference.eval(t1);
                    call!(
                        C,
                        t1,
                        c.set_real(&plan.c_ref, &r),
                        "fmi2SetReal(x_ref y_ref z_ref psi_ref = {r:?})"
                    );
                }
                call!(C, t, c.do_step(t, h, true),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                call!(
                    C,
                    t1,
                    c.get_real(&plan.c_omega, &mut om),
                    "fmi2GetReal(omega1..4)"
                );
                finite!(C, t1, om, OMEGAS, "fmi2GetReal(omega1..4)");
                call!(
                    P,
                    t1,
                    p.set_real(&plan.p_omega, &om),
                    "fmi2SetReal(omega1..4 = {om:?})"
                );
            }
            Algorithm::Jacobi => {
                call!(
                    P,
                    t,
                    p.get_real(&plan.p_wired, &mut wired),
                    "fmi2GetReal(meas_* and rates)"
                );
                finite!(P, t, wired, WIRED, "fmi2GetReal(meas_* and rates)");
                call!(
                    C,
                    t,
                    c.get_real(&plan.c_omega, &mut om),
                    "fmi2GetReal(omega1..4)"
                );
                finite!(C, t, om, OMEGAS, "fmi2GetReal(omega1..4)");
                call!(
                    C,
                    t,
                    c.set_real(&plan.c_wired, &wired),
                    "fmi2SetReal(meas_* and rates = {wired:?})"
                );
                call!(
                    P,
                    t,
                    p.set_real(&plan.p_omega, &om),
                    "fmi2SetReal(omega1..4 = {om:?})"
                );
                if ext {
                    let r = plan.reference.eval(t);
                    call!(
                        C,
                        t,
                        c.set_real(&plan.c_ref, &r),
                        "fmi2SetReal(x_ref y_ref z_ref psi_ref = {r:?})"
                    );
                }
                call!(P, t, p.do_step(t, h, true),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
                call!(C, t, c.do_step(t, h, true),
                    "fmi2DoStep(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = true)");
            }
        }
        *steps = k + 1;
        if (k + 1) % plan.every == 0 {
            record!(t1);
        }
    }
    Ok(())
}

/// Write `<out>/<name>/trajectory.csv` and `summary.json`; returns the folder.
pub fn write_outputs(run: &Run, out: &Path) -> Result<PathBuf, Error> {
    let dir = out.join(&run.scenario.name);
    let io = |path: &Path, what: &str, e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        what: what.into(),
        source: e,
    };
    std::fs::create_dir_all(&dir).map_err(|e| io(&dir, "cannot create", e))?;
    let t0 = Instant::now();
    let csv = dir.join("trajectory.csv");
    write_csv(run, &csv).map_err(|e| io(&csv, "cannot write", e))?;
    let write_time = t0.elapsed();
    let summary = dir.join("summary.json");
    let text = serde_json::to_string_pretty(&summary_json(run, write_time))
        .unwrap_or_else(|_| "{}".into());
    std::fs::write(&summary, text + "\n").map_err(|e| io(&summary, "cannot write", e))?;
    Ok(dir)
}

/// The CSV text: header, then `%.17g` numbers.
pub fn write_csv(run: &Run, path: &Path) -> std::io::Result<()> {
    use std::io::Write;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    writeln!(w, "{}", run.header.join(","))?;
    let mut line = String::with_capacity(32 * run.ncols().max(1));
    let mut scratch = String::with_capacity(32);
    for i in 0..run.nrows() {
        line.clear();
        for (j, &v) in run.row(i).iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            g17::push_g17(&mut line, v, &mut scratch);
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
    }
    w.flush()
}

/// Settling time left out of the tracking figures of summary.json.
pub const TRACKING_FROM: f64 = 10.0;

/// Start of the tracking window: `start_time + 10 s`, or the whole flight when it is shorter
/// (as the fmpy master's metrics).
pub fn tracking_from(sc: &Scenario) -> f64 {
    if sc.duration > TRACKING_FROM {
        sc.start_time + TRACKING_FROM
    } else {
        sc.start_time
    }
}

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// The content of summary.json.
pub fn summary_json(run: &Run, write_time: Duration) -> Value {
    let sc = &run.scenario;
    let from = tracking_from(sc);
    let tr = run.tracking(from);
    json!({
        "name": sc.name,
        "status": if run.ok() { "ok" } else { "failed" },
        "failure": run.failure.as_ref().map(|f| json!({
            "fmu": f.fmu,
            "call": f.call,
            "time": f.time,
            "status": f.status,
            "log": f.log,
        })),
        "algorithm": sc.algorithm.as_str(),
        "start_time": sc.start_time,
        "duration": sc.duration,
        "step": sc.step,
        "output_every": sc.output_every(),
        "steps": run.steps,
        "steps_planned": run.steps_planned,
        "rows": run.nrows(),
        "columns": run.ncols(),
        "reference": match &sc.reference {
            Reference::PaperHelix => "paper_helix",
            Reference::Hover => "hover",
            Reference::FigureEight { .. } => "figure_eight",
            Reference::Table { .. } => "table",
        },
        "tracking": {
            "from_time": from,
            "rows": tr.rows,
            "rmse": {"x": num(tr.rmse[0]), "y": num(tr.rmse[1]), "z": num(tr.rmse[2]), "pos": num(tr.rmse_pos)},
            "max_abs_error": {"x": num(tr.max_abs[0]), "y": num(tr.max_abs[1]), "z": num(tr.max_abs[2])},
        },
        "wall_time_s": run.wall_time.as_secs_f64(),
        "load_time_s": run.load_time.as_secs_f64(),
        "write_time_s": write_time.as_secs_f64(),
        "plant": run.plant_path.display().to_string(),
        "controller": run.controller_path.display().to_string(),
        "master": "rust (fmi crate 0.8.0)",
    })
}
