//! The figures of merit of a flight, written once for both masters and the campaign: the
//! figures of summary.json ([`summarize`]), the tracking errors over a window ([`tracking`]),
//! the campaign's table row ([`flight_row`], docs/campaigns.md) and the one-line reason of a
//! failed run ([`failure_of`]). The verdict is [`crate::verdict`]; the columns read are
//! [`crate::columns`].
//!
//! The numbers follow numpy's definitions bit for bit (what `quadsim.metrics` computed with
//! numpy before it called this code): sums in numpy's pairwise order ([`pairwise_sum`]), a max
//! that propagates a NaN, the 3-D error's square summed x, y, z in that order. Python reaches
//! all of it through `quadsim_native.metrics` (crate `pyengine`).

use crate::columns as col;
use crate::{g17, Scenario};

/// The take-off left out of the figures: the window starts at `start_time + SETTLE`.
pub const SETTLE: f64 = 10.0;
/// The disturbance jumps (s).
pub const JUMPS: [f64; 2] = [50.0, 100.0];
/// Seconds after each jump left out of the disturbance-observer figures.
pub const JUMP_EXCLUDE: f64 = 2.0;
/// A row within this of a window's start is in it (a master's accumulated clock reaches 10 s
/// as 9.99999999999998).
pub const TIME_TOLERANCE: f64 = 1e-9;

/// The sum of `a` in numpy's order (`pairwise_sum` of numpy's add.reduce over a contiguous
/// array: 8 accumulators up to 128 values, halves above).
pub fn pairwise_sum(a: &[f64]) -> f64 {
    let n = a.len();
    if n < 8 {
        let mut res = -0.0;
        for &x in a {
            res += x;
        }
        res
    } else if n <= 128 {
        let mut r = [a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]];
        let mut i = 8;
        while i < n - n % 8 {
            for (k, rk) in r.iter_mut().enumerate() {
                *rk += a[i + k];
            }
            i += 8;
        }
        let mut res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for &x in &a[i..] {
            res += x;
        }
        res
    } else {
        let mut n2 = n / 2;
        n2 -= n2 % 8;
        pairwise_sum(&a[..n2]) + pairwise_sum(&a[n2..])
    }
}

/// numpy's `max`: NaN when a value is NaN; None with no values.
pub fn np_max(a: impl IntoIterator<Item = f64>) -> Option<f64> {
    let mut it = a.into_iter();
    let mut m = it.next()?;
    if m.is_nan() {
        return Some(f64::NAN);
    }
    for x in it {
        if x.is_nan() {
            return Some(f64::NAN);
        }
        if x > m {
            m = x;
        }
    }
    Some(m)
}

/// `sqrt(mean(e²))` of the squares `sq` (numpy's mean: the pairwise sum over the count); None
/// with no values.
fn rms_of_squares(sq: &[f64]) -> Option<f64> {
    (!sq.is_empty()).then(|| (pairwise_sum(sq) / sq.len() as f64).sqrt())
}

/// Start of the metric window's settling time: `settle`, or 0 for a flight not longer than it.
pub fn settle_time(duration: f64, settle: f64) -> f64 {
    if duration > settle {
        settle
    } else {
        0.0
    }
}

/// Start of the window of summary.json's tracking figures: `start_time + SETTLE`
/// (`start_time` for a flight not longer than SETTLE).
pub fn tracking_from(sc: &Scenario) -> f64 {
    sc.start_time + settle_time(sc.duration, SETTLE)
}

/// Whether the metrics read the scenario key `key`: the scenario's own keys but `system`
/// (neither the system nor the components' sections change a figure).
pub fn reads_key(key: &str) -> bool {
    key != "system" && cosim::SCENARIO_KEYS.contains(&key)
}

/// The scenario of a flight as the metrics read it, from a normalized scenario (quadsim's
/// `load_scenario`, or its JSON): [`Scenario::from_json`] of the keys of [`reads_key`].
pub fn scenario_of_json(v: &serde_json::Value) -> Result<Scenario, crate::Error> {
    let own: serde_json::Map<String, serde_json::Value> = v
        .as_object()
        .ok_or_else(|| crate::Error::Scenario("the scenario is not a JSON object".into()))?
        .iter()
        .filter(|(k, _)| reads_key(k))
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    Scenario::from_json(&serde_json::Value::Object(own), "scenario")
}

/// A run's recorded rows by column name: `header` (`time` first), `data` row-major,
/// `header.len()` values a row.
#[derive(Clone, Copy, Debug)]
pub struct Table<'a> {
    header: &'a [String],
    data: &'a [f64],
}

