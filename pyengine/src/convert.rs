//! Python <-> Rust: a scenario dict to JSON (numbers exactly: a float stays the same double),
//! and a flight to the result dict, its error and log written as the fmpy master writes
//! them (`quadsim.master.Session.fly`, `quadsim.fmu.Logger`).

use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::{Map, Number, Value};

use master::{Clock, Message, Run, Typed};

use crate::engine::Flight;

/// A JSON value of a Python object made of dicts (str keys), lists, tuples, str, int, float,
/// bool and None.
pub fn to_json(obj: &Bound<'_, PyAny>, at: &str) -> PyResult<Value> {
    let bad = |what: String| PyValueError::new_err(format!("bad scenario: {at}: {what}"));
    if obj.is_none() {
        Ok(Value::Null)
    } else if let Ok(b) = obj.downcast::<PyBool>() {
        Ok(Value::Bool(b.is_true()))
    } else if let Ok(i) = obj.downcast::<PyInt>() {
        if let Ok(v) = i.extract::<i64>() {
            Ok(Value::from(v))
        } else if let Ok(v) = i.extract::<u64>() {
            Ok(Value::from(v))
        } else {
            Err(bad(format!("the integer {i} is out of range")))
        }
    } else if let Ok(f) = obj.downcast::<PyFloat>() {
        let x = f.value();
        Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| bad(format!("{x} is not a finite number")))
    } else if let Ok(s) = obj.downcast::<PyString>() {
        Ok(Value::String(s.to_str()?.to_string()))
    } else if let Ok(d) = obj.downcast::<PyDict>() {
        let mut m = Map::new();
        for (k, v) in d.iter() {
            let key = k
                .downcast::<PyString>()
                .map_err(|_| {
                    bad(format!(
                        "a key {} is not a string",
                        k.repr().map(|r| r.to_string()).unwrap_or_default()
                    ))
                })?
                .to_str()?
                .to_string();
            let val = to_json(&v, &format!("{at}.{key}"))?;
            m.insert(key, val);
        }
        Ok(Value::Object(m))
    } else if obj.downcast::<PyList>().is_ok() || obj.downcast::<PyTuple>().is_ok() {
        let mut out = vec![];
        for (i, v) in obj.try_iter()?.enumerate() {
            out.push(to_json(&v?, &format!("{at}[{i}]"))?);
        }
        Ok(Value::Array(out))
    } else if let Ok(x) = obj.extract::<f64>() {
        // numpy scalars and other numbers
        Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| bad(format!("{x} is not a finite number")))
    } else {
        let t = obj
            .get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default();
        Err(bad(format!("a value of type {t} is not JSON")))
    }
}

/// Python's `repr` of a float (`0.001`, `1e-05`, `3.0`, `nan`): the fmpy master's messages
/// use it.
fn repr(py: Python<'_>, x: f64) -> PyResult<String> {
    Ok(PyFloat::new(py, x).repr()?.to_string())
}

/// A message as `quadsim.fmu.Logger` writes it: `[status] category: message`. Under FMI
/// 2.0 the fmi crate hands over the level, not the status nor the category: with logging off
/// our FMUs (crate fmi-cs) deliver warnings, discards and errors, each in its status's
/// category. Under FMI 3.0 it hands over the category, and the status follows from it.
fn py_line(m: &Message) -> String {
    if let Some(cat) = &m.category {
        let status = match (cat.as_str(), m.level) {
            ("logStatusWarning", _) => "fmi3Warning",
            ("logStatusDiscard", _) => "fmi3Discard",
            ("logStatusError", _) => "fmi3Error",
            (_, log::Level::Warn) => "fmi3Warning",
            (_, log::Level::Error) => "fmi3Error",
            _ => "fmi3OK",
        };
        return format!("[{status}] {cat}: {}", m.text);
    }
    let (status, category) = match m.level {
        log::Level::Warn => ("fmi2Warning", "logStatusWarning"),
        log::Level::Trace => ("fmi2Discard", "logStatusDiscard"),
        log::Level::Error => ("fmi2Error", "logStatusError"),
        log::Level::Info | log::Level::Debug => ("fmi2OK", "logAll"),
    };
    format!("[{status}] {category}: {}", m.text)
}

