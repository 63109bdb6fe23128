//! `quadsim_native.metrics`: the figures of merit and the verdict of a flight (crate `master`:
//! [`master::metrics`], [`master::verdict`], the columns of [`master::columns`]) for
//! Python, the code behind `quadsim.metrics`.
//!
//! ```python
//! from quadsim_native import metrics
//! metrics.summarize(columns, data, scenario)                  # summary.json's figures
//! metrics.verdict(columns, data, scenario, ok, error)         # the verdict dict
//! metrics.flight_row(columns, data, scenario, ok, error, settle, max_position_error=0.5)
//! ```
//!
//! `columns` is the run's list of column names (`time` first), `data` its rows (a 2-D float64
//! numpy array, rows x columns: read in place when C-contiguous), `scenario` the normalized
//! scenario (a dict or its JSON text: `master::Scenario::from_json` reads its own keys, the
//! components' sections are not needed), `error` quadsim's structured error (a dict, or
//! None). The computations release the GIL. Each returns what `quadsim.metrics` returned
//! when it computed them in numpy: NaN where numpy gives NaN, None where there is no value.

use master::columns as col;
use master::metrics::{self as m, Figure, FlightLimits, RunError, Table};
use master::verdict::{self as v, EarlyReason, Reason, Verdict};
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyString, PyTuple};

use crate::guarded;

/// The rows argument: a 2-D float64 numpy array (rows x columns), else a TypeError saying
/// what it is.
fn rows_arg<'py>(data: &Bound<'py, PyAny>) -> PyResult<PyReadonlyArray2<'py, f64>> {
    data.extract::<PyReadonlyArray2<'py, f64>>().map_err(|_| {
        let what = match (data.getattr("shape"), data.getattr("dtype")) {
            (Ok(shape), Ok(dtype)) => format!("an array of shape {shape} and dtype {dtype}"),
            _ => format!(
                "a {}",
                data.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ),
        };
        PyTypeError::new_err(format!(
            "data must be a 2-D float64 numpy array (rows x columns), got {what}"
        ))
    })
}

/// The table of `columns` and `data` checked (a column per name, `time` first), and `f` run
/// over it with the GIL released (the rows read in place when C-contiguous, else copied).
fn with_table<T: Send>(
    py: Python<'_>,
    columns: &[String],
    data: &Bound<'_, PyAny>,
    needs: Option<(&[&str], &str)>,
    f: impl FnOnce(&Table) -> T + Send,
) -> PyResult<T> {
    let data = rows_arg(data)?;
    let shape = data.shape();
    if columns.is_empty() {
        return Err(PyValueError::new_err(
            "no columns: the first column is the time",
        ));
    }
    if shape[0] > 0 && shape[1] != columns.len() {
        return Err(PyValueError::new_err(format!(
            "{} columns named, the data has {}",
            columns.len(),
            shape[1]
        )));
    }
    if let Some((names, what)) = needs {
        let missing: Vec<&str> = names
            .iter()
            .filter(|n| !columns.iter().any(|c| c == *n))
            .copied()
            .collect();
        if !missing.is_empty() {
            return Err(PyValueError::new_err(format!(
                "{what} needs the columns {} (not recorded: {})",
                names.join(", "),
                missing.join(", ")
            )));
        }
    }
    let owned: Vec<f64>;
    let flat: &[f64] = if shape[0] == 0 {
        &[]
    } else if data.is_c_contiguous() {
        data.as_slice()?
    } else {
        owned = data.as_array().iter().copied().collect();
        &owned
    };
    let table = Table::new(columns, flat).map_err(PyValueError::new_err)?;
    Ok(py.allow_threads(|| f(&table)))
}

