//! The flight contract's scenario side for Python (docs/scenario-format.md), from the Rust
//! master's one implementation: reading and checking a scenario (`master::Scenario`), its
//! start values against the FMUs (`master::Session::start_values`), the external reference
//! and the clock's communication points. `quadsim.scenario` is a thin wrapper over these.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use serde_json::Value;

use master::{Clock, Options, Scenario, Session, System, Typed};

use crate::convert;
use crate::guarded;

/// A JSON value as the Python object `json.loads` makes of it.
fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

fn system_of(path: Option<PathBuf>) -> PyResult<Option<System>> {
    path.map(|p| System::from_path(&p).map_err(PyValueError::new_err))
        .transpose()
}

/// The scenario of `source` (the path of a scenario file, looked up as given, then in the
/// repository; or a dict), read and checked, as a `master::Scenario`.
fn read(
    source: &Bound<'_, PyAny>,
    system: Option<PathBuf>,
    here: Option<PathBuf>,
) -> PyResult<Scenario> {
    let default = system_of(system)?;
    if let Ok(p) = source.downcast::<PyString>() {
        let path = master::scenario::find_scenario(std::path::Path::new(p.to_str()?))
            .map_err(|e| PyValueError::new_err(e.message()))?;
        Scenario::from_path_on(&path, default).map_err(|e| PyValueError::new_err(e.message()))
    } else {
        let v = convert::to_json(source, "scenario")?;
        let name = "scenario";
        Scenario::from_json_on(&v, name, here.as_deref(), default)
            .map_err(|e| PyValueError::new_err(format!("scenario: {}", e.message())))
    }
}

/// load_scenario(source, system=None, here=None) -> dict: a scenario read and checked by the
/// Rust master (docs/scenario-format.md), normalized (every default filled in; `system`,
/// when the file names one, as an absolute path; `fmi_version` only when given). `source`:
/// the path of a scenario file (as given, else the repository's) or a dict; `system`: the
/// system file of a scenario without the key `system` (default `systems/quadrotor.json`);
/// `here`: the folder a dict's relative `system` is looked up in first (default: the working
/// folder). ValueError says what is wrong, naming the file and the key.
#[pyfunction]
#[pyo3(signature = (source, system=None, here=None))]
pub fn load_scenario<'py>(
    py: Python<'py>,
    source: &Bound<'py, PyAny>,
    system: Option<PathBuf>,
    here: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    guarded("load_scenario", || {
        let sc = read(source, system, here)?;
        to_py(py, &sc.to_json())
    })
}

/// find_scenario(path) -> str: a scenario file as the masters look it up: the path when it is
/// a file, else (relative) the repository's; ValueError when neither is.
#[pyfunction]
pub fn find_scenario(path: PathBuf) -> PyResult<String> {
    master::scenario::find_scenario(&path)
        .map(|p| p.display().to_string())
        .map_err(|e| PyValueError::new_err(e.message()))
}

/// find_system(path, here=None) -> str: a system file as the masters look it up: relative to
/// `here` (default: the working folder), then to the repository; ValueError when neither is.
#[pyfunction]
#[pyo3(signature = (path, here=None))]
pub fn find_system(path: &str, here: Option<PathBuf>) -> PyResult<String> {
    master::scenario::find_system(path, here.as_deref())
        .map(|p| p.display().to_string())
        .map_err(|e| PyValueError::new_err(e.message()))
}

/// The FMUs of a system loaded to check scenarios against (their modelDescription.xml), as
/// the Rust master does before it flies: `ScenarioChecker(system, fmus, presets_dir)`,
/// `fmus` a dict component name -> FMU file (each component needs one). A missing or
/// broken file, or an FMU that is not its component's model, or a connection the FMUs do
/// not have raises ValueError. Nothing is instantiated.
#[pyclass(unsendable)]
pub struct ScenarioChecker {
    session: Session,
    names: Vec<String>,
}

#[pymethods]
impl ScenarioChecker {
    #[new]
    #[pyo3(signature = (system, fmus, presets_dir=None))]
    fn new(
        system: PathBuf,
        fmus: std::collections::BTreeMap<String, PathBuf>,
        presets_dir: Option<PathBuf>,
    ) -> PyResult<Self> {
        guarded("ScenarioChecker()", || {
            let system = System::from_path(&system).map_err(PyValueError::new_err)?;
            let mut opts = Options {
                fmus: fmus.into_iter().collect(),
                ..Options::default()
            };
            if let Some(d) = presets_dir {
                opts.presets_dir = d;
            }
            let names = system.components.iter().map(|c| c.name.clone()).collect();
            let session = Session::with_system(system, &opts)
                .map_err(|e| PyValueError::new_err(e.message()))?;
            Ok(ScenarioChecker { session, names })
        })
    }

