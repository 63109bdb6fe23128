//! Output: the rows recorded during the loop (the recorded outputs of every component, each
//! row checked finite: in Gauss-Seidel the Real columns that cannot change after their
//! component's read come with that read, the rest with one Get call per component and type at
//! the row; docs/scenario-format.md "The loop"), `trajectory.csv` (`%.17g` numbers,
//! [`crate::g17`]) and `summary.json`.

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

/// `$call` on the instance of an [`Inst`], whatever its version and interface (a match, no
/// dynamic call).
macro_rules! reader {
    ($self:expr, $i:ident => $call:expr) => {
        match $self {
            Inst::V2($i) => $call,
            Inst::V3($i) => $call,
            Inst::Me2(m) => {
                let $i = &mut m.inst;
                $call
            }
            Inst::Me3(m) => {
                let $i = &mut m.inst;
                $call
            }
        }
    };
}

impl ReadOutputs for Inst {
    fn read_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> cosim::Status {
        reader!(self, i => i.read_reals(vrs, out))
    }
    fn read_ints(&mut self, vrs: &[u32], out: &mut [i32]) -> cosim::Status {
        reader!(self, i => i.read_ints(vrs, out))
    }
    fn read_enums(&mut self, vrs: &[u32], v2: &mut [i32], v3: &mut [i64]) -> cosim::Status {
        reader!(self, i => i.read_enums(vrs, v2, v3))
    }
    fn read_bools(&mut self, vrs: &[u32], v2: &mut [i32], v3: &mut [bool]) -> cosim::Status {
        reader!(self, i => i.read_bools(vrs, v2, v3))
    }
}

/// Values of one type read with one Get call into a buffer of their own, each then put at
/// its place in the recorder's value buffer.
#[derive(Default)]
struct Reads<T> {
    vrs: Vec<u32>,
    buf: Vec<T>,
    /// The place of each value in the recorder's value buffer.
    to: Vec<usize>,
}

impl<T: Copy + Default> Reads<T> {
    fn push(&mut self, vr: u32, to: usize) {
        self.vrs.push(vr);
        self.buf.push(T::default());
        self.to.push(to);
    }

    /// Put the values read into `vals`, each converted.
    #[inline]
    fn place(&self, vals: &mut [f64], conv: impl Fn(T) -> f64) {
        for (&k, &v) in self.to.iter().zip(&self.buf) {
            vals[k] = conv(v);
        }
    }
}

/// The Get calls of one component at an observation, one per type: its Reals straight into
/// a range of the recorder's value buffer, the other types converted into it.
struct OwnReads {
    component: usize,
    real_vrs: Vec<u32>,
    /// Where the Reals go in the value buffer.
    real_at: usize,
    ints: Reads<i32>,
    enums2: Reads<i32>,
    enums3: Reads<i64>,
    bools2: Reads<i32>,
    bools3: Reads<bool>,
}

impl OwnReads {
    /// Read into `vals`; a failed call: its status, the call and its arguments.
    #[inline]
    fn read<S: ReadOutputs + Slave>(
        &mut self,
        inst: &mut S,
        vals: &mut [f64],
    ) -> Result<(), (Status, Call, &'static str)> {
        let failed = |st: Status, call: Call, args: &'static str| match st {
            Status::Ok => Ok(()),
            st => Err((st, call, args)),
        };
        if !self.real_vrs.is_empty() {
            let at = self.real_at;
            let out = &mut vals[at..at + self.real_vrs.len()];
            failed(
                inst.read_reals(&self.real_vrs, out),
                Call::GetReal,
                "(all outputs)",
            )?;
        }
        if !self.ints.vrs.is_empty() {
            let st = inst.read_ints(&self.ints.vrs, &mut self.ints.buf);
            failed(st, Call::GetInteger, "(all outputs)")?;
            self.ints.place(vals, f64::from);
        }
        let fmi3 = inst.fmi3();
        if !self.enums2.vrs.is_empty() {
            let st = inst.read_enums(&self.enums2.vrs, &mut self.enums2.buf, &mut self.enums3.buf);
            let args = if fmi3 {
                "(all outputs)"
            } else {
                "(all enumeration outputs)"
            };
            failed(st, Call::GetEnumeration, args)?;
            if fmi3 {
                self.enums3.place(vals, |v| v as f64);
            } else {
                self.enums2.place(vals, f64::from);
            }
        }
        if !self.bools2.vrs.is_empty() {
            let st = inst.read_bools(&self.bools2.vrs, &mut self.bools2.buf, &mut self.bools3.buf);
            failed(st, Call::GetBoolean, "(all outputs)")?;
            if fmi3 {
                self.bools3.place(vals, |v| v as i32 as f64);
            } else {
                self.bools2.place(vals, |v| (v != 0) as i32 as f64);
            }
        }
        Ok(())
    }
}

/// Where a recorded column's value comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    /// Its component's own Get call at the observation.
    Read,
    /// The exchange buffer at this index (the loop's read after the step).
    Served(usize),
}

/// Columns next to each other in a row that come from one buffer, by their indices in it.
enum ColRun {
    /// The exchange buffer (columns served by the loop's reads).
    X(Vec<usize>),
    /// The recorder's value buffer (the observation's own Get calls).
    Own(Vec<usize>),
}

/// How a row is read: the Get calls of the components that have columns to read, and where
/// the columns after `time` come from, in runs in column order.
pub(crate) struct RowPlan {
    reads: Vec<OwnReads>,
    runs: Vec<ColRun>,
}

