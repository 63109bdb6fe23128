//! Output: the rows recorded during the loop (every output of both FMUs, one Get call per
//! type, checked finite), `trajectory.csv` (`%.17g` numbers, [`crate::g17`]) and
//! `summary.json`.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cosim::{
    fmi3_status, fmi_status, Call, Failure, Flow, Fmi3Me, Fmi3Slave, Observer, Slave, Status,
};
use fmi::fmi2::instance::{Common, InstanceCS, InstanceME};
use fmi::fmi3::GetSet;
use serde_json::{json, Value};

use crate::stepping::Inst;
use crate::{g17, Error, Kind, Reference, Run, Var};

/// The Get calls that record outputs, for an instance of either FMI version: Real / Float64,
/// Integer / Int32, Enumeration (fmi2GetInteger / fmi3GetInt64) and Boolean (fmi2Boolean /
/// fmi3Boolean buffers: each version fills its own).
pub(crate) trait ReadOutputs {
    fn read_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> cosim::Status;
    fn read_ints(&mut self, vrs: &[u32], out: &mut [i32]) -> cosim::Status;
    fn read_enums(&mut self, vrs: &[u32], v2: &mut [i32], v3: &mut [i64]) -> cosim::Status;
    fn read_bools(&mut self, vrs: &[u32], v2: &mut [i32], v3: &mut [bool]) -> cosim::Status;
}

/// [`ReadOutputs`] for the FMI 2.0 instances (co-simulation and model exchange: both `Common`).
macro_rules! read_outputs_fmi2 {
    ($($t:ty),*) => {$(
        impl ReadOutputs for $t {
            fn read_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> cosim::Status {
                fmi_status(Common::get_real(self, vrs, out))
            }
            fn read_ints(&mut self, vrs: &[u32], out: &mut [i32]) -> cosim::Status {
                fmi_status(self.get_integer(vrs, out))
            }
            fn read_enums(&mut self, vrs: &[u32], v2: &mut [i32], _: &mut [i64]) -> cosim::Status {
                fmi_status(self.get_integer(vrs, v2))
            }
            fn read_bools(&mut self, vrs: &[u32], v2: &mut [i32], _: &mut [bool]) -> cosim::Status {
                fmi_status(self.get_boolean(vrs, v2))
            }
        }
    )*};
}

/// [`ReadOutputs`] for the FMI 3.0 instances (each noted as the caller for the log).
macro_rules! read_outputs_fmi3 {
    ($($t:ty),*) => {$(
        impl ReadOutputs for $t {
            fn read_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> cosim::Status {
                fmi3_status(self.calling().get_float64(vrs, out))
            }
            fn read_ints(&mut self, vrs: &[u32], out: &mut [i32]) -> cosim::Status {
                fmi3_status(self.calling().get_int32(vrs, out))
            }
            fn read_enums(&mut self, vrs: &[u32], _: &mut [i32], v3: &mut [i64]) -> cosim::Status {
                fmi3_status(self.calling().get_int64(vrs, v3))
            }
            fn read_bools(&mut self, vrs: &[u32], _: &mut [i32], v3: &mut [bool]) -> cosim::Status {
                fmi3_status(self.calling().get_boolean(vrs, v3))
            }
        }
    )*};
}

read_outputs_fmi2!(InstanceCS, InstanceME);
read_outputs_fmi3!(Fmi3Slave, Fmi3Me);

impl Inst {
    /// The instance whatever its version and interface, to read outputs from.
    fn reader(&mut self) -> &mut dyn ReadOutputs {
        match self {
            Inst::V2(i) => i,
            Inst::V3(i) => i,
            Inst::Me2(m) => &mut m.inst,
            Inst::Me3(m) => &mut m.inst,
        }
    }
}

impl ReadOutputs for Inst {
    fn read_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> cosim::Status {
        self.reader().read_reals(vrs, out)
    }
    fn read_ints(&mut self, vrs: &[u32], out: &mut [i32]) -> cosim::Status {
        self.reader().read_ints(vrs, out)
    }
    fn read_enums(&mut self, vrs: &[u32], v2: &mut [i32], v3: &mut [i64]) -> cosim::Status {
        self.reader().read_enums(vrs, v2, v3)
    }
    fn read_bools(&mut self, vrs: &[u32], v2: &mut [i32], v3: &mut [bool]) -> cosim::Status {
        self.reader().read_bools(vrs, v2, v3)
    }
}

