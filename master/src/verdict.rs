//! The verdict of a flight against its scenario's limits (docs/scenario-format.md "limits and
//! the verdict"), written once: summary.json's `"verdict"` of both masters (the Rust master's
//! [`Run::verdict`], and the fmpy master's and the native engine's through
//! `quadsim_native.metrics.verdict`) and the one line both print.

use serde_json::{json, Value};

use crate::columns as col;
use crate::metrics::{discarded_step, tracking, RunError, Table};
use crate::{g17, Failure, Run, Scenario};

/// The limits, in the order they are checked and reported: (the key in the scenario's
/// `limits`, what the message calls it, its unit).
pub const LIMIT_MESSAGES: [(&str, &str, &str); 4] = [
    ("max_position_error", "position error", "m"),
    ("max_rmse", "position RMSE", "m"),
    (
        "max_saturation_fraction",
        "saturated fraction of the rows",
        "",
    ),
    ("max_tilt", "tilt", "rad"),
];

/// One checked limit of the verdict.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The limit's key in the scenario's `limits`.
    pub kind: &'static str,
    pub value: f64,
    pub limit: f64,
    pub ok: bool,
}

impl Check {
    /// "position error 4.1 m > 1 m".
    pub fn message(&self) -> String {
        let (_, what, unit) = LIMIT_MESSAGES
            .iter()
            .find(|l| l.0 == self.kind)
            .copied()
            .unwrap_or((self.kind, self.kind, ""));
        let u = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        format!(
            "{what} {}{u} > {}{u}",
            g17::fmt_g(self.value, 4),
            g17::fmt_g(self.limit, 6)
        )
    }
}

/// The one reason of a run that ended early.
#[derive(Clone, Debug, PartialEq)]
pub struct EarlyReason {
    /// `divergence` (a step the FMU discarded, or a non-finite value) or `fmu_error`.
    pub kind: &'static str,
    pub fmu: Option<String>,
    pub call: Option<String>,
    pub status: Option<String>,
    pub time: Option<f64>,
    pub message: String,
}

impl EarlyReason {
    /// From quadsim's structured error (summary.json's `"error"`: the fmpy master's, the
    /// native engine's): no `fmu` (a non-finite value) or a discarded step is a divergence.
    pub fn of_error(e: &RunError) -> EarlyReason {
        let call = e.call.clone().unwrap_or_default();
        let diverged = e.fmu.is_none() || discarded_step(e.status.as_deref(), &call);
        EarlyReason {
            kind: if diverged { "divergence" } else { "fmu_error" },
            fmu: e.fmu.clone(),
            call: (!call.is_empty()).then_some(call),
            status: e.status.clone(),
            time: e.time,
            message: e.message.clone().unwrap_or_default(),
        }
    }

    /// From the Rust master's record of the failed call (its own message).
    pub fn of_failure(f: &Failure) -> EarlyReason {
        let diverged =
            f.status == "non-finite value" || discarded_step(Some(f.status.as_str()), &f.call);
        EarlyReason {
            kind: if diverged { "divergence" } else { "fmu_error" },
            fmu: Some(f.fmu.clone()),
            call: Some(f.call.clone()),
            status: Some(f.status.clone()),
            time: Some(f.time),
            message: format!(
                "{} {} returned {} at t = {} s",
                f.fmu, f.call, f.status, f.time
            ),
        }
    }
}

/// Tracked or failed, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Start of the window: `start_time + after` (`start_time` for a flight not longer).
    pub window_start: f64,
    /// Rows in the window.
    pub window_rows: usize,
    /// The run ended early: its one reason; the limits were not checked.
    pub early: Option<EarlyReason>,
    /// The columns the limits read that the flight does not have (a system whose components
    /// are not `plant` and `controller`): the limits were not checked.
    pub missing: Vec<String>,
    /// Every checked limit, in [`LIMIT_MESSAGES`]' order.
    pub checks: Vec<Check>,
}