/// The scenario's own keys (not the components' sections, nor its system: the metrics read
/// neither) from a dict or its JSON text, parsed by `master::Scenario::from_json`.
fn scenario_of(obj: &Bound<'_, PyAny>) -> PyResult<master::Scenario> {
    let v = if let Ok(text) = obj.downcast::<PyString>() {
        serde_json::from_str(text.to_str()?)
            .map_err(|e| PyValueError::new_err(format!("bad scenario: invalid JSON: {e}")))?
    } else if let Ok(d) = obj.downcast::<PyDict>() {
        let mut own = serde_json::Map::new();
        for (k, val) in d.iter() {
            if let Ok(k) = k.extract::<String>() {
                if m::reads_key(&k) {
                    let j = crate::convert::to_json(&val, &format!("scenario.{k}"))?;
                    own.insert(k, j);
                }
            }
        }
        serde_json::Value::Object(own)
    } else {
        return Err(PyTypeError::new_err(
            "scenario: a dict (quadsim.load_scenario's) or its JSON text",
        ));
    };
    m::scenario_of_json(&v).map_err(|e| PyValueError::new_err(format!("bad scenario: {e}")))
}

/// A key of the error dict: a string, or None (absent too).
fn text_of(e: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<String>> {
    match e.get_item(key)? {
        None => Ok(None),
        Some(x) if x.is_none() => Ok(None),
        Some(x) => x
            .extract::<String>()
            .map(Some)
            .map_err(|_| PyValueError::new_err(format!("error[{key:?}] must be a string or None"))),
    }
}

/// quadsim's structured error (a dict: fmu, call, status, time, message, log) or None.
fn run_error(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<RunError>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let e = obj
        .downcast::<PyDict>()
        .map_err(|_| PyTypeError::new_err("error: quadsim's structured error (a dict) or None"))?;
    let time = match e.get_item("time")? {
        Some(t) if !t.is_none() => Some(
            t.extract::<f64>()
                .map_err(|_| PyValueError::new_err("error[\"time\"] must be a number or None"))?,
        ),
        _ => None,
    };
    let log = match e.get_item("log")? {
        Some(l) if !l.is_none() => l
            .extract::<std::collections::BTreeMap<String, Vec<String>>>()
            .map_err(|_| {
                PyValueError::new_err("error[\"log\"] must map component names to lists of lines")
            })?
            .into_iter()
            .collect(),
        _ => vec![],
    };
    Ok(Some(RunError {
        fmu: text_of(e, "fmu")?,
        call: text_of(e, "call")?,
        status: text_of(e, "status")?,
        time,
        message: text_of(e, "message")?,
        log,
    }))
}

/// A number argument that must be finite.
fn finite(x: f64, what: &str) -> PyResult<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(PyValueError::new_err(format!(
            "{what} must be a finite number, got {x}"
        )))
    }
}

fn finite_opt(x: Option<f64>, what: &str) -> PyResult<Option<f64>> {
    x.map(|x| finite(x, what)).transpose()
}

fn figure<'py>(py: Python<'py>, f: &Figure) -> PyResult<Bound<'py, PyAny>> {
    Ok(match f {
        Figure::None => py.None().into_bound(py),
        Figure::Number(x) => PyFloat::new(py, *x).into_any(),
        Figure::Count(n) => n.into_pyobject(py)?.into_any(),
        Figure::Text(s) => PyString::new(py, s).into_any(),
        Figure::Group(g) => group(py, g)?.into_any(),
    })
}

fn group<'py>(py: Python<'py>, g: &[(String, Figure)]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in g {
        d.set_item(k, figure(py, v)?)?;
    }
    Ok(d)
}