impl<'a> Table<'a> {
    /// The table of `header` and `data`; an error when they do not fit (no column, or data
    /// that is not whole rows).
    pub fn new(header: &'a [String], data: &'a [f64]) -> Result<Table<'a>, String> {
        if header.is_empty() {
            return Err("no columns (the first is the time)".into());
        }
        #[allow(clippy::manual_is_multiple_of)] // (newer than rust-version 1.85)
        if data.len() % header.len() != 0 {
            return Err(format!(
                "{} values are no whole number of rows of {} columns",
                data.len(),
                header.len()
            ));
        }
        Ok(Table { header, data })
    }

    pub fn nrows(&self) -> usize {
        self.data.len() / self.header.len().max(1)
    }

    pub fn col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    pub fn row(&self, i: usize) -> &'a [f64] {
        let n = self.header.len();
        &self.data[i * n..(i + 1) * n]
    }

    fn rows(&self) -> impl Iterator<Item = &'a [f64]> + 'a {
        self.data.chunks_exact(self.header.len().max(1))
    }

    /// The time of each row (the first column).
    fn times(&self) -> Vec<f64> {
        self.rows().map(|r| r[0]).collect()
    }

    /// Which of `names` the table does not have.
    pub fn missing(&self, names: &[&str]) -> Vec<String> {
        names
            .iter()
            .filter(|n| self.col(n).is_none())
            .map(|n| n.to_string())
            .collect()
    }

    /// `f(row)` of the rows where `keep`, squared when `sq`.
    fn collect(&self, keep: &[bool], f: impl Fn(&[f64]) -> f64, sq: bool) -> Vec<f64> {
        self.rows()
            .zip(keep)
            .filter(|(_, &k)| k)
            .map(|(r, _)| {
                let v = f(r);
                if sq {
                    v * v
                } else {
                    v
                }
            })
            .collect()
    }

    /// RMS over the rows where `keep` of column `a` minus column `b` (`b` None: of `a`); None
    /// when a column is missing or no row is kept.
    fn rms_diff(&self, a: &str, b: Option<&str>, keep: &[bool]) -> Option<f64> {
        let i = self.col(a)?;
        let sq = match b {
            Some(b) => {
                let j = self.col(b)?;
                self.collect(keep, |r| r[i] - r[j], true)
            }
            None => self.collect(keep, |r| r[i], true),
        };
        rms_of_squares(&sq)
    }

    /// max |column `a`| over every row (None: missing, or no rows).
    fn max_abs(&self, a: &str) -> Option<f64> {
        let i = self.col(a)?;
        np_max(self.rows().map(|r| r[i].abs()))
    }
}

/// A figure of summary.json: a number (NaN where numpy gives NaN; summary.json writes a
/// non-finite number as null), a count, a text, a group of figures (in summary.json's order),
/// or no value (an RMS or max over no rows, or of a column the run does not have).
#[derive(Clone, Debug, PartialEq)]
pub enum Figure {
    None,
    Number(f64),
    Count(u64),
    Text(String),
    Group(Vec<(String, Figure)>),
}

impl Figure {
    fn of(x: Option<f64>) -> Figure {
        x.map_or(Figure::None, Figure::Number)
    }

    /// The JSON of summary.json (a non-finite number: null).
    pub fn to_json(&self) -> serde_json::Value {
        use serde_json::{json, Value};
        match self {
            Figure::None => Value::Null,
            Figure::Number(x) if x.is_finite() => json!(x),
            Figure::Number(_) => Value::Null,
            Figure::Count(n) => json!(n),
            Figure::Text(s) => json!(s),
            Figure::Group(g) => {
                Value::Object(g.iter().map(|(k, v)| (k.clone(), v.to_json())).collect())
            }
        }
    }
}