/// One reason of a failed verdict.
#[derive(Clone, Debug, PartialEq)]
pub enum Reason<'v> {
    Early(&'v EarlyReason),
    Missing(&'v [String]),
    Limit(&'v Check),
}

impl Reason<'_> {
    pub fn kind(&self) -> &str {
        match self {
            Reason::Early(e) => e.kind,
            Reason::Missing(_) => "missing_columns",
            Reason::Limit(c) => c.kind,
        }
    }

    pub fn message(&self) -> String {
        match self {
            Reason::Early(e) => e.message.clone(),
            Reason::Missing(m) => format!(
                "the tracking columns {} are missing (the limits read {}): not checked",
                m.join(", "),
                col::TRACKING_COLUMNS.join(" ")
            ),
            Reason::Limit(c) => c.message(),
        }
    }
}

/// The verdict of a flight of `sc` over its rows `t`: `early` (the reason of a run that ended
/// early) fails it; else the limits over `t >= start_time + after` (every row when the flight
/// is not longer than `after`): the max and the RMS of the 3-D position error's norm, the
/// fraction of the rows with [`col::ROTOR_SATURATED`] > 0.5 (when recorded), the max of the
/// tilt max(|roll|, |pitch|) (when [`col::ROLL`] and [`col::PITCH`] are recorded).
pub fn verdict(sc: &Scenario, t: &Table, early: Option<EarlyReason>) -> Verdict {
    let lim = sc.limits;
    let after = if sc.duration > lim.after {
        lim.after
    } else {
        0.0
    };
    let start = sc.start_time + after;
    let mut v = Verdict {
        window_start: start,
        window_rows: 0,
        early,
        missing: vec![],
        checks: vec![],
    };
    if v.early.is_some() {
        return v;
    }
    v.missing = t.missing(&col::TRACKING_COLUMNS);
    if !v.missing.is_empty() {
        return v;
    }
    let tr = tracking(t, start);
    v.window_rows = tr.rows;
    if tr.rows == 0 {
        return v;
    }
    let n = tr.rows as f64;
    let saturated = t.col(col::ROTOR_SATURATED).map(|j| {
        (0..t.nrows())
            .map(|i| t.row(i))
            .filter(|r| r[0] >= start - crate::metrics::TIME_TOLERANCE && r[j] > 0.5)
            .count() as f64
            / n
    });
    // the tilt, max(|roll|, |pitch|), over the window
    let tilt = match (t.col(col::ROLL), t.col(col::PITCH)) {
        (Some(p), Some(q)) => Some(
            (0..t.nrows())
                .map(|i| t.row(i))
                .filter(|r| r[0] >= start - crate::metrics::TIME_TOLERANCE)
                .map(|r| r[p].abs().max(r[q].abs()))
                .fold(0.0, f64::max),
        ),
        _ => None,
    };
    let values = [
        (lim.max_position_error, Some(tr.max_error_pos)),
        (lim.max_rmse, Some(tr.rmse_pos)),
        (lim.max_saturation_fraction, saturated),
        (lim.max_tilt, tilt),
    ];
    for ((kind, _, _), (limit, value)) in LIMIT_MESSAGES.iter().zip(values) {
        if let (Some(limit), Some(value)) = (limit, value) {
            v.checks.push(Check {
                kind,
                value,
                limit,
                ok: value <= limit,
            });
        }
    }
    v
}

/// `value` as summary.json writes it (a non-finite number: null).
fn num(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// One line: `tracked` or `FAILED: kind: message; kind: message` of `reasons`.
pub fn verdict_line<K: AsRef<str>, M: AsRef<str>>(
    tracked: bool,
    reasons: impl IntoIterator<Item = (K, M)>,
) -> String {
    if tracked {
        return "tracked".into();
    }
    let parts: Vec<String> = reasons
        .into_iter()
        .map(|(k, m)| format!("{}: {}", k.as_ref(), m.as_ref()))
        .collect();
    format!("FAILED: {}", parts.join("; "))
}

impl Verdict {
    pub fn tracked(&self) -> bool {
        self.early.is_none() && self.missing.is_empty() && self.checks.iter().all(|c| c.ok)
    }

    /// "tracked" or "failed".
    pub fn status(&self) -> &'static str {
        if self.tracked() {
            "tracked"
        } else {
            "failed"
        }
    }

    /// The failing limits.
    pub fn failing(&self) -> impl Iterator<Item = &Check> {
        self.checks.iter().filter(|c| !c.ok)
    }

    /// The reasons, in summary.json's order: the early end, the missing columns, the failing
    /// limits.
    pub fn reasons(&self) -> Vec<Reason<'_>> {
        let mut r: Vec<Reason<'_>> = self.early.iter().map(Reason::Early).collect();
        if !self.missing.is_empty() {
            r.push(Reason::Missing(&self.missing));
        }
        r.extend(self.failing().map(Reason::Limit));
        r
    }

    /// "the tracking columns ... are missing ..." when some are.
    pub fn missing_message(&self) -> Option<String> {
        (!self.missing.is_empty()).then(|| Reason::Missing(&self.missing).message())
    }

    /// `tracked` or `FAILED: kind: message; ...`.
    pub fn line(&self) -> String {
        verdict_line(
            self.tracked(),
            self.reasons()
                .iter()
                .map(|r| (r.kind().to_string(), r.message())),
        )
    }

    /// `"verdict"` of summary.json.
    pub fn to_json(&self) -> Value {
        let reasons: Vec<Value> = self
            .reasons()
            .iter()
            .map(|r| match r {
                Reason::Early(e) => json!({
                    "kind": e.kind,
                    "fmu": e.fmu,
                    "call": e.call,
                    "status": e.status,
                    "time": e.time.map_or(Value::Null, num),
                    "message": e.message,
                }),
                Reason::Missing(m) => json!({
                    "kind": "missing_columns",
                    "columns": m,
                    "message": r.message(),
                }),
                Reason::Limit(c) => json!({
                    "kind": c.kind,
                    "value": num(c.value),
                    "limit": c.limit,
                    "message": c.message(),
                }),
            })
            .collect();
        let checks: serde_json::Map<String, Value> = self
            .checks
            .iter()
            .map(|c| {
                (
                    c.kind.to_string(),
                    json!({"value": num(c.value), "limit": c.limit, "ok": c.ok}),
                )
            })
            .collect();
        json!({
            "status": self.status(),
            "window_start": self.window_start,
            "window_rows": self.window_rows,
            "checks": checks,
            "reasons": reasons,
        })
    }
}