/// The outputs of one FMU as CSV columns, read with one Get call per type.
pub(crate) struct OutSet {
    real_vrs: Vec<u32>,
    int_vrs: Vec<u32>,
    enum_vrs: Vec<u32>,
    bool_vrs: Vec<u32>,
    rbuf: Vec<f64>,
    ibuf: Vec<i32>,
    ebuf2: Vec<i32>,
    ebuf3: Vec<i64>,
    bbuf2: Vec<i32>,
    bbuf3: Vec<bool>,
    /// Per column in order: (0 real | 1 integer | 2 boolean | 3 enumeration, index in its
    /// buffer).
    cols: Vec<(u8, usize)>,
    /// How many of the first columns are the reals in the order of their buffer (`cols[k] ==
    /// (0, k)`): copied as one slice.
    real_lead: usize,
}

impl OutSet {
    /// Columns `<role>.<name>` of `vars` (outputs of the FMU `role`), appended to `header`.
    pub fn new<'v>(
        role: &str,
        vars: impl IntoIterator<Item = &'v Var>,
        header: &mut Vec<String>,
    ) -> OutSet {
        let mut s = OutSet {
            real_vrs: vec![],
            int_vrs: vec![],
            enum_vrs: vec![],
            bool_vrs: vec![],
            rbuf: vec![],
            ibuf: vec![],
            ebuf2: vec![],
            ebuf3: vec![],
            bbuf2: vec![],
            bbuf3: vec![],
            cols: vec![],
            real_lead: 0,
        };
        for v in vars {
            let col = match v.kind {
                Kind::Real => {
                    s.real_vrs.push(v.vr);
                    (0, s.real_vrs.len() - 1)
                }
                Kind::Integer => {
                    s.int_vrs.push(v.vr);
                    (1, s.int_vrs.len() - 1)
                }
                Kind::Enumeration(_) => {
                    s.enum_vrs.push(v.vr);
                    (3, s.enum_vrs.len() - 1)
                }
                Kind::Boolean => {
                    s.bool_vrs.push(v.vr);
                    (2, s.bool_vrs.len() - 1)
                }
                Kind::String => continue, // not a number: no column
            };
            s.cols.push(col);
            header.push(format!("{role}.{}", v.name));
        }
        s.rbuf = vec![0.0; s.real_vrs.len()];
        s.ibuf = vec![0; s.int_vrs.len()];
        s.ebuf2 = vec![0; s.enum_vrs.len()];
        s.ebuf3 = vec![0; s.enum_vrs.len()];
        s.bbuf2 = vec![0; s.bool_vrs.len()];
        s.bbuf3 = vec![false; s.bool_vrs.len()];
        s.real_lead = s
            .cols
            .iter()
            .enumerate()
            .take_while(|&(k, &c)| c == (0, k))
            .count();
        s
    }

    /// Read every output and append them to `data`; a failed call: its status, the call
    /// and its arguments.
    fn read_into<S: ReadOutputs + Slave>(
        &mut self,
        inst: &mut S,
        data: &mut Vec<f64>,
    ) -> Result<(), (Status, Call, &'static str)> {
        let fmi3 = inst.fmi3();
        let failed = |st: Status, call: Call, args: &'static str| match st {
            Status::Ok => Ok(()),
            st => Err((st, call, args)),
        };
        if !self.real_vrs.is_empty() {
            failed(
                inst.read_reals(&self.real_vrs, &mut self.rbuf),
                Call::GetReal,
                "(all outputs)",
            )?;
        }
        if !self.int_vrs.is_empty() {
            failed(
                inst.read_ints(&self.int_vrs, &mut self.ibuf),
                Call::GetInteger,
                "(all outputs)",
            )?;
        }
        if !self.enum_vrs.is_empty() {
            let args = if fmi3 {
                "(all outputs)"
            } else {
                "(all enumeration outputs)"
            };
            failed(
                inst.read_enums(&self.enum_vrs, &mut self.ebuf2, &mut self.ebuf3),
                Call::GetEnumeration,
                args,
            )?;
        }
        if !self.bool_vrs.is_empty() {
            failed(
                inst.read_bools(&self.bool_vrs, &mut self.bbuf2, &mut self.bbuf3),
                Call::GetBoolean,
                "(all outputs)",
            )?;
        }
        // the leading reals as one slice, then the rest column by column (one loop per
        // version: no test of the version per column)
        let lead = self.real_lead;
        data.extend_from_slice(&self.rbuf[..lead]);
        let rest = &self.cols[lead..];
        if fmi3 {
            data.extend(rest.iter().map(|&(ty, i)| match ty {
                0 => self.rbuf[i],
                1 => self.ibuf[i] as f64,
                3 => self.ebuf3[i] as f64,
                _ => self.bbuf3[i] as i32 as f64,
            }));
        } else {
            data.extend(rest.iter().map(|&(ty, i)| match ty {
                0 => self.rbuf[i],
                1 => self.ibuf[i] as f64,
                3 => self.ebuf2[i] as f64,
                _ => (self.bbuf2[i] != 0) as i32 as f64,
            }));
        }
        Ok(())
    }
}