impl RowPlan {
    /// The next column comes from `x` (the exchange buffer) or the value buffer, at `k`.
    fn push(&mut self, x: bool, k: usize) {
        match (self.runs.last_mut(), x) {
            (Some(ColRun::X(ks)), true) | (Some(ColRun::Own(ks)), false) => ks.push(k),
            (_, true) => self.runs.push(ColRun::X(vec![k])),
            (_, false) => self.runs.push(ColRun::Own(vec![k])),
        }
    }
}

impl RowPlan {
    /// The columns `<role>.<name>` of `vars` (outputs of the FMU `role`), appended to
    /// `header` (strings: no column); the variables of the columns.
    pub fn columns<'v>(
        role: &str,
        vars: impl IntoIterator<Item = &'v Var>,
        header: &mut Vec<String>,
    ) -> Vec<&'v Var> {
        let vars: Vec<&Var> = vars
            .into_iter()
            .filter(|v| !matches!(v.kind, Kind::String))
            .collect();
        header.extend(vars.iter().map(|v| format!("{role}.{}", v.name)));
        vars
    }

    /// The plan of a row `time`, then the columns `cols[i]` of each component `i`
    /// ([`RowPlan::columns`]), each Real from `source(i, var)` (the other types are read);
    /// the length of the value buffer it needs.
    pub fn new(
        cols: &[Vec<&Var>],
        mut source: impl FnMut(usize, &Var) -> Source,
    ) -> (RowPlan, usize) {
        let mut plan = RowPlan {
            reads: vec![],
            runs: vec![],
        };
        let mut len = 0;
        for (i, vars) in cols.iter().enumerate() {
            let mut own = OwnReads {
                component: i,
                real_vrs: vec![],
                real_at: len,
                ints: Reads::default(),
                enums2: Reads::default(),
                enums3: Reads::default(),
                bools2: Reads::default(),
                bools3: Reads::default(),
            };
            let srcs: Vec<Source> = vars.iter().map(|v| source(i, v)).collect();
            // the Reals read first, next to each other in the value buffer
            for (v, src) in vars.iter().zip(&srcs) {
                if matches!(v.kind, Kind::Real) && *src == Source::Read {
                    own.real_vrs.push(v.vr);
                }
            }
            let mut next_real = len;
            len += own.real_vrs.len();
            for (v, src) in vars.iter().zip(&srcs) {
                let at = match (&v.kind, *src) {
                    (Kind::Real, Source::Served(k)) => {
                        plan.push(true, k);
                        continue;
                    }
                    (Kind::Real, Source::Read) => {
                        next_real += 1;
                        plan.push(false, next_real - 1);
                        continue;
                    }
                    (Kind::Integer, _) => {
                        own.ints.push(v.vr, len);
                        len
                    }
                    (Kind::Enumeration(_), _) => {
                        own.enums2.push(v.vr, len);
                        own.enums3.push(v.vr, len);
                        len
                    }
                    (Kind::Boolean, _) => {
                        own.bools2.push(v.vr, len);
                        own.bools3.push(v.vr, len);
                        len
                    }
                    (Kind::String, _) => unreachable!("no column (RowPlan::columns)"),
                };
                plan.push(false, at);
                len += 1;
            }
            let reads_any = !own.real_vrs.is_empty()
                || !own.ints.vrs.is_empty()
                || !own.enums2.vrs.is_empty()
                || !own.bools2.vrs.is_empty();
            if reads_any {
                plan.reads.push(own);
            }
        }
        (plan, len)
    }
}

/// The loop's observer of the native master: a row at `start_time` and after every
/// `output_every`-th step, into a preallocated buffer. The row after initialization reads
/// every column itself (`first`); later rows take what they can from the loop's reads
/// (`after`, [`Source::Served`]).
pub(crate) struct Recorder<'a> {
    /// The row at `start_time`: every column by its component's own Get.
    pub first: RowPlan,
    /// The rows after a step.
    pub after: RowPlan,
    /// The values of an observation's own Get calls (as long as either plan needs).
    pub vals: Vec<f64>,
    /// The component of each column (`time`: none).
    pub owner: Vec<usize>,
    /// Rows, row-major.
    pub data: Vec<f64>,
    pub header: &'a [String],
    pub every: u64,
    /// The observation (`steps`) of the next row.
    pub next: u64,
    /// The observation (`steps`) whose row could not be recorded, if one could not.
    pub failed_at: Option<u64>,
}

impl Recorder<'_> {
    /// Append the row at `t`; a failed Get or a non-finite value ends the run.
    fn record<S: ReadOutputs + Slave>(
        &mut self,
        steps: u64,
        t: f64,
        slaves: &mut [&mut S],
        x: &[f64],
    ) -> Result<(), Failure> {
        let plan = if steps == 0 {
            &mut self.first
        } else {
            &mut self.after
        };
        let vals = &mut self.vals[..];
        for r in &mut plan.reads {
            let (i, s) = (r.component, &mut *slaves[r.component]);
            if let Err((st, call, args)) = r.read(s, vals) {
                // (a row not read whole is not recorded)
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
        let start = self.data.len();
        self.data.push(t);
        let vals = &self.vals[..];
        for run in &plan.runs {
            match run {
                ColRun::X(ks) => self.data.extend(ks.iter().map(|&k| x[k])),
                ColRun::Own(ks) => self.data.extend(ks.iter().map(|&k| vals[k])),
            }
        }
        let row = &self.data[start..];
        if !cosim::all_finite(row) {
            // (recorded, as the values the FMUs gave: the run's last row)
            let header = self.header;
            let first = row.iter().position(|x| !x.is_finite()).unwrap_or(0);
            let bad: Vec<&str> = header
                .iter()
                .zip(row.iter())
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
        x: &[f64],
    ) -> Result<Flow, Failure> {
        if steps == self.next {
            self.next += self.every;
            if let Err(f) = self.record(steps, t, slaves, x) {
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