/// The figures of merit of a run of `sc` that recorded every output (summary.json's, in its
/// order: docs/scenario-format.md "summary.json"). The window of the tracking, attitude and
/// estimation figures is `t >= start_time + settle` (`start_time` for a flight not longer than
/// `settle`); the disturbance-observer figures also leave out [`JUMP_EXCLUDE`] s after each of
/// [`JUMPS`]; the take-off overshoot is over `t < start_time + SETTLE`. `omega_min`,
/// `omega_max`: the controller's rotor bounds, read for a run without
/// [`col::ROTOR_SATURATED`].
pub fn summarize(
    sc: &Scenario,
    t: &Table,
    omega_min: f64,
    omega_max: f64,
    settle: f64,
) -> Vec<(String, Figure)> {
    let mut out: Vec<(String, Figure)> = vec![];
    let mut put = |k: &str, v: Figure| out.push((k.to_string(), v));
    put("name", Figure::Text(sc.name.clone()));
    put("algorithm", Figure::Text(sc.algorithm.as_str().into()));
    put("step", Figure::Number(sc.step));
    put("duration_planned", Figure::Number(sc.duration));
    let n = t.nrows();
    if n == 0 {
        put("duration", Figure::Number(0.0));
        return out;
    }
    let time = t.times();
    let t0 = sc.start_time;
    put("duration", Figure::Number(time[n - 1] - t0));
    let from = t0 + settle_time(sc.duration, settle);
    put(
        "metric_window",
        Figure::Text(format!("t >= {} s", g17::fmt_g(from, 6))),
    );
    let all = vec![true; n];
    let win: Vec<bool> = time.iter().map(|&x| x >= from - TIME_TOLERANCE).collect();
    let do_win: Vec<bool> = time
        .iter()
        .zip(&win)
        .map(|(&x, &w)| {
            w && JUMPS
                .iter()
                .all(|&tj| !(x >= tj - TIME_TOLERANCE && x < tj + JUMP_EXCLUDE - TIME_TOLERANCE))
        })
        .collect();
    let early: Vec<bool> = time
        .iter()
        .map(|&x| x < t0 + SETTLE - TIME_TOLERANCE)
        .collect();
    let per = |names: &[&str], f: &dyn Fn(usize) -> Figure| {
        Figure::Group(
            names
                .iter()
                .enumerate()
                .map(|(i, k)| (k.to_string(), f(i)))
                .collect(),
        )
    };

    // tracking: the true position against the reference the controller used
    let tr = window_errors(t, from);
    put(
        "rmse",
        per(&col::AXES, &|i| {
            if tr.has_axis[i] {
                Figure::of(rms_of_squares(&tr.sq_axis(i)))
            } else {
                Figure::None
            }
        }),
    );
    put(
        "max_error",
        per(&col::AXES, &|i| {
            if tr.has_axis[i] {
                Figure::of(np_max(tr.e[i].iter().map(|e| e.abs())))
            } else {
                Figure::None
            }
        }),
    );
    put(
        "rmse_estimated_position",
        per(&col::AXES, &|i| {
            Figure::of(t.rms_diff(col::POSITION_ESTIMATE[i], Some(col::REFERENCE[i]), &win))
        }),
    );
    // the take-off: max(0, max(z - ref_z)) over t < start + SETTLE
    let overshoot = match (t.col(col::POSITION[2]), t.col(col::REFERENCE[2])) {
        (Some(i), Some(j)) => {
            np_max(t.collect(&early, |r| r[i] - r[j], false)).map(|m| if m > 0.0 { m } else { 0.0 })
        }
        _ => None,
    };
    put("takeoff_overshoot_z", Figure::of(overshoot));

    // the attitude against the desired angles of the position loop
    put(
        "rmse_attitude",
        per(&col::ANGLES, &|i| {
            Figure::of(t.rms_diff(col::ATTITUDE[i], Some(col::ATTITUDE_DESIRED[i]), &win))
        }),
    );
    put(
        "rmse_estimated_attitude",
        per(&col::ANGLES, &|i| {
            Figure::of(t.rms_diff(
                col::ATTITUDE_ESTIMATE[i],
                Some(col::ATTITUDE_DESIRED[i]),
                &win,
            ))
        }),
    );
    put("max_abs_roll", Figure::of(t.max_abs(col::ROLL)));
    put("max_abs_pitch", Figure::of(t.max_abs(col::PITCH)));

    // state estimation (HGO, or the sensors under state feedback)
    let keys: Vec<&str> = col::ESTIMATES.iter().map(|e| e.0).collect();
    put(
        "rmse_state_estimate",
        per(&keys, &|i| {
            let (_, _, est, truth) = col::ESTIMATES[i];
            Figure::of(t.rms_diff(est, Some(truth), &win))
        }),
    );
    // the disturbance observer, without the jumps
    let keys: Vec<&str> = col::DISTURBANCES.iter().map(|d| d.0).collect();
    put(
        "rmse_disturbance_estimate",
        per(&keys, &|i| {
            let (_, est, truth) = col::DISTURBANCES[i];
            Figure::of(t.rms_diff(est, Some(truth), &do_win))
        }),
    );

    // control effort: the trapezoid integral of U_p² (np.trapezoid) and the RMS of each input
    let thrust = col::CONTROL_INPUTS[0].1;
    let integral = match t.col(thrust) {
        Some(i) if n > 1 => {
            let terms: Vec<f64> = (0..n - 1)
                .map(|k| {
                    let (a, b) = (t.row(k)[i], t.row(k + 1)[i]);
                    (time[k + 1] - time[k]) * (a * a + b * b) / 2.0
                })
                .collect();
            Figure::Number(pairwise_sum(&terms))
        }
        Some(_) => Figure::Number(0.0),
        None => Figure::None,
    };
    let mut effort = vec![("integral_Up2_N2s".to_string(), integral)];
    for (u, c) in col::CONTROL_INPUTS {
        effort.push((format!("rms_{u}"), Figure::of(t.rms_diff(c, None, &all))));
    }
    put("control_effort", Figure::Group(effort));

    // rotor saturation, sampled at the recorded rows after the first
    let (saturated, source) = saturated_rows(t, omega_min, omega_max);
    put("saturation_source", Figure::Text(source));
    let count = saturated[1..].iter().filter(|&&s| s).count();
    put("saturated_rows", Figure::Count(count as u64));
    put(
        "saturation_time_s",
        Figure::Number(count as f64 * sc.step * sc.output_every() as f64),
    );
    let bad = t.data.iter().filter(|x| !x.is_finite()).count();
    put("non_finite_values", Figure::Count(bad as u64));
    out
}

/// Each row: whether a rotor was saturated ([`col::ROTOR_SATURATED`] > 0.5; without that
/// column, a rotor speed within 1e-9 of `omega_min` or `omega_max`), and where that was read.
fn saturated_rows(t: &Table, omega_min: f64, omega_max: f64) -> (Vec<bool>, String) {
    if let Some(j) = t.col(col::ROTOR_SATURATED) {
        let rows = t.rows().map(|r| r[j] > 0.5).collect();
        return (rows, col::ROTOR_SATURATED.to_string());
    }
    let omegas: Vec<usize> = col::ROTOR_SPEEDS.iter().filter_map(|c| t.col(c)).collect();
    let rows = t
        .rows()
        .map(|r| {
            omegas
                .iter()
                .any(|&j| r[j] <= omega_min + 1e-9 || r[j] >= omega_max - 1e-9)
        })
        .collect();
    let source = format!(
        "omega at {} or {} rad/s",
        g17::fmt_g(omega_min, 6),
        g17::fmt_g(omega_max, 6)
    );
    (rows, source)
}

/// The position errors of the rows of a window.
struct WindowErrors {
    /// The indices of the window's rows.
    rows: Vec<usize>,
    /// `plant.<a> - controller.ref_<a>` per axis over the window (NaN for a missing column).
    e: [Vec<f64>; 3],
    /// Whether both columns of each axis are there.
    has_axis: [bool; 3],
    /// The 3-D error's square per row of the window (x² + y², then + z², as numpy sums a
    /// row of three).
    sq: Vec<f64>,
}