/// summarize(columns, data, scenario, omega_min=None, omega_max=None, settle=SETTLE): the
/// figures of merit of a run that recorded every output (summary.json's, in its order);
/// `omega_min`, `omega_max`: the controller's rotor speed bounds (default 0 and 1500 rad/s),
/// read for a run without `controller.rotor_saturated`.
#[pyfunction]
#[pyo3(signature = (columns, data, scenario, omega_min=None, omega_max=None, settle=m::SETTLE))]
fn summarize<'py>(
    py: Python<'py>,
    columns: Vec<String>,
    data: &Bound<'py, PyAny>,
    scenario: &Bound<'py, PyAny>,
    omega_min: Option<f64>,
    omega_max: Option<f64>,
    settle: f64,
) -> PyResult<Bound<'py, PyDict>> {
    guarded("metrics.summarize", || {
        let sc = scenario_of(scenario)?;
        let [lo, hi] = col::OMEGA_BOUNDS;
        let lo = finite(omega_min.unwrap_or(lo.1), "omega_min")?;
        let hi = finite(omega_max.unwrap_or(hi.1), "omega_max")?;
        let settle = finite(settle, "settle")?;
        let figures = with_table(py, &columns, data, None, |t| {
            m::summarize(&sc, t, lo, hi, settle)
        })?;
        group(py, &figures)
    })
}

fn opt_float(py: Python<'_>, rows: usize, x: f64) -> PyObject {
    if rows == 0 {
        py.None()
    } else {
        PyFloat::new(py, x).into_any().unbind()
    }
}

/// tracking(columns, data, scenario, settle=SETTLE): the true position against the reference
/// the controller used over t >= start + settle (the whole flight when it is not longer):
/// dict rmse (per axis), max_error (per axis), rmse_pos, max_error_pos (None with no rows).
#[pyfunction]
#[pyo3(signature = (columns, data, scenario, settle=m::SETTLE))]
fn tracking<'py>(
    py: Python<'py>,
    columns: Vec<String>,
    data: &Bound<'py, PyAny>,
    scenario: &Bound<'py, PyAny>,
    settle: f64,
) -> PyResult<Bound<'py, PyDict>> {
    guarded("metrics.tracking", || {
        let sc = scenario_of(scenario)?;
        let settle = finite(settle, "settle")?;
        let from = sc.start_time + m::settle_time(sc.duration, settle);
        let needs = Some((&col::TRACKING_COLUMNS[..], "tracking"));
        let tr = with_table(py, &columns, data, needs, |t| m::tracking(t, from))?;
        let out = PyDict::new(py);
        let (rmse, max) = (PyDict::new(py), PyDict::new(py));
        for (i, a) in col::AXES.iter().enumerate() {
            rmse.set_item(a, opt_float(py, tr.rows, tr.rmse[i]))?;
            max.set_item(a, opt_float(py, tr.rows, tr.max_abs[i]))?;
        }
        out.set_item("rmse", rmse)?;
        out.set_item("max_error", max)?;
        out.set_item("rmse_pos", opt_float(py, tr.rows, tr.rmse_pos))?;
        out.set_item("max_error_pos", opt_float(py, tr.rows, tr.max_error_pos))?;
        Ok(out)
    })
}

/// flight_row(columns, data, scenario, ok, error=None, settle=SETTLE, max_position_error=None,
/// max_tilt=None, max_rmse=None): a campaign flight's table row (docs/campaigns.md) of a run
/// that recorded at least FLIGHT_COLUMNS: the tracking errors over the window (no value:
/// NaN), roll, pitch and saturation over the whole flight, and whether and why it failed.
#[pyfunction]
#[pyo3(signature = (columns, data, scenario, ok, error=None, settle=m::SETTLE,
                    max_position_error=None, max_tilt=None, max_rmse=None))]