impl Run {
    /// The run's rows as a [`Table`].
    pub fn table(&self) -> Table<'_> {
        Table::new(&self.header, &self.data).expect("a run's rows are whole rows of its header")
    }

    /// The verdict of the run against its scenario's limits.
    pub fn verdict(&self) -> Verdict {
        let early = self.failure.as_ref().map(EarlyReason::of_failure);
        verdict(&self.scenario, &self.table(), early)
    }

    /// Tracking errors over the rows with `time >= t_from` (within 1e-9 s).
    pub fn tracking(&self, t_from: f64) -> crate::metrics::Tracking {
        tracking(&self.table(), t_from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(text: &str) -> Scenario {
        Scenario::from_json_str(text, "v").unwrap()
    }

    /// Rows at t = 0 .. 4 s: x off the reference by `ex`, rotor_saturated `sat`.
    fn table(ex: &[f64], sat: &[f64]) -> (Vec<String>, Vec<f64>) {
        let header: Vec<String> = col::VERDICT_COLUMNS.iter().map(|c| c.to_string()).collect();
        let mut d = vec![];
        for (k, (&e, &s)) in ex.iter().zip(sat).enumerate() {
            d.extend([k as f64, 1.0 + e, 2.0, 3.0, 1.0, 2.0, 3.0, s]);
        }
        (header, d)
    }

    #[test]
    fn a_verdict_against_known_errors() {
        // after = 2 s of a 4 s flight: rows t = 2, 3, 4 with x errors 0.5, -0.25, 0 (a row at
        // 2 - 1e-10 s is in the window)
        let (h, mut d) = table(&[5.0, 5.0, 0.5, -0.25, 0.0], &[1.0, 1.0, 0.0, 0.0, 0.0]);
        d[16] = 2.0 - 1e-10;
        let sc = scenario(r#"{"duration": 4.0, "step": 1.0}"#);
        let v = verdict(&sc, &Table::new(&h, &d).unwrap(), None);
        assert_eq!((v.window_start, v.window_rows), (2.0, 3));
        let kinds: Vec<_> = v.checks.iter().map(|c| c.kind).collect();
        assert_eq!(
            kinds,
            ["max_position_error", "max_rmse", "max_saturation_fraction"]
        );
        assert_eq!(v.checks[0].value, 0.5);
        assert_eq!(v.checks[1].value, (0.3125f64 / 3.0).sqrt());
        assert_eq!(v.checks[2].value, 0.0);
        assert!(v.tracked() && v.line() == "tracked");

        // tighter limits: every check fails, in the table's order
        let sc = scenario(
            r#"{"duration": 4.0, "step": 1.0, "limits": {"after": 1.0, "max_position_error": 0.35,
                "max_rmse": 0.1, "max_saturation_fraction": 0.2}}"#,
        );
        let v = verdict(&sc, &Table::new(&h, &d).unwrap(), None);
        assert_eq!((v.window_start, v.window_rows), (1.0, 4));
        assert_eq!(v.checks[0].value, 5.0);
        assert_eq!(v.checks[1].value, (25.3125f64 / 4.0).sqrt());
        assert_eq!(v.checks[2].value, 0.25);
        assert_eq!(v.status(), "failed");
        assert_eq!(
            v.line(),
            format!(
                "FAILED: max_position_error: position error 5 m > 0.35 m; max_rmse: position \
                 RMSE 2.516 m > 0.1 m; max_saturation_fraction: saturated fraction of the rows \
                 0.25 > 0.2"
            )
        );
        let j = v.to_json();
        assert_eq!(j["reasons"][2]["kind"], "max_saturation_fraction");
        assert_eq!(j["checks"]["max_rmse"]["ok"], false);

        // a flight not longer than `after`: every row
        let sc = scenario(r#"{"duration": 4.0, "step": 1.0, "limits": {"after": 4.0}}"#);
        let v = verdict(&sc, &Table::new(&h, &d).unwrap(), None);
        assert_eq!((v.window_start, v.window_rows), (0.0, 5));
        // no row in the window: nothing checked, tracked
        let v = verdict(&sc, &Table::new(&h, &[]).unwrap(), None);
        assert!(v.checks.is_empty() && v.tracked());
    }

    #[test]
    fn an_early_end_and_missing_columns() {
        let sc = scenario(r#"{"duration": 4.0, "step": 1.0}"#);
        let (h, d) = table(&[0.0], &[0.0]);
        let e = RunError {
            fmu: Some("plant".into()),
            call: Some("fmi2DoStep(...)".into()),
            status: Some("fmi2Discard".into()),
            time: Some(0.5),
            message: Some("plant (QuadrotorPlant): ...".into()),
            log: vec![],
        };
        let v = verdict(
            &sc,
            &Table::new(&h, &d).unwrap(),
            Some(EarlyReason::of_error(&e)),
        );
        assert_eq!(v.early.as_ref().unwrap().kind, "divergence");
        assert!(v.checks.is_empty() && v.window_rows == 0);
        assert_eq!(v.line(), "FAILED: divergence: plant (QuadrotorPlant): ...");
        let j = v.to_json();
        assert_eq!(j["reasons"][0]["call"], "fmi2DoStep(...)");
        assert_eq!(j["reasons"][0]["time"], 0.5);
        // a non-finite value (no fmu) diverges; another status or call is an FMU error
        let nf = RunError::default();
        let r = EarlyReason::of_error(&nf);
        assert_eq!(
            (r.kind, r.call.clone(), r.message.as_str()),
            ("divergence", None, "")
        );
        let err = RunError {
            status: Some("fmi2Error".into()),
            ..e.clone()
        };
        assert_eq!(EarlyReason::of_error(&err).kind, "fmu_error");

        // a system of other names: the limits' columns missing
        let h: Vec<String> = ["time", "quad.x"].map(String::from).to_vec();
        let v = verdict(&sc, &Table::new(&h, &[0.0, 1.0]).unwrap(), None);
        assert_eq!(v.missing.len(), 6);
        assert_eq!(v.reasons()[0].kind(), "missing_columns");
        assert!(v
            .line()
            .starts_with("FAILED: missing_columns: the tracking columns plant.x,"));
    }

    #[test]
    fn the_tilt_limit_is_checked_when_given_and_recorded() {
        // rows t = 0 .. 4 s on the reference, roll 0.1 -0.3 0.2 0 0.05, pitch 0.2 0 -0.4 0 0
        let mut h: Vec<String> = col::VERDICT_COLUMNS.iter().map(|c| c.to_string()).collect();
        h.extend([col::ROLL, col::PITCH].map(String::from));
        let (roll, pitch) = ([0.1, -0.3, 0.2, 0.0, 0.05], [0.2, 0.0, -0.4, 0.0, 0.0]);
        let mut d = vec![];
        for k in 0..5 {
            d.extend([
                k as f64, 1.0, 2.0, 3.0, 1.0, 2.0, 3.0, 0.0, roll[k], pitch[k],
            ]);
        }
        let t = Table::new(&h, &d).unwrap();
        // not checked by default
        let sc = scenario(r#"{"duration": 4.0, "step": 1.0, "limits": {"after": 1.0}}"#);
        assert!(verdict(&sc, &t, None)
            .checks
            .iter()
            .all(|c| c.kind != "max_tilt"));
        assert!(sc.limits.to_json().get("max_tilt").is_none());
        // window t >= 1 s: max(|roll|, |pitch|) = 0.4 (the pitch at 2 s)
        let sc = scenario(
            r#"{"duration": 4.0, "step": 1.0, "limits": {"after": 1.0, "max_tilt": 0.35}}"#,
        );
        let v = verdict(&sc, &t, None);
        let c = v.checks.iter().find(|c| c.kind == "max_tilt").unwrap();
        assert_eq!((c.value, c.limit, c.ok), (0.4, 0.35, false));
        assert!(
            v.line().ends_with("max_tilt: tilt 0.4 rad > 0.35 rad"),
            "{}",
            v.line()
        );
        assert_eq!(sc.limits.to_json()["max_tilt"], json!(0.35));
        // without the attitude columns: not checked
        let (h2, d2) = table(&[0.0; 5], &[0.0; 5]);
        assert!(verdict(&sc, &Table::new(&h2, &d2).unwrap(), None).tracked());
        // refused when not > 0
        let e = Scenario::from_json_str(r#"{"limits": {"max_tilt": 0}}"#, "v").unwrap_err();
        assert!(
            e.message().contains("limits.max_tilt must be > 0"),
            "{}",
            e.message()
        );
    }

    #[test]
    fn a_line_of_any_reasons() {
        assert_eq!(verdict_line(true, [("a", "b")]), "tracked");
        assert_eq!(
            verdict_line(false, [("a", "b"), ("c", "d")]),
            "FAILED: a: b; c: d"
        );
    }
}
