//! `quadsim_native`: the native Rust master's loop (crate `master`: [`master::Session`],
//! `cosim::run`) as a Python extension module.
//!
//! ```python
//! from quadsim_native import NativeSession
//! with NativeSession() as s:                # systems/quadrotor.json, the FMUs of dist/
//!     r = s.fly(scenario_dict)          # a normalized quadsim scenario (or its JSON text)
//!     r["columns"], r["data"], r["ok"], r["error"], r["log"], r["warnings"], r["reused"]
//! # any system description (docs/system-format.md), FMU files by component name:
//! with NativeSession(system="systems/quadrotor_wind.json",
//!                    fmus={"wind": "dist/fmi3/QuadrotorWind.fmu"}) as s: ...
//! ```
//!
//! The FMUs live on a thread of the session (FMU instances are not `Send`: each instance
//! stays on the thread that made it, and every call to it comes from there). A flight
//! releases the GIL while it waits for that thread. The flight's result is the dict of
//! [`NativeSession::fly`]; its `error` and `log` are written as the fmpy master
//! (`quadsim.master.Session`) writes them, so both engines give equal results.

mod convert;
mod engine;
mod metrics;
mod scenario;

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use engine::{Engine, EngineError};

fn py_err(e: EngineError) -> PyErr {
    match e {
        EngineError::Input(m) => PyValueError::new_err(m),
        EngineError::Runtime(m) => PyRuntimeError::new_err(m),
    }
}

/// Run `f`, turning a panic into a RuntimeError (a panic must not unwind into Python).
pub(crate) fn guarded<T>(what: &str, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => Err(PyRuntimeError::new_err(format!(
            "quadsim_native: internal error in {what}: {}",
            engine::panic_message(&*p)
        ))),
    }
}

/// The FMUs of a system loaded once, flying any number of scenarios on the same instances,
/// one per component (the first flight makes them, each later one resets them with
/// fmi2Reset; an instance whose last call returned fmi2Error or fmi2Fatal, or whose reset
/// failed, is freed and made anew).
///
/// `NativeSession(system=None, fmus=None, presets_dir=None)`: `system` is the system
/// description (default: the repository's `systems/quadrotor.json`), `fmus` a dict component
/// name -> FMU file (a component not in it flies the system's file, else
/// `dist/<model>.fmu`). `presets_dir` is the folder of the presets `<name>.json` (default:
/// the repository's `fmu-controller/presets`). A
/// missing file, a bad system or an FMU that is not its component's model raises ValueError.
#[pyclass(module = "quadsim_native")]
struct NativeSession {
    engine: Option<Engine>,
    flights: u64,
}

impl NativeSession {
    fn engine(&self) -> PyResult<&Engine> {
        self.engine
            .as_ref()
            .ok_or_else(|| PyRuntimeError::new_err("the session is closed"))
    }
}

#[pymethods]
impl NativeSession {
    #[new]
    #[pyo3(signature = (system=None, fmus=None, presets_dir=None))]
    fn new(
        py: Python<'_>,
        system: Option<std::path::PathBuf>,
        fmus: Option<std::collections::BTreeMap<String, std::path::PathBuf>>,
        presets_dir: Option<std::path::PathBuf>,
    ) -> PyResult<Self> {
        guarded("NativeSession()", || {
            let files: Vec<(String, std::path::PathBuf)> =
                fmus.unwrap_or_default().into_iter().collect();
            let engine = py
                .allow_threads(|| Engine::start(files, system, presets_dir))
                .map_err(py_err)?;
            Ok(NativeSession {
                engine: Some(engine),
                flights: 0,
            })
        })
    }