/// Where the flight stopped, as the fmpy master tells it: the phase, the time `t_now` (the
/// start of the step under way) and the steps done.
struct Stop {
    phase: &'static str,
    t_now: f64,
    /// The step under way (None: initialization).
    k: Option<u64>,
}

fn stop_of(run: &Run) -> Stop {
    let sc = &run.scenario;
    let point = |k: u64| sc.clock.point(sc.start_time, sc.step, k);
    let init = Stop {
        phase: "initialization",
        t_now: sc.start_time,
        k: None,
    };
    if !run.initialized {
        return init;
    }
    match run.record_failed_at {
        Some(0) => init,
        Some(n) => Stop {
            phase: "stepping",
            t_now: point(n - 1),
            k: Some(n - 1),
        },
        None if run.steps >= run.steps_planned => Stop {
            phase: "stepping",
            t_now: point(run.steps),
            k: None,
        },
        None => Stop {
            phase: "stepping",
            t_now: point(run.steps),
            k: Some(run.steps),
        },
    }
}

fn typed_kind(t: &Typed) -> &'static str {
    match t {
        Typed::Real(_) => "Real",
        Typed::Integer(_) => "Integer",
        Typed::Boolean(_) => "Boolean",
    }
}

/// The failed call as the fmpy master names it: `(call, detail)`.
fn py_call(
    py: Python<'_>,
    run: &Run,
    side: usize,
    call: &str,
    stop: &Stop,
) -> PyResult<(String, String)> {
    let sc = &run.scenario;
    let name: String = call
        .chars()
        .take_while(|c| *c != '(' && *c != ' ')
        .collect();
    Ok(match name.as_str() {
        "fmi2SetupExperiment" => (
            name,
            format!(
                "(start={}, stop={})",
                repr(py, sc.start_time)?,
                repr(py, sc.start_time + sc.duration)?
            ),
        ),
        "fmi2Set" => {
            // one start value (the native loop sets them one by one); the fmpy master sets
            // them batched per type and names the batch
            let kind = ["Real", "Integer", "Boolean"]
                .into_iter()
                .find(|k| call.contains(&format!("value = {k}(")))
                .unwrap_or("Real");
            let names: Vec<&str> = run.start_values[side]
                .iter()
                .filter(|(_, t)| typed_kind(t) == kind)
                .map(|(n, _)| n.as_str())
                .collect();
            (format!("fmi2Set{kind}"), format!("({})", names.join(", ")))
        }
        "fmi2EnterInitializationMode" | "fmi2ExitInitializationMode" | "fmi2Terminate" => {
            (name, "()".into())
        }
        "fmi2DoStep" => {
            let k = stop.k.unwrap_or(0);
            let h = match sc.clock {
                Clock::Exact | Clock::Accumulated => sc.step,
                Clock::Nanoseconds => sc.clock.point(sc.start_time, sc.step, k + 1) - stop.t_now,
            };
            (
                name,
                format!(
                    "(currentCommunicationPoint={}, communicationStepSize={})",
                    repr(py, stop.t_now)?,
                    repr(py, h)?
                ),
            )
        }
        _ => (name, String::new()),
    })
}

/// The message of a non-finite value (the fmpy master's `_NonFinite`).
fn non_finite(py: Python<'_>, run: &Run, side: usize, t: f64) -> PyResult<String> {
    if run.record_failed_at.is_some() {
        let n = run.ncols();
        let last = run.nrows().checked_sub(1);
        let bad: Vec<&str> = match last {
            Some(i) if run.data.len() >= (i + 1) * n => run
                .header
                .iter()
                .zip(run.row(i))
                .filter(|(_, x)| !x.is_finite())
                .map(|(h, _)| h.as_str())
                .take(8)
                .collect(),
            _ => vec![],
        };
        return Ok(format!(
            "recorded output(s) {} at t = {} s are not finite",
            bad.join(", "),
            repr(py, t)?
        ));
    }
    let names = run.links.output_names(side);
    let vals = run.exchange.get(run.links.outputs(side)).unwrap_or(&[]);
    let mut parts = vec![];
    for (n, x) in names.iter().zip(vals) {
        if !x.is_finite() {
            parts.push(format!("{n} = {}", repr(py, *x)?));
        }
    }
    Ok(format!(
        "{} output(s) {} at t = {} s are not finite",
        run.names[side],
        parts.join(", "),
        repr(py, t)?
    ))
}