/// The loop's observer of the native master: a row at `start_time` and after every
/// `output_every`-th step, into a preallocated buffer.
pub(crate) struct Recorder<'a> {
    /// The recorded outputs of each component, in the system's order.
    pub sets: Vec<OutSet>,
    /// The component of each column (`time`: none).
    pub owner: Vec<usize>,
    /// Rows, row-major.
    pub data: Vec<f64>,
    pub header: &'a [String],
    pub every: u64,
    /// The observation (`steps`) whose row could not be recorded, if one could not.
    pub failed_at: Option<u64>,
}

impl Recorder<'_> {
    /// Append the row at `t`; a failed Get or a non-finite value ends the run.
    fn record<S: ReadOutputs + Slave>(
        &mut self,
        t: f64,
        slaves: &mut [&mut S],
    ) -> Result<(), Failure> {
        let data = &mut self.data;
        let row_start = data.len();
        data.push(t);
        for (i, (set, s)) in self.sets.iter_mut().zip(slaves.iter_mut()).enumerate() {
            if let Err((st, call, args)) = set.read_into(*s, data) {
                return Err(Failure::of(
                    i,
                    s.fmi3(),
                    t,
                    st,
                    call,
                    format_args!("{args}"),
                ));
            }
        }
        let row = &data[row_start..];
        if !cosim::all_finite(row) {
            let header = self.header;
            let first = row.iter().position(|x| !x.is_finite()).unwrap_or(0);
            let bad: Vec<&str> = header
                .iter()
                .zip(row)
                .filter(|(_, x)| !x.is_finite())
                .map(|(n, _)| n.as_str())
                .take(8)
                .collect();
            let component = self.owner[first];
            return Err(Failure {
                component,
                call: format!(
                    "{}(all outputs) gave non-finite {}",
                    Call::GetReal.name(slaves[component].fmi3()),
                    bad.join(", ")
                ),
                time: t,
                status: "non-finite value",
            });
        }
        Ok(())
    }
}

impl<S: ReadOutputs + Slave> Observer<S> for Recorder<'_> {
    #[inline]
    fn observe(
        &mut self,
        steps: u64,
        t: f64,
        slaves: &mut [&mut S],
        _: &[f64],
    ) -> Result<Flow, Failure> {
        #[allow(clippy::manual_is_multiple_of)]
        // u64::is_multiple_of is newer than rust-version 1.85
        if steps % self.every == 0 {
            if let Err(f) = self.record(t, slaves) {
                self.failed_at = Some(steps);
                return Err(f);
            }
        }
        Ok(Flow::Continue)
    }
}