    /// start_values(scenario) -> {component: [(name, value), ...]}: the start values the
    /// masters set for a normalized scenario (dict), in the order set (each component's
    /// preset, then its parameters, then the reference selector), each value typed by its
    /// variable (float, int, bool; an Enumeration item as its int). Every refusal of the Rust
    /// master (a name the FMU lacks, a wrong type, a value out of the variable's range, an
    /// input the loop drives, the selector, a preset, Model Exchange without the interface)
    /// raises ValueError.
    fn start_values<'py>(
        &self,
        py: Python<'py>,
        scenario: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        guarded("ScenarioChecker.start_values", || {
            let v = convert::to_json(scenario, "scenario")?;
            let sc =
                Scenario::from_json_on(&v, "scenario", None, Some(self.session.system().clone()))
                    .map_err(|e| PyValueError::new_err(format!("scenario: {}", e.message())))?;
            let values = self
                .session
                .start_values(&sc)
                .map_err(|e| PyValueError::new_err(e.message()))?;
            let out = PyDict::new(py);
            for (name, vals) in self.names.iter().zip(values) {
                let list = PyList::empty(py);
                for (var, t) in vals {
                    let value = match t {
                        Typed::Real(x) => x.into_pyobject(py)?.into_any(),
                        Typed::Integer(i) => i.into_pyobject(py)?.into_any(),
                        Typed::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
                    };
                    list.append((var, value))?;
                }
                out.set_item(name, list)?;
            }
            Ok(out)
        })
    }

    /// The components' names, in the system's order.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }
}

/// reference_values(reference, times) -> ndarray (len(times), 4): x, y, z, psi of an external
/// reference (a normalized scenario's `reference`: figure_eight or table) at each time; zeros
/// for the controller's own references (paper_helix, hover).
#[pyfunction]
pub fn reference_values<'py>(
    py: Python<'py>,
    reference: &Bound<'py, PyAny>,
    times: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    guarded("reference_values", || {
        let v = convert::to_json(reference, "reference")?;
        let r = master::scenario::parse_reference(&v)
            .map_err(|e| PyValueError::new_err(e.message()))?;
        let t = times.as_array();
        let rows: Vec<Vec<f64>> = t.iter().map(|&t| r.eval(t).to_vec()).collect();
        PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
    })
}

/// communication_points(clock, start_time, step, ks) -> ndarray: `t_k` of each step index in
/// `ks` (non-negative integers) by the scenario's clock (docs/scenario-format.md "clock":
/// exact, nanoseconds, accumulated), as the Rust loop computes them.
#[pyfunction]
pub fn communication_points<'py>(
    py: Python<'py>,
    clock: &str,
    start_time: f64,
    step: f64,
    ks: PyReadonlyArray1<'py, i64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    guarded("communication_points", || {
        let clock: Clock = clock.parse().map_err(PyValueError::new_err)?;
        let ks = ks.as_array();
        if let Some(k) = ks.iter().find(|&&k| k < 0) {
            return Err(PyValueError::new_err(format!(
                "a step index is >= 0, got {k}"
            )));
        }
        let out: Vec<f64> = if clock == Clock::Accumulated {
            // the sums in order, once up to the largest index
            let n = ks.iter().copied().max().unwrap_or(0) as usize;
            let mut sums = Vec::with_capacity(n + 1);
            let mut t = start_time;
            sums.push(t);
            for k in 0..n {
                t = clock.next(start_time, step, k as u64, t);
                sums.push(t);
            }
            ks.iter().map(|&k| sums[k as usize]).collect()
        } else {
            ks.iter()
                .map(|&k| clock.point(start_time, step, k as u64))
                .collect()
        };
        Ok(PyArray1::from_vec(py, out))
    })
}

/// Register the functions and the class in the module, with the contract's constants.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(reference_values, m)?)?;
    m.add_function(wrap_pyfunction!(communication_points, m)?)?;
    m.add_function(wrap_pyfunction!(parse_system, m)?)?;
    m.add_function(wrap_pyfunction!(find_scenario, m)?)?;
    m.add_function(wrap_pyfunction!(find_system, m)?)?;
    m.add_class::<ScenarioChecker>()?;
    m.add("SCENARIO_KEYS", master::scenario::SCENARIO_KEYS.to_vec())?;
    m.add("SECTION_KEYS", master::scenario::SECTION_KEYS.to_vec())?;
    Ok(())
}

/// parse_system(text, source, dir=None) -> dict: a system description (docs/system-format.md)
/// read and checked by the Rust master's `cosim::System` (its form: keys, names, the
/// connections' components, each input driven once, the reference): `description`,
/// `components` ([{name, model, fmu}], `fmu` joined to `dir` or None), `connections`
/// ([[[component, output], [component, input]], ...] in the file's order), `reference_inputs`
/// ([[component, input] x 4] or []), `selector` ([component, input] or None). `source` names
/// the file in messages. ValueError says what is wrong.
#[pyfunction]
#[pyo3(signature = (text, source, dir=None))]
pub fn parse_system<'py>(
    py: Python<'py>,
    text: &str,
    source: &str,
    dir: Option<PathBuf>,
) -> PyResult<Bound<'py, PyAny>> {
    guarded("parse_system", || {
        let s =
            System::from_json_str(text, source, dir.as_deref()).map_err(PyValueError::new_err)?;
        let name = |i: usize| s.components[i].name.clone();
        let v = serde_json::json!({
            "description": s.description,
            "components": s.components.iter().map(|c| serde_json::json!({
                "name": c.name, "model": c.model,
                "fmu": c.fmu.as_ref().map(|f| f.display().to_string()),
            })).collect::<Vec<_>>(),
            "connections": s.connections.iter().map(|c| serde_json::json!([
                [name(c.from.component), c.from.name], [name(c.to.component), c.to.name]
            ])).collect::<Vec<_>>(),
            "reference_inputs": s.reference.as_ref().map(|r| r.inputs.iter()
                .map(|i| serde_json::json!([name(r.component), i])).collect::<Vec<_>>())
                .unwrap_or_default(),
            "selector": s.reference.as_ref().and_then(|r| r.selector.as_ref())
                .map(|v| serde_json::json!([name(v.component), v.name])),
        });
        to_py(py, &v)
    })
}