/// The result dict of a flight.
pub fn flight_dict(py: Python<'_>, flight: Flight) -> PyResult<Bound<'_, PyDict>> {
    let run = flight.run;
    let d = PyDict::new(py);
    let logs: Vec<Vec<String>> = run
        .log
        .iter()
        .map(|l| l.iter().map(py_line).collect())
        .collect();
    let stop = stop_of(&run);
    let steps_done = match (&run.failure, stop.k) {
        (None, _) => run.steps_planned,
        (Some(_), Some(k)) => k,
        (Some(_), None) if stop.phase == "initialization" => 0,
        (Some(_), None) => run.steps,
    };

    let error = match &run.failure {
        None => py.None().into_bound(py),
        Some(f) => {
            let side = f.component;
            let e = PyDict::new(py);
            let message = if f.status == "non-finite value" {
                e.set_item("fmu", py.None())?;
                e.set_item("call", py.None())?;
                format!(
                    "non-finite value during {}: {}",
                    stop.phase,
                    non_finite(py, &run, side, f.time)?
                )
            } else {
                let (call, detail) = py_call(py, &run, side, &f.call, &stop)?;
                e.set_item("fmu", &run.names[side])?;
                e.set_item("call", format!("{call}{detail}"))?;
                format!(
                    "{} ({}): {call}{detail} returned {} during {} at t = {} s",
                    run.names[side],
                    run.identifiers[side],
                    f.status,
                    stop.phase,
                    repr(py, stop.t_now)?
                )
            };
            e.set_item("status", &f.status)?;
            e.set_item("phase", stop.phase)?;
            e.set_item("time", stop.t_now)?;
            let tail = PyDict::new(py);
            for (role, lines) in run.names.iter().zip(&logs) {
                tail.set_item(role, &lines[lines.len().saturating_sub(20)..])?;
            }
            e.set_item("log", tail)?;
            e.set_item("message", message)?;
            e.set_item("native_call", &f.call)?;
            e.into_any()
        }
    };

    let log = PyDict::new(py);
    let warnings = PyDict::new(py);
    let first = PyDict::new(py);
    for (i, role) in run.names.iter().enumerate() {
        log.set_item(role, &logs[i])?;
        warnings.set_item(role, run.warnings[i])?;
        let fw: Vec<String> = run.first_warnings[i]
            .iter()
            .map(|t| {
                py_line(&Message {
                    level: log::Level::Warn,
                    text: t.clone(),
                    category: (run.fmi_versions[i] == 3).then(|| "logStatusWarning".into()),
                })
            })
            .collect();
        first.set_item(role, fw)?;
    }

    // what the integrator did, for each component flown as Model Exchange
    let me = PyDict::new(py);
    for (role, st) in run.names.iter().zip(&run.me_stats) {
        if let Some(st) = st {
            let m = PyDict::new(py);
            m.set_item("steps", st.steps)?;
            m.set_item("rejected", st.rejected)?;
            m.set_item("evaluations", st.evaluations)?;
            m.set_item("restarts", st.restarts)?;
            m.set_item("input_events", st.input_events)?;
            m.set_item("time_events", st.time_events)?;
            m.set_item("state_events", st.state_events)?;
            m.set_item("step_events", st.step_events)?;
            me.set_item(role, m)?;
        }
    }
    d.set_item("me_stats", me)?;

    let (nrows, ncols) = (run.nrows(), run.ncols());
    d.set_item("columns", &run.header)?;
    d.set_item("ok", run.failure.is_none())?;
    d.set_item("error", error)?;
    d.set_item("log", log)?;
    d.set_item("warnings", warnings)?;
    d.set_item("first_warnings", first)?;
    d.set_item("steps", run.steps)?;
    d.set_item("steps_done", steps_done)?;
    d.set_item("steps_planned", run.steps_planned)?;
    d.set_item("rows", nrows)?;
    d.set_item("reused", run.reused)?;
    d.set_item("wall_time_s", run.wall_time.as_secs_f64())?;
    d.set_item("load_time_s", run.load_time.as_secs_f64())?;
    let mut data = run.data;
    data.truncate(nrows * ncols);
    let arr = PyArray1::from_vec(py, data).reshape([nrows, ncols])?;
    d.set_item("data", arr)?;
    Ok(d)
}