impl WindowErrors {
    fn sq_axis(&self, i: usize) -> Vec<f64> {
        self.e[i].iter().map(|e| e * e).collect()
    }
}

/// The position errors over the rows with `time >= from - 1e-9`.
fn window_errors(t: &Table, from: f64) -> WindowErrors {
    let cols: [(Option<usize>, Option<usize>); 3] =
        [0, 1, 2].map(|i| (t.col(col::POSITION[i]), t.col(col::REFERENCE[i])));
    let mut w = WindowErrors {
        rows: vec![],
        e: [vec![], vec![], vec![]],
        has_axis: cols.map(|(p, r)| p.is_some() && r.is_some()),
        sq: vec![],
    };
    for (k, r) in t.rows().enumerate() {
        // (a NaN time is in no window)
        let inside = r[0] >= from - TIME_TOLERANCE;
        if !inside {
            continue;
        }
        w.rows.push(k);
        let mut sq = 0.0;
        for (i, &(p, q)) in cols.iter().enumerate() {
            let e = match (p, q) {
                (Some(p), Some(q)) => r[p] - r[q],
                _ => f64::NAN,
            };
            w.e[i].push(e);
            sq = if i == 0 { e * e } else { sq + e * e };
        }
        w.sq.push(sq);
    }
    w
}

/// Position tracking against the controller's reference over a window: the true position
/// [`col::POSITION`] against [`col::REFERENCE`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracking {
    /// Rows in the window.
    pub rows: usize,
    /// RMSE of x, y, z (NaN with no rows, or without an axis's columns).
    pub rmse: [f64; 3],
    /// RMS of the 3-D position error.
    pub rmse_pos: f64,
    /// Max |error| of x, y, z.
    pub max_abs: [f64; 3],
    /// Max of the 3-D position error's norm.
    pub max_error_pos: f64,
}

/// The tracking errors over the rows with `time >= from` (within 1e-9 s).
pub fn tracking(t: &Table, from: f64) -> Tracking {
    let w = window_errors(t, from);
    tracking_of(&w)
}

fn tracking_of(w: &WindowErrors) -> Tracking {
    let nan = f64::NAN;
    Tracking {
        rows: w.rows.len(),
        rmse: [0, 1, 2].map(|i| rms_of_squares(&w.sq_axis(i)).unwrap_or(nan)),
        rmse_pos: rms_of_squares(&w.sq).unwrap_or(nan),
        max_abs: [0, 1, 2].map(|i| np_max(w.e[i].iter().map(|e| e.abs())).unwrap_or(nan)),
        max_error_pos: np_max(w.sq.iter().map(|s| s.sqrt())).unwrap_or(nan),
    }
}

/// quadsim's structured error of a run that ended early (summary.json `"error"`), what the
/// metrics read of it (an absent key: None).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunError {
    /// The component whose call failed; None for a non-finite value.
    pub fmu: Option<String>,
    /// The call (with or without its arguments).
    pub call: Option<String>,
    pub status: Option<String>,
    pub time: Option<f64>,
    pub message: Option<String>,
    /// Each component's last log lines.
    pub log: Vec<(String, Vec<String>)>,
}

/// Whether a failed call is a step the FMU discarded (fmi2DoStep returned fmi2Discard, or
/// fmi3DoStep fmi3Discard): the plant refused a state it cannot integrate.
pub fn discarded_step(status: Option<&str>, call: &str) -> bool {
    let call = call.split('(').next().unwrap_or("");
    matches!(
        (status, call),
        (Some("fmi2Discard"), "fmi2DoStep") | (Some("fmi3Discard"), "fmi3DoStep")
    )
}

/// Why a run failed, as the campaign's row says it.
#[derive(Clone, Debug, PartialEq)]
pub struct FailureOf {
    /// `diverged` (a step the FMU discarded), `non_finite` or `fmu_error`.
    pub kind: &'static str,
    /// One line: `plant: fmi2DoStep returned fmi2Discard at t = 1.234 s (last log lines)`.
    pub reason: String,
    /// When (NaN: not known).
    pub time: f64,
}

/// The kind, one-line reason and time of a failed run, from quadsim's structured error (None:
/// none given).
pub fn failure_of(e: Option<&RunError>) -> FailureOf {
    let none = RunError::default();
    let e = e.unwrap_or(&none);
    let time = e.time.unwrap_or(f64::NAN);
    let Some(fmu) = &e.fmu else {
        // a non-finite value exchanged or recorded
        return FailureOf {
            kind: "non_finite",
            reason: e
                .message
                .clone()
                .unwrap_or_else(|| "non-finite value".into()),
            time,
        };
    };
    let call = e.call.as_deref().unwrap_or("");
    let call = call.split('(').next().unwrap_or("");
    let status = e.status.as_deref();
    let kind = if discarded_step(status, call) {
        "diverged"
    } else {
        "fmu_error"
    };
    let lines = e
        .log
        .iter()
        .find(|(n, _)| n == fmu)
        .map_or(&[][..], |(_, l)| &l[l.len().saturating_sub(3)..]);
    let tail = lines.join(" | ");
    let t = e.time.map_or_else(|| "None".to_string(), g17::py_repr);
    let mut reason = format!(
        "{fmu}: {call} returned {} at t = {t} s",
        status.unwrap_or("None")
    );
    if !tail.is_empty() {
        reason.push_str(&format!(" ({tail})"));
    }
    FailureOf { kind, reason, time }
}