    /// Fly a scenario: the normalized scenario dict of `quadsim.scenario.load_scenario` (or
    /// its JSON text). `outputs`: the columns to record (`["plant.x", "controller.omega1",
    /// ...]`), default every output of both FMUs.
    ///
    /// Returns a dict: `columns` (`time`, then the outputs), `data` (float64 array, rows x
    /// columns), `ok`, `error` (None or a dict: fmu, call, status, phase, time, log,
    /// message), `log` (role -> the FMU's messages of this flight), `warnings` (role ->
    /// count), `first_warnings` (role -> the first warning lines), `steps` (steps
    /// completed), `steps_done` (as the fmpy master counts it), `steps_planned`, `rows`,
    /// `reused`, `wall_time_s`. A bad scenario or output raises ValueError; an FMU failure
    /// during the flight does not raise: `ok` is False and `error` says which call failed.
    #[pyo3(signature = (scenario, outputs=None))]
    fn fly<'py>(
        &mut self,
        py: Python<'py>,
        scenario: &Bound<'py, PyAny>,
        outputs: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guarded("NativeSession.fly", || {
            let engine = self.engine()?;
            let sc = if let Ok(text) = scenario.downcast::<PyString>() {
                master::Scenario::from_json_str(text.to_str()?, "scenario")
            } else {
                let v = convert::to_json(scenario, "scenario")?;
                master::Scenario::from_json(&v, "scenario")
            }
            .map_err(|e| PyValueError::new_err(format!("bad scenario: {e}")))?;
            let flight = py
                .allow_threads(|| engine.fly(sc, outputs))
                .map_err(py_err)?;
            self.flights += 1;
            convert::flight_dict(py, flight)
        })
    }

    /// The columns of a flight that records `outputs` (default: every output): `time`, then
    /// each component's in the system's order (as `quadsim.master.Session.columns`).
    #[pyo3(signature = (outputs=None))]
    fn columns(&self, py: Python<'_>, outputs: Option<Vec<String>>) -> PyResult<Vec<String>> {
        guarded("NativeSession.columns", || {
            let engine = self.engine()?;
            py.allow_threads(|| engine.columns(outputs)).map_err(py_err)
        })
    }

    /// The model identifiers of the components (a tuple, in the system's order).
    #[getter]
    fn identifiers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let e = self.engine()?;
        pyo3::types::PyTuple::new(py, &e.identifiers)
    }

    /// The components' names (a tuple, in the system's order).
    #[getter]
    fn names<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyTuple>> {
        let e = self.engine()?;
        pyo3::types::PyTuple::new(py, &e.names)
    }

    /// The system description file the session flies.
    #[getter]
    fn system(&self) -> PyResult<String> {
        Ok(self.engine()?.system.clone())
    }

    /// Flights flown (or tried) in this session.
    #[getter]
    fn flights(&self) -> u64 {
        self.flights
    }

    /// Whether the session was closed.
    #[getter]
    fn closed(&self) -> bool {
        self.engine.is_none()
    }

    /// Free the instances and unload the FMUs (a second close does nothing).
    fn close(&mut self, py: Python<'_>) -> PyResult<()> {
        guarded("NativeSession.close", || {
            if let Some(e) = self.engine.take() {
                py.allow_threads(|| e.stop());
            }
            Ok(())
        })
    }

    fn __enter__(slf: PyRef<'_, Self>) -> PyRef<'_, Self> {
        slf
    }

    #[pyo3(signature = (*_args))]
    fn __exit__(
        &mut self,
        py: Python<'_>,
        _args: &Bound<'_, pyo3::types::PyTuple>,
    ) -> PyResult<bool> {
        self.close(py)?;
        Ok(false)
    }
}

/// check_binary(lib, fmi_version): the shared library at `lib` checked for this platform
/// without loading it (crate fmu-binary: format, instruction set, size against its own
/// headers, the exports of FMI `fmi_version`, "2.0" or "3.0"); ValueError says what is wrong.
#[pyfunction]
fn check_binary(lib: std::path::PathBuf, fmi_version: &str) -> PyResult<()> {
    use pyo3::exceptions::PyValueError;
    let v = fmu_binary::FmiVersion::of(fmi_version)
        .ok_or_else(|| PyValueError::new_err(format!("FMI {fmi_version}: not 2.0 or 3.0")))?;
    fmu_binary::check_file(&lib, v).map_err(PyValueError::new_err)
}

/// write_csv(path, columns, data): trajectory.csv of a table (data: 2-D float64, one row per
/// record, a column per name) in the masters' one format, `%.17g` (master::write_table_csv),
/// with the GIL released; OSError when it cannot be written.
#[pyfunction]
fn write_csv(
    py: Python<'_>,
    path: std::path::PathBuf,
    columns: Vec<String>,
    data: numpy::PyReadonlyArray2<'_, f64>,
) -> PyResult<()> {
    use numpy::PyUntypedArrayMethods;
    use pyo3::exceptions::{PyOSError, PyValueError};
    let shape = data.shape();
    if shape[1] != columns.len() && shape[0] > 0 {
        return Err(PyValueError::new_err(format!(
            "{} columns named, the table has {}",
            columns.len(),
            shape[1]
        )));
    }
    // the rows in order: in place when C-contiguous (a Fortran-ordered array is contiguous
    // too, column by column: copied in row order like any strided one)
    let owned;
    let flat: &[f64] = match data.as_slice() {
        Ok(s) if data.is_c_contiguous() => s,
        _ => {
            owned = data.as_array().iter().copied().collect::<Vec<f64>>();
            &owned
        }
    };
    py.allow_threads(|| master::write_table_csv(&path, &columns, flat))
        .map_err(|e| PyOSError::new_err(format!("cannot write {}: {e}", path.display())))
}

/// The native master's loop for Python (see the crate's documentation).
#[pymodule]
fn quadsim_native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeSession>()?;
    m.add_function(wrap_pyfunction!(check_binary, m)?)?;
    m.add_function(wrap_pyfunction!(write_csv, m)?)?;
    scenario::register(m)?;
    metrics::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