/// Write `<out>/<name>/trajectory.csv` and `summary.json`; returns the folder.
pub fn write_outputs(run: &Run, out: &Path) -> Result<PathBuf, Error> {
    let dir = out.join(&run.scenario.name);
    let io = |path: &Path, what: &str, e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        what: what.into(),
        source: e,
    };
    std::fs::create_dir_all(out).map_err(|e| io(out, "cannot create", e))?;
    // written whole into a new folder, which then takes the place of the old one (a run that
    // ended early: of `<name>.failed`, never of a good run's folder)
    let failed = failed_dir(&dir);
    let last = if run.ok() { &dir } else { &failed };
    let tmp = fresh_dir(out, &format!(".{}.partial", run.scenario.name))
        .map_err(|e| io(out, "cannot create a folder in", e))?;
    let written = (|| {
        let t0 = Instant::now();
        let csv = tmp.join("trajectory.csv");
        write_csv(run, &csv).map_err(|e| io(&csv, "cannot write", e))?;
        let write_time = t0.elapsed();
        let summary = tmp.join("summary.json");
        let text = serde_json::to_string_pretty(&summary_json(run, write_time))
            .unwrap_or_else(|_| "{}".into());
        std::fs::write(&summary, text + "\n").map_err(|e| io(&summary, "cannot write", e))?;
        swap_in(out, &tmp, last).map_err(|e| io(last, "cannot replace", e))
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if run.ok() && failed.is_dir() {
        let _ = std::fs::remove_dir_all(&failed); // stale: this run is good
    }
    Ok(last.clone())
}

/// Where a run that ended early writes its results: `<name>.failed` beside `<name>`.
pub fn failed_dir(dir: &Path) -> PathBuf {
    let mut name = dir.file_name().unwrap_or_default().to_os_string();
    name.push(".failed");
    dir.with_file_name(name)
}

/// A new empty folder `<prefix>-<pid>-<n>` in `parent`.
fn fresh_dir(parent: &Path, prefix: &str) -> std::io::Result<PathBuf> {
    for n in 0..10_000 {
        let d = parent.join(format!("{prefix}-{}-{n}", std::process::id()));
        match std::fs::create_dir(&d) {
            Ok(()) => return Ok(d),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::other("no free name"))
}

/// Put the finished folder `tmp` in the place of `last`: an old folder is moved aside first and
/// removed after, so `last` is always either the old run or the new one, whole.
fn swap_in(parent: &Path, tmp: &Path, last: &Path) -> std::io::Result<()> {
    let mut old = None;
    if last.symlink_metadata().is_ok() {
        if !last.is_dir() {
            return Err(std::io::Error::other("it is a file, not a run's folder"));
        }
        let aside = fresh_dir(parent, ".old")?;
        std::fs::rename(last, aside.join("run"))?;
        old = Some(aside);
    }
    std::fs::rename(tmp, last)?;
    if let Some(aside) = old {
        let _ = std::fs::remove_dir_all(aside);
    }
    Ok(())
}

/// The CSV text: header, then `%.17g` numbers.
pub fn write_csv(run: &Run, path: &Path) -> std::io::Result<()> {
    write_table_csv(path, &run.header, &run.data)
}

/// trajectory.csv of any table: the `header` line, then the rows of `data` (row-major,
/// `header.len()` values each) as `%.17g` numbers (the fmpy master writes its tables with it
/// too, through quadsim_native, so both give the same bytes).
pub fn write_table_csv(path: &Path, header: &[String], data: &[f64]) -> std::io::Result<()> {
    use std::io::Write;
    let ncols = header.len().max(1);
    let mut w = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    writeln!(w, "{}", header.join(","))?;
    let mut line = String::with_capacity(32 * ncols);
    let mut scratch = String::with_capacity(32);
    for row in data.chunks_exact(ncols) {
        line.clear();
        for (j, &v) in row.iter().enumerate() {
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

fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// `"verdict"` of summary.json (docs/scenario-format.md "limits and the verdict").
pub fn verdict_json(run: &Run) -> Value {
    run.verdict().to_json()
}

/// One line: `tracked` or `FAILED: kind: message; ...` (as the fmpy master prints it).
pub fn verdict_line(run: &Run) -> String {
    run.verdict().line()
}

/// `"scenario"` of summary.json: the scenario as flown, with its defaults filled in (the
/// fmpy master's normalized scenario: [`crate::Scenario::to_json`]).
pub fn scenario_json(sc: &crate::Scenario) -> Value {
    sc.to_json()
}

/// `"error"` of summary.json (the fmpy master's structured error): null for a run that
/// completed; else the component (null for a non-finite value), the call, its status, the
/// phase, the time, the last 20 log lines of each component and a one-line message.
pub fn error_json(run: &Run) -> Value {
    let Some(f) = &run.failure else {
        return Value::Null;
    };
    let phase = if run.initialized {
        "stepping"
    } else {
        "initialization"
    };
    let non_finite = f.status == "non-finite value";
    let log: serde_json::Map<String, Value> = run
        .names
        .iter()
        .zip(&run.log)
        .map(|(n, lines)| {
            let from = lines.len().saturating_sub(20);
            let l: Vec<String> = lines[from..].iter().map(|m| m.line()).collect();
            (n.clone(), json!(l))
        })
        .collect();
    let message = if non_finite {
        format!(
            "non-finite value during {phase}: {} at t = {} s",
            f.call, f.time
        )
    } else {
        let id = run.identifiers.get(f.component).map_or("", |s| s.as_str());
        format!(
            "{} ({id}): {} returned {} during {phase} at t = {} s",
            f.fmu, f.call, f.status, f.time
        )
    };
    json!({
        "fmu": if non_finite { Value::Null } else { json!(f.fmu) },
        "call": if non_finite { Value::Null } else { json!(f.call) },
        "status": f.status,
        "phase": phase,
        "time": num(f.time),
        "log": log,
        "message": message,
    })
}

/// The content of summary.json: the fmpy master's layout (python/quadsim/master.py
/// `flight_summary`, docs/scenario-format.md "summary.json"), with this master's own keys
/// added (`status`, `failure`, `start_time`, `output_every`, `steps`, `columns`, `reference`,
/// `load_time_s`, `write_time_s`, `system`, `fmus`, `master` and each FMU file under its
/// component's name).
pub fn summary_json(run: &Run, write_time: Duration) -> Value {
    let sc = &run.scenario;
    // the controller's rotor speed bounds (read without controller.rotor_saturated)
    let ctrl = run
        .names
        .iter()
        .position(|n| n == crate::columns::CONTROLLER);
    let [omega_min, omega_max] = crate::columns::OMEGA_BOUNDS.map(|(name, default)| {
        ctrl.and_then(|i| run.start_values.get(i))
            .and_then(|vals| vals.iter().find(|(n, _)| n == name))
            .map_or(default, |(_, v)| match *v {
                crate::Typed::Real(x) => x,
                crate::Typed::Integer(x) => x as f64,
                crate::Typed::Boolean(x) => x as i32 as f64,
            })
    });
    let figures = crate::metrics::summarize(
        sc,
        &run.table(),
        omega_min,
        omega_max,
        crate::metrics::SETTLE,
    );
    let mut m: serde_json::Map<String, Value> = figures
        .iter()
        .map(|(k, v)| (k.clone(), v.to_json()))
        .collect();
    let fmus: serde_json::Map<String, Value> = run
        .names
        .iter()
        .zip(&run.paths)
        .map(|(n, p)| (n.clone(), json!(p.display().to_string())))
        .collect();
    let warnings: serde_json::Map<String, Value> = run
        .names
        .iter()
        .cloned()
        .zip(run.warnings.iter().map(|&n| json!(n)))
        .collect();
    // master.py: the first 5 warnings of each component, in the system's order
    let first_warnings: Vec<&String> = run
        .first_warnings
        .iter()
        .flat_map(|w| w.iter().take(5))
        .collect();
    let facts = [
        ("scenario", scenario_json(sc)),
        ("ok", json!(run.ok())),
        ("error", error_json(run)),
        ("steps_planned", json!(run.steps_planned)),
        ("steps_done", json!(run.steps)),
        ("rows", json!(run.nrows())),
        ("wall_time_s", json!(run.wall_time.as_secs_f64())),
        ("warnings", Value::Object(warnings)),
        ("first_warnings", json!(first_warnings)),
        ("limits", sc.limits.to_json()),
        ("verdict", verdict_json(run)),
        ("results_write_s", json!(write_time.as_secs_f64())),
        // this master's own keys
        ("status", json!(if run.ok() { "ok" } else { "failed" })),
        (
            "failure",
            run.failure.as_ref().map_or(Value::Null, |f| {
                json!({
                    "fmu": f.fmu,
                    "call": f.call,
                    "time": f.time,
                    "status": f.status,
                    "log": f.log,
                })
            }),
        ),
        ("start_time", json!(sc.start_time)),
        ("output_every", json!(sc.output_every())),
        ("steps", json!(run.steps)),
        ("columns", json!(run.ncols())),
        (
            "reference",
            json!(match &sc.reference {
                Reference::PaperHelix => "paper_helix",
                Reference::Hover => "hover",
                Reference::FigureEight { .. } => "figure_eight",
                Reference::Table { .. } => "table",
            }),
        ),
        ("load_time_s", json!(run.load_time.as_secs_f64())),
        ("write_time_s", json!(write_time.as_secs_f64())),
        ("system", json!(sc.system.source)),
        ("fmus", Value::Object(fmus.clone())),
        ("master", json!("rust (fmi crate 0.8.0)")),
    ];
    for (k, v) in facts {
        m.insert(k.into(), v);
    }
    // each component's FMU file under its name too (where that is no other key)
    for (name, path) in fmus {
        m.entry(name).or_insert(path);
    }
    Value::Object(m)
}