/// The failure limits of a campaign flight (docs/campaigns.md `"failure"`; None: not checked).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlightLimits {
    /// Max of the 3-D position error over the window, m.
    pub max_position_error: Option<f64>,
    /// Max of max(|roll|, |pitch|) over the flight, rad.
    pub max_tilt: Option<f64>,
    /// Max of the 3-D position RMSE over the window, m.
    pub max_rmse: Option<f64>,
}

/// A campaign flight's table row (docs/campaigns.md): NaN where there is no value.
#[derive(Clone, Debug, PartialEq)]
pub struct FlightRow {
    pub rmse: [f64; 3],
    pub rmse_pos: f64,
    pub max_err: [f64; 3],
    pub max_err_pos: f64,
    pub max_abs_roll: f64,
    pub max_abs_pitch: f64,
    pub saturation_time_s: f64,
    pub t_end: f64,
    pub completed: bool,
    /// `""` or `diverged`, `non_finite`, `fmu_error` (the run failed), `max_error`,
    /// `max_tilt`, `rmse` (a limit of [`FlightLimits`] passed).
    pub failure_kind: &'static str,
    pub failure_reason: String,
    /// When it failed (the first row past the limit; NaN for `rmse` and when not known).
    pub failure_time: f64,
}

impl FlightRow {
    pub fn failed(&self) -> bool {
        !self.failure_kind.is_empty()
    }

    /// (name, value) of the row's numbers, in the table's order (then `completed`, `failed`,
    /// `failure_kind`, `failure_reason`, `failure_time`).
    pub fn numbers(&self) -> [(&'static str, f64); 12] {
        [
            ("rmse_x", self.rmse[0]),
            ("rmse_y", self.rmse[1]),
            ("rmse_z", self.rmse[2]),
            ("rmse_pos", self.rmse_pos),
            ("max_err_x", self.max_err[0]),
            ("max_err_y", self.max_err[1]),
            ("max_err_z", self.max_err[2]),
            ("max_err", self.max_err_pos),
            ("max_abs_roll", self.max_abs_roll),
            ("max_abs_pitch", self.max_abs_pitch),
            ("saturation_time_s", self.saturation_time_s),
            ("t_end", self.t_end),
        ]
    }
}

/// Python's `f"{x:.3f}"`.
fn fmt_f3(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{x:.3}")
    }
}