#[allow(clippy::too_many_arguments)]
fn flight_row<'py>(
    py: Python<'py>,
    columns: Vec<String>,
    data: &Bound<'py, PyAny>,
    scenario: &Bound<'py, PyAny>,
    ok: bool,
    error: Option<&Bound<'py, PyAny>>,
    settle: f64,
    max_position_error: Option<f64>,
    max_tilt: Option<f64>,
    max_rmse: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded("metrics.flight_row", || {
        let sc = scenario_of(scenario)?;
        let error = run_error(error)?;
        let settle = finite(settle, "settle")?;
        let limits = FlightLimits {
            max_position_error: finite_opt(max_position_error, "max_position_error")?,
            max_tilt: finite_opt(max_tilt, "max_tilt")?,
            max_rmse: finite_opt(max_rmse, "max_rmse")?,
        };
        let needs = Some((&col::FLIGHT_COLUMNS[..], "flight_row"));
        let row = with_table(py, &columns, data, needs, |t| {
            m::flight_row(&sc, t, ok, error.as_ref(), settle, &limits)
        })?
        .map_err(PyValueError::new_err)?;
        let out = PyDict::new(py);
        for (k, x) in row.numbers() {
            out.set_item(k, x)?;
        }
        out.set_item("completed", row.completed)?;
        out.set_item("failed", row.failed())?;
        out.set_item("failure_kind", row.failure_kind)?;
        out.set_item("failure_reason", &row.failure_reason)?;
        out.set_item("failure_time", row.failure_time)?;
        Ok(out)
    })
}

/// failure_of(error): (kind, one-line reason, time) of a failed run from quadsim's
/// structured error (None: none given): kind diverged (a step the FMU discarded), non_finite
/// or fmu_error.
#[pyfunction]
#[pyo3(signature = (error=None))]
fn failure_of<'py>(
    py: Python<'py>,
    error: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyTuple>> {
    guarded("metrics.failure_of", || {
        let e = run_error(error)?;
        let f = m::failure_of(e.as_ref());
        PyTuple::new(
            py,
            [
                PyString::new(py, f.kind).into_any(),
                PyString::new(py, &f.reason).into_any(),
                PyFloat::new(py, f.time).into_any(),
            ],
        )
    })
}

fn verdict_dict<'py>(py: Python<'py>, v: &Verdict) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("status", v.status())?;
    out.set_item("window_start", v.window_start)?;
    out.set_item("window_rows", v.window_rows)?;
    let checks = PyDict::new(py);
    for c in &v.checks {
        let d = PyDict::new(py);
        d.set_item("value", c.value)?;
        d.set_item("limit", c.limit)?;
        d.set_item("ok", c.ok)?;
        checks.set_item(c.kind, d)?;
    }
    out.set_item("checks", checks)?;
    let reasons = PyList::empty(py);
    for r in v.reasons() {
        let d = PyDict::new(py);
        d.set_item("kind", r.kind())?;
        match r {
            Reason::Early(e) => {
                d.set_item("fmu", &e.fmu)?;
                d.set_item("call", &e.call)?;
                d.set_item("status", &e.status)?;
                d.set_item("time", e.time)?;
            }
            Reason::Missing(cols) => d.set_item("columns", cols)?,
            Reason::Limit(c) => {
                d.set_item("value", c.value)?;
                d.set_item("limit", c.limit)?;
            }
        }
        d.set_item("message", r.message())?;
        reasons.append(d)?;
    }
    out.set_item("reasons", reasons)?;
    Ok(out)
}

/// verdict(columns, data, scenario, ok=True, error=None): tracked or failed, and why
/// (docs/scenario-format.md "limits and the verdict"): a run that ended early (not `ok`;
/// `error`: quadsim's structured error) fails with one reason, divergence or fmu_error;
/// else the scenario's limits over t >= start_time + limits.after: dict status,
/// window_start, window_rows, checks, reasons.
#[pyfunction]
#[pyo3(signature = (columns, data, scenario, ok=true, error=None))]
fn verdict<'py>(
    py: Python<'py>,
    columns: Vec<String>,
    data: &Bound<'py, PyAny>,
    scenario: &Bound<'py, PyAny>,
    ok: bool,
    error: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guarded("metrics.verdict", || {
        let sc = scenario_of(scenario)?;
        let early = if ok {
            None
        } else {
            Some(EarlyReason::of_error(
                &run_error(error)?.unwrap_or_default(),
            ))
        };
        let v = with_table(py, &columns, data, None, |t| v::verdict(&sc, t, early))?;
        verdict_dict(py, &v)
    })
}

/// verdict_line(verdict): `tracked` or `FAILED: kind: message; ...` of a verdict dict.
#[pyfunction]
fn verdict_line(verdict: &Bound<'_, PyAny>) -> PyResult<String> {
    guarded("metrics.verdict_line", || {
        let status = verdict.get_item("status")?;
        let tracked = status.extract::<String>().is_ok_and(|s| s == "tracked");
        let mut reasons = vec![];
        if !tracked {
            for r in verdict.get_item("reasons")?.try_iter()? {
                let r = r?;
                reasons.push((
                    r.get_item("kind")?.str()?.to_string(),
                    r.get_item("message")?.str()?.to_string(),
                ));
            }
        }
        Ok(v::verdict_line(tracked, reasons))
    })
}

/// settle_time(duration, settle=SETTLE): the take-off left out of the figures, `settle`, or 0
/// for a flight not longer than it.
#[pyfunction]
#[pyo3(signature = (duration, settle=m::SETTLE))]
fn settle_time(duration: f64, settle: f64) -> PyResult<f64> {
    guarded("metrics.settle_time", || {
        Ok(m::settle_time(duration, settle))
    })
}

/// Add the submodule `metrics` (its functions and the constants of `master::columns`,
/// `master::metrics` and `master::verdict`) to the module `parent`.
pub fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = parent.py();
    let s = PyModule::new(py, "quadsim_native.metrics")?;
    s.add(
        "__doc__",
        "The figures of merit and the verdict of a flight (crate master), for quadsim.metrics.",
    )?;
    s.add_function(wrap_pyfunction!(summarize, &s)?)?;
    s.add_function(wrap_pyfunction!(tracking, &s)?)?;
    s.add_function(wrap_pyfunction!(flight_row, &s)?)?;
    s.add_function(wrap_pyfunction!(failure_of, &s)?)?;
    s.add_function(wrap_pyfunction!(verdict, &s)?)?;
    s.add_function(wrap_pyfunction!(verdict_line, &s)?)?;
    s.add_function(wrap_pyfunction!(settle_time, &s)?)?;
    s.add("SETTLE", m::SETTLE)?;
    s.add("JUMPS", PyTuple::new(py, m::JUMPS)?)?;
    s.add("JUMP_EXCLUDE", m::JUMP_EXCLUDE)?;
    s.add("AXES", PyTuple::new(py, col::AXES)?)?;
    s.add("ANGLES", PyTuple::new(py, col::ANGLES)?)?;
    let est = PyDict::new(py);
    for (k, truth, _, _) in col::ESTIMATES {
        est.set_item(k, truth)?;
    }
    s.add("ESTIMATES", est)?;
    s.add(
        "DISTURBANCES",
        PyTuple::new(py, col::DISTURBANCES.map(|d| d.0))?,
    )?;
    s.add("FLIGHT_COLUMNS", PyList::new(py, col::FLIGHT_COLUMNS)?)?;
    s.add("VERDICT_COLUMNS", PyTuple::new(py, col::VERDICT_COLUMNS)?)?;
    s.add("TRACKING_COLUMNS", PyTuple::new(py, col::TRACKING_COLUMNS)?)?;
    // the component whose start values bound the rotor speeds, and those parameters
    s.add("BOUNDS_COMPONENT", col::CONTROLLER)?;
    s.add(
        "OMEGA_BOUNDS",
        PyTuple::new(py, col::OMEGA_BOUNDS.map(|(n, _)| n))?,
    )?;
    let lim = PyDict::new(py);
    for (k, what, unit) in v::LIMIT_MESSAGES {
        lim.set_item(k, (what, unit))?;
    }
    s.add("LIMIT_MESSAGES", lim)?;
    parent.add("metrics", &s)?;
    // (`import quadsim_native.metrics` finds it too)
    py.import("sys")?
        .getattr("modules")?
        .set_item("quadsim_native.metrics", &s)
}