/// The row of a campaign flight of `sc` (docs/campaigns.md) from a run that recorded at least
/// [`col::FLIGHT_COLUMNS`] (else an error naming the missing ones): the tracking errors over
/// `t >= start_time + settle` (the whole flight when it is not longer than `settle`), roll,
/// pitch and saturation over the whole flight, and whether it failed: the run itself (not
/// `ok`: [`failure_of`] its `error`), else the 3-D position error past
/// `max_position_error` in the window (at the first row past it), else the tilt past
/// `max_tilt` (the first row past it), else the 3-D position RMSE past `max_rmse`.
pub fn flight_row(
    sc: &Scenario,
    t: &Table,
    ok: bool,
    error: Option<&RunError>,
    settle: f64,
    limits: &FlightLimits,
) -> Result<FlightRow, String> {
    let missing = t.missing(&col::FLIGHT_COLUMNS);
    if !missing.is_empty() {
        return Err(format!(
            "the flight's row needs the columns {} (not recorded: {})",
            col::FLIGHT_COLUMNS.join(", "),
            missing.join(", ")
        ));
    }
    let n = t.nrows();
    let t0 = sc.start_time;
    let w = window_errors(t, t0 + settle_time(sc.duration, settle));
    let tr = tracking_of(&w);
    let (phi, theta) = (
        t.col(col::ROLL).unwrap_or(0),
        t.col(col::PITCH).unwrap_or(0),
    );
    let nan = f64::NAN;
    let (saturated, _) = saturated_rows(t, col::OMEGA_BOUNDS[0].1, col::OMEGA_BOUNDS[1].1);
    let mut row = FlightRow {
        rmse: tr.rmse,
        rmse_pos: tr.rmse_pos,
        max_err: tr.max_abs,
        max_err_pos: tr.max_error_pos,
        max_abs_roll: np_max(t.rows().map(|r| r[phi].abs())).unwrap_or(nan),
        max_abs_pitch: np_max(t.rows().map(|r| r[theta].abs())).unwrap_or(nan),
        saturation_time_s: if n > 1 {
            let count = saturated[1..].iter().filter(|&&s| s).count();
            count as f64 * (sc.step * sc.output_every() as f64)
        } else {
            0.0
        },
        t_end: if n > 0 { t.row(n - 1)[0] - t0 } else { 0.0 },
        completed: ok,
        failure_kind: "",
        failure_reason: String::new(),
        failure_time: nan,
    };
    let fail = |row: &mut FlightRow, kind, reason, time| {
        row.failure_kind = kind;
        row.failure_reason = reason;
        row.failure_time = time;
    };
    if !ok {
        let f = failure_of(error);
        fail(&mut row, f.kind, f.reason, f.time);
    } else if let Some(limit) = limits.max_position_error {
        if !w.rows.is_empty() && row.max_err_pos > limit {
            let i = w.sq.iter().position(|s| s.sqrt() > limit).unwrap_or(0);
            let at = t.row(w.rows[i])[0];
            let reason = format!(
                "position error {} m > {} m (first at t = {} s)",
                g17::fmt_g(row.max_err_pos, 4),
                g17::fmt_g(limit, 6),
                fmt_f3(at)
            );
            fail(&mut row, "max_error", reason, at);
        }
    }
    if !row.failed() && n > 0 {
        if let Some(limit) = limits.max_tilt {
            // numpy's maximum: NaN when either is NaN
            let tilt = |r: &[f64]| {
                let (a, b) = (r[phi].abs(), r[theta].abs());
                if a.is_nan() || b.is_nan() {
                    nan
                } else {
                    a.max(b)
                }
            };
            let max = np_max(t.rows().map(tilt)).unwrap_or(nan);
            if max > limit {
                let i = t.rows().position(|r| tilt(r) > limit).unwrap_or(0);
                let at = t.row(i)[0];
                let reason = format!(
                    "tilt {} rad > {} rad (first at t = {} s)",
                    g17::fmt_g(max, 4),
                    g17::fmt_g(limit, 6),
                    fmt_f3(at)
                );
                fail(&mut row, "max_tilt", reason, at);
            }
        }
    }
    if !row.failed() {
        if let Some(limit) = limits.max_rmse {
            if row.rmse_pos.is_finite() && row.rmse_pos > limit {
                let reason = format!(
                    "position RMSE {} m > {} m",
                    g17::fmt_g(row.rmse_pos, 4),
                    g17::fmt_g(limit, 6)
                );
                fail(&mut row, "rmse", reason, nan);
            }
        }
    }
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{json, Value};

    #[test]
    fn pairwise_sum_is_numpy_order() {
        // below 8 values: left to right
        assert_eq!(pairwise_sum(&[1.0, 2.0, 3.0]), 6.0);
        assert_eq!(pairwise_sum(&[]), 0.0);
        // exact on integers of any length; the order shows on values that round
        let v: Vec<f64> = (0..1000).map(|i| i as f64).collect();
        assert_eq!(pairwise_sum(&v), 499_500.0);
        let w: Vec<f64> = (0..1000).map(|i| 0.1 * i as f64 + 1e-17).collect();
        let seq: f64 = w.iter().sum();
        assert!((pairwise_sum(&w) - seq).abs() <= 1e-9 * seq);
    }

    #[test]
    fn max_propagates_nan_as_numpy() {
        assert_eq!(np_max([]), None);
        assert_eq!(np_max([-2.0, 1.0]), Some(1.0));
        assert!(np_max([1.0, f64::NAN, 3.0]).unwrap().is_nan());
        assert_eq!(rms_of_squares(&[]), None);
        assert_eq!(rms_of_squares(&[9.0, 16.0]), Some(12.5f64.sqrt()));
    }

    fn header(cols: &[&str]) -> Vec<String> {
        cols.iter().map(|c| c.to_string()).collect()
    }

    fn flat(rows: &[&[f64]]) -> Vec<f64> {
        rows.iter().flat_map(|r| r.iter().copied()).collect()
    }

    fn scenario(start_time: f64, duration: f64) -> Scenario {
        let v = json!({"name": "t", "start_time": start_time, "duration": duration, "step": 1.0});
        Scenario::from_json(&v, "t").unwrap()
    }

    fn json_of(s: &[(String, Figure)]) -> Value {
        Figure::Group(s.to_vec()).to_json()
    }

    #[test]
    fn summarize_follows_the_definitions() {
        let h = header(&[
            "time",
            "plant.z",
            "controller.ref_z",
            "controller.U_p",
            "controller.rotor_saturated",
        ]);
        let d = flat(&[
            &[0.0, 0.0, 1.0, 1.0, 1.0],
            &[1.0, 1.5, 1.0, 1.0, 1.0],
            &[2.0, 1.5, 1.0, 1.0, 0.0],
            &[3.0, 1.0, 1.0, 1.0, 1.0],
        ]);
        let t = Table::new(&h, &d).unwrap();
        let s = json_of(&summarize(&scenario(0.0, 3.0), &t, 0.0, 1500.0, SETTLE));
        // a flight not longer than SETTLE: every row
        assert_eq!(s["metric_window"], json!("t >= 0 s"));
        assert_eq!(s["duration"], json!(3.0));
        assert_eq!(s["rmse"]["z"], json!((1.5f64 / 4.0).sqrt()));
        assert_eq!(s["max_error"]["z"], json!(1.0));
        assert_eq!(s["takeoff_overshoot_z"], json!(0.5));
        // a column the run does not have: null
        assert_eq!(s["rmse"]["x"], Value::Null);
        assert_eq!(s["max_abs_roll"], Value::Null);
        assert_eq!(s["control_effort"]["integral_Up2_N2s"], json!(3.0));
        assert_eq!(s["control_effort"]["rms_U_p"], json!(1.0));
        // the rows after the first, times step * output_every
        assert_eq!(s["saturated_rows"], json!(2));
        assert_eq!(s["saturation_time_s"], json!(2.0));
        assert_eq!(s["saturation_source"], json!("controller.rotor_saturated"));
        assert_eq!(s["non_finite_values"], json!(0));
    }

    #[test]
    fn summary_keys_are_in_summary_json_order() {
        let h = header(&["time", "plant.z"]);
        let d = flat(&[&[0.0, 0.0], &[1.0, 0.0]]);
        let s = summarize(
            &scenario(0.0, 1.0),
            &Table::new(&h, &d).unwrap(),
            0.0,
            1500.0,
            SETTLE,
        );
        let keys: Vec<&str> = s.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys[..6],
            [
                "name",
                "algorithm",
                "step",
                "duration_planned",
                "duration",
                "metric_window"
            ]
        );
        assert_eq!(keys.last(), Some(&"non_finite_values"));
    }

    #[test]
    fn the_do_window_leaves_out_the_jumps() {
        let h = header(&["time", "controller.d_hat_x", "plant.d_x"]);
        let d = flat(&[
            &[49.0, 1.0, 0.0],
            &[50.0, 100.0, 0.0],
            &[51.0, 100.0, 0.0],
            &[52.0, 1.0, 0.0],
            &[53.0, 1.0, 0.0],
        ]);
        let t = Table::new(&h, &d).unwrap();
        let s = json_of(&summarize(&scenario(49.0, 4.0), &t, 0.0, 1500.0, SETTLE));
        assert_eq!(s["rmse_disturbance_estimate"]["x"], json!(1.0));
        // no rotor_saturated column: the omegas at their bounds (none recorded here)
        assert_eq!(s["saturation_source"], json!("omega at 0 or 1500 rad/s"));
        assert_eq!(s["saturated_rows"], json!(0));
    }

    #[test]
    fn an_empty_run_has_its_plan_only() {
        let h = header(&["time"]);
        let s = summarize(
            &scenario(0.0, 3.0),
            &Table::new(&h, &[]).unwrap(),
            0.0,
            1500.0,
            SETTLE,
        );
        let keys: Vec<&str> = s.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys,
            ["name", "algorithm", "step", "duration_planned", "duration"]
        );
        assert_eq!(s[4].1, Figure::Number(0.0));
    }

    #[test]
    fn settle_time_of_short_flights_is_zero() {
        assert_eq!(settle_time(3.0, SETTLE), 0.0);
        assert_eq!(settle_time(10.0, SETTLE), 0.0);
        assert_eq!(settle_time(10.5, SETTLE), 10.0);
        assert_eq!(settle_time(10.5, 1.0), 1.0);
    }

    #[test]
    fn a_table_that_is_no_table_is_refused() {
        let h = header(&["time", "plant.x"]);
        assert!(Table::new(&h, &[0.0, 1.0, 2.0])
            .unwrap_err()
            .contains("whole number"));
        assert!(Table::new(&[], &[]).is_err());
    }

    /// The campaign's columns of a synthetic flight of 10 rows at t = 0 .. 9 s, hovering on the
    /// reference except: x off by `ex[k]`, z off by `ez[k]`, roll `phi[k]`.
    fn flight(ex: &[f64], ez: &[f64], phi: &[f64]) -> (Vec<String>, Vec<f64>) {
        let h = header(
            &["time"]
                .iter()
                .chain(&col::FLIGHT_COLUMNS)
                .copied()
                .collect::<Vec<_>>(),
        );
        let mut d = vec![];
        for k in 0..ex.len() {
            // time, x y z, phi theta, ref_x ref_y ref_z, rotor_saturated
            let (rx, ry, rz) = (0.5 * k as f64, 2.0, 1.0);
            d.extend([
                k as f64,
                rx + ex[k],
                ry,
                rz + ez[k],
                phi[k],
                0.0,
                rx,
                ry,
                rz,
                (k == 0 || k == 7) as i32 as f64,
            ]);
        }
        (h, d)
    }

    fn sc10(settle: f64) -> (Scenario, f64) {
        let v = json!({"name": "f", "duration": 9.0, "step": 1.0});
        (Scenario::from_json(&v, "f").unwrap(), settle)
    }

    #[test]
    fn flight_row_of_a_known_flight() {
        // window t >= 4 s (settle 4): rows 4..9; x errors 0 0 0 0 3 0 in it, z errors 4 there
        let ex = [9.0, 9.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 0.0];
        let ez = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 4.0, 0.0];
        let phi = [0.0, -0.2, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let (h, d) = flight(&ex, &ez, &phi);
        let t = Table::new(&h, &d).unwrap();
        let (sc, settle) = sc10(4.0);
        let r = flight_row(&sc, &t, true, None, settle, &FlightLimits::default()).unwrap();
        // 6 rows in the window: RMSE x = sqrt(9 / 6), z = sqrt(16 / 6), 3-D sqrt(25 / 6)
        assert_eq!(r.rmse, [1.5f64.sqrt(), 0.0, (16.0f64 / 6.0).sqrt()]);
        assert_eq!(r.rmse_pos, (25.0f64 / 6.0).sqrt());
        assert_eq!(r.max_err, [3.0, 0.0, 4.0]);
        assert_eq!(r.max_err_pos, 5.0);
        // roll and pitch over the whole flight (the 9 m of x at t = 0, 1 s are not in the window)
        assert_eq!((r.max_abs_roll, r.max_abs_pitch), (0.2, 0.0));
        // saturated at t = 7 (the first row is not counted): 1 row of 1 s
        assert_eq!(r.saturation_time_s, 1.0);
        assert_eq!(r.t_end, 9.0);
        assert!(r.completed && !r.failed());
        assert!(r.failure_time.is_nan() && r.failure_reason.is_empty());

        // the limits: position error 5 m first past 4.5 m at t = 8 s
        let lim = FlightLimits {
            max_position_error: Some(4.5),
            max_tilt: Some(0.15),
            max_rmse: Some(1.0),
        };
        let r = flight_row(&sc, &t, true, None, settle, &lim).unwrap();
        assert_eq!(r.failure_kind, "max_error");
        assert_eq!(r.failure_time, 8.0);
        assert_eq!(
            r.failure_reason,
            "position error 5 m > 4.5 m (first at t = 8.000 s)"
        );
        // then the tilt: 0.2 rad first past 0.15 rad at t = 1 s (the whole flight)
        let lim = FlightLimits {
            max_position_error: Some(5.0),
            ..lim
        };
        let r = flight_row(&sc, &t, true, None, settle, &lim).unwrap();
        assert_eq!(r.failure_kind, "max_tilt");
        assert_eq!(r.failure_time, 1.0);
        assert_eq!(
            r.failure_reason,
            "tilt 0.2 rad > 0.15 rad (first at t = 1.000 s)"
        );
        // then the RMSE, sqrt(25 / 6) = 2.041 m, with no time
        let lim = FlightLimits {
            max_tilt: None,
            ..lim
        };
        let r = flight_row(&sc, &t, true, None, settle, &lim).unwrap();
        assert_eq!(r.failure_kind, "rmse");
        assert!(r.failure_time.is_nan());
        assert_eq!(r.failure_reason, "position RMSE 2.041 m > 1 m");
        // the whole flight when it is not longer than settle: x's 9 m at t = 0 counts
        let (sc, _) = sc10(4.0);
        let r = flight_row(&sc, &t, true, None, 9.0, &FlightLimits::default()).unwrap();
        assert_eq!(r.max_err[0], 9.0);
        assert_eq!(r.rmse[0], ((81.0f64 * 2.0 + 9.0) / 10.0).sqrt());
    }

    #[test]
    fn flight_row_of_a_failed_run_and_of_no_rows() {
        let (h, _) = flight(&[0.0], &[0.0], &[0.0]);
        let t = Table::new(&h, &[]).unwrap();
        let (sc, settle) = sc10(4.0);
        let e = RunError {
            fmu: Some("plant".into()),
            call: Some("fmi2DoStep(t = 1.25, h = 0.001)".into()),
            status: Some("fmi2Discard".into()),
            time: Some(1.25),
            message: Some("...".into()),
            log: vec![(
                "plant".into(),
                ["a", "b", "c", "d"].map(String::from).to_vec(),
            )],
        };
        let lim = FlightLimits {
            max_position_error: Some(0.1),
            max_tilt: Some(0.1),
            max_rmse: Some(0.1),
        };
        let r = flight_row(&sc, &t, false, Some(&e), settle, &lim).unwrap();
        assert!(r
            .rmse
            .iter()
            .chain([&r.rmse_pos, &r.max_err_pos, &r.max_abs_roll])
            .all(|x| x.is_nan()));
        assert_eq!(
            (r.saturation_time_s, r.t_end, r.completed),
            (0.0, 0.0, false)
        );
        assert_eq!(r.failure_kind, "diverged");
        assert_eq!(r.failure_time, 1.25);
        assert_eq!(
            r.failure_reason,
            "plant: fmi2DoStep returned fmi2Discard at t = 1.25 s (b | c | d)"
        );
        // no rows and no failure: no limit can be checked
        let r = flight_row(&sc, &t, true, None, settle, &lim).unwrap();
        assert!(!r.failed());
        // the columns are required
        let h = header(&["time", "plant.x"]);
        let err = flight_row(&sc, &Table::new(&h, &[]).unwrap(), true, None, settle, &lim);
        assert!(err.unwrap_err().contains("plant.y"));
    }

    #[test]
    fn failure_of_every_kind() {
        let f = failure_of(None);
        assert_eq!(
            (f.kind, f.reason.as_str()),
            ("non_finite", "non-finite value")
        );
        assert!(f.time.is_nan());
        let e = RunError {
            message: Some("non-finite value during stepping: x".into()),
            time: Some(2.0),
            ..RunError::default()
        };
        let f = failure_of(Some(&e));
        assert_eq!(
            (f.kind, f.reason.as_str(), f.time),
            ("non_finite", "non-finite value during stepping: x", 2.0)
        );
        let e = RunError {
            fmu: Some("controller".into()),
            call: Some("fmi3DoStep(...)".into()),
            status: Some("fmi3Discard".into()),
            time: Some(1e-5),
            ..RunError::default()
        };
        let f = failure_of(Some(&e));
        assert_eq!(f.kind, "diverged");
        assert_eq!(
            f.reason,
            "controller: fmi3DoStep returned fmi3Discard at t = 1e-05 s"
        );
        let e = RunError {
            status: Some("fmi2Error".into()),
            ..e
        };
        assert_eq!(failure_of(Some(&e)).kind, "fmu_error");
        let e = RunError {
            status: Some("fmi2Discard".into()),
            call: Some("fmi2SetReal".into()),
            ..e
        };
        assert_eq!(failure_of(Some(&e)).kind, "fmu_error");
    }

    #[test]
    fn tracking_over_a_window() {
        let (h, d) = flight(&[1.0, 1.0, 2.0], &[0.0, 0.0, 0.0], &[0.0, 0.0, 0.0]);
        let t = Table::new(&h, &d).unwrap();
        let tr = tracking(&t, 1.0 - 1e-10);
        assert_eq!(tr.rows, 2);
        assert_eq!(tr.rmse[0], 2.5f64.sqrt());
        assert_eq!(tr.max_abs, [2.0, 0.0, 0.0]);
        assert_eq!(tr.max_error_pos, 2.0);
        let tr = tracking(&t, 5.0);
        assert_eq!(tr.rows, 0);
        assert!(tr.rmse_pos.is_nan());
    }
}
