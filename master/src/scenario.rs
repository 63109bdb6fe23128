//! Scenario files (docs/scenario-format.md): parsed by hand from JSON so that every unknown key
//! and every wrong type is a clear error naming the key.

use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};

use crate::Error;

pub use cosim::{Algorithm, Clock, System, SCENARIO_KEYS};

/// The system a scenario without the key `system` flies (relative to the repository).
pub const DEFAULT_SYSTEM: &str = "systems/quadrotor.json";

/// The model whose FMU has presets (`fmu-controller/presets/<name>.json`): only its
/// components take a `preset`.
pub const PRESETS_MODEL: &str = "QuadrotorController";

/// A component's section of a scenario: `<name>: {"parameters": {...}, "preset": ...,
/// "interface": ..., "tolerance": ...}`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Section {
    /// A preset of `fmu-controller/presets/<name>.json`, applied before `parameters` (only
    /// for a component of [`PRESETS_MODEL`]).
    pub preset: Option<String>,
    /// Start values by name (JSON values, type-checked against modelDescription.xml).
    pub parameters: Vec<(String, Value)>,
    /// The FMU interface the component flies with (`"interface"`).
    pub interface: Interface,
}

/// `"interface"` of a component's section: the FMU's Co-Simulation (the default) or its
/// Model Exchange integrated by the master (docs/scenario-format.md "Model Exchange").
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Interface {
    #[default]
    CoSimulation,
    /// The integrator's relative tolerance (`"tolerance"`; absolute: tolerance x nominal).
    ModelExchange { tolerance: f64 },
}

/// The integrator's relative tolerance when `"tolerance"` is not given.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// The keys of every component's section (besides a `preset` of [`PRESETS_MODEL`]'s).
pub const SECTION_KEYS: [&str; 3] = ["parameters", "interface", "tolerance"];

impl Interface {
    pub fn as_str(&self) -> &'static str {
        match self {
            Interface::CoSimulation => "co-simulation",
            Interface::ModelExchange { .. } => "model-exchange",
        }
    }

    /// `"interface"` and `"tolerance"` of the section `c` of component `name`.
    fn parse(c: &Map<String, Value>, name: &str) -> Result<Interface, Error> {
        let kind = match c.get("interface") {
            None => "co-simulation",
            Some(v) => as_str(v, &format!("{name}.interface"))?,
        };
        match kind {
            "co-simulation" => {
                if c.contains_key("tolerance") {
                    return Err(err(format!(
                        "{name}.tolerance: only a component with \"interface\": \"model-exchange\" \
                         takes a tolerance (co-simulation: the FMU's own fixed-step solver)"
                    )));
                }
                Ok(Interface::CoSimulation)
            }
            "model-exchange" => {
                let tolerance = match c.get("tolerance") {
                    None => DEFAULT_TOLERANCE,
                    Some(v) => as_f64(v, &format!("{name}.tolerance"))?,
                };
                if !(tolerance > 0.0 && tolerance < 1.0) {
                    return Err(err(format!(
                        "{name}.tolerance must be > 0 and < 1 (the integrator's relative \
                         tolerance), got {tolerance}"
                    )));
                }
                Ok(Interface::ModelExchange { tolerance })
            }
            other => Err(err(format!(
                "{name}.interface must be \"co-simulation\" or \"model-exchange\", got {other:?}"
            ))),
        }
    }
}

/// The system file a scenario names: relative to the scenario file's folder `dir` (a dict's:
/// the working folder), then to the repository's root.
pub fn find_system(given: &str, dir: Option<&Path>) -> Result<PathBuf, Error> {
    let p = Path::new(given);
    let cands = if p.is_absolute() {
        vec![p.to_path_buf()]
    } else {
        vec![
            dir.unwrap_or(Path::new(".")).join(p),
            crate::repo_root().join(p),
        ]
    };
    cands.iter().find(|c| c.is_file()).cloned().ok_or_else(|| {
        err(format!(
            "system: {given} does not exist (looked at {})",
            cands
                .iter()
                .map(|c| c.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })
}

/// The default system, `systems/quadrotor.json` of the repository.
pub fn default_system() -> Result<System, Error> {
    System::from_path(crate::repo_root().join(DEFAULT_SYSTEM)).map_err(Error::Scenario)
}

/// The reference the controller follows.
#[derive(Clone, Debug, PartialEq)]
pub enum Reference {
    /// The controller's own helix (`reference` = paper_helix = 1).
    PaperHelix,
    /// The controller's own hover point (`reference` = hover = 3).
    Hover,
    /// External (`reference` = external = 2): `x = cx + a sin(w t)`, `y = cy + b sin(2 w t)`,
    /// `z = cz + climb t`, `psi = psi`, `w = 2 pi / period`.
    FigureEight {
        center: [f64; 3],
        a: f64,
        b: f64,
        period: f64,
        climb: f64,
        psi: f64,
    },
    /// External: rows `[t, x, y, z, psi]`, linear in t, held outside.
    Table { points: Vec<[f64; 5]> },
}

impl Reference {
    /// The value of the controller's `reference` enumeration for this kind.
    pub fn enum_value(&self) -> i32 {
        match self {
            Reference::PaperHelix => 1,
            Reference::FigureEight { .. } | Reference::Table { .. } => 2,
            Reference::Hover => 3,
        }
    }

    /// Whether the master sets `x_ref y_ref z_ref psi_ref`.
    pub fn is_external(&self) -> bool {
        self.enum_value() == 2
    }

    /// `[x, y, z, psi]` of an external reference at `t` (zeros for the controller's own).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; 4] {
        match self {
            Reference::PaperHelix | Reference::Hover => [0.0; 4],
            Reference::FigureEight {
                center,
                a,
                b,
                period,
                climb,
                psi,
            } => {
                let w = 2.0 * std::f64::consts::PI / period;
                [
                    center[0] + a * (w * t).sin(),
                    center[1] + b * (2.0 * w * t).sin(),
                    center[2] + climb * t,
                    *psi,
                ]
            }
            Reference::Table { points } => {
                let first = &points[0];
                let last = &points[points.len() - 1];
                if t <= first[0] {
                    return [first[1], first[2], first[3], first[4]];
                }
                if t >= last[0] {
                    return [last[1], last[2], last[3], last[4]];
                }
                // j with t_j <= t < t_j+1, then numpy.interp's arithmetic (the fmpy master
                // uses it): slope * (t - t_j) + y_j, exactly y_j at t_j
                let i = points.partition_point(|p| p[0] <= t);
                let (p0, p1) = (&points[i - 1], &points[i]);
                let mut out = [0.0; 4];
                for (j, o) in out.iter_mut().enumerate() {
                    *o = if t == p0[0] {
                        p0[j + 1]
                    } else {
                        let slope = (p1[j + 1] - p0[j + 1]) / (p1[0] - p0[0]);
                        slope * (t - p0[0]) + p0[j + 1]
                    };
                }
                out
            }
        }
    }
}

/// The tracking limits that judge a flight (docs/scenario-format.md "limits and the verdict");
/// `None`: not checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// The window starts at `start_time + after` (the whole flight when it is not longer).
    pub after: f64,
    /// Max of the 3-D position error norm over the window, m.
    pub max_position_error: Option<f64>,
    /// RMS of the 3-D position error norm over the window, m.
    pub max_rmse: Option<f64>,
    /// Fraction of the window's rows with `controller.rotor_saturated`, 0 .. 1.
    pub max_saturation_fraction: Option<f64>,
    /// Max over the window of the tilt, max(|roll|, |pitch|), rad (not checked by default).
    pub max_tilt: Option<f64>,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            after: 2.0,
            max_position_error: Some(1.0),
            max_rmse: Some(0.5),
            max_saturation_fraction: Some(0.2),
            max_tilt: None,
        }
    }
}

fn parse_limits(v: &Value) -> Result<Limits, Error> {
    let obj = as_object(v, "\"limits\"")?;
    check_keys(
        obj,
        "\"limits\"",
        &[
            "after",
            "max_position_error",
            "max_rmse",
            "max_saturation_fraction",
            "max_tilt",
        ],
    )?;
    let mut l = Limits::default();
    if let Some(v) = obj.get("after") {
        l.after = as_f64(v, "limits.after")?;
        if l.after < 0.0 {
            return Err(err(format!("limits.after must be >= 0 s, got {}", l.after)));
        }
    }
    for (key, slot) in [
        ("max_position_error", &mut l.max_position_error),
        ("max_rmse", &mut l.max_rmse),
        ("max_saturation_fraction", &mut l.max_saturation_fraction),
        ("max_tilt", &mut l.max_tilt),
    ] {
        match obj.get(key) {
            None => {}
            Some(Value::Null) => *slot = None,
            Some(v) => {
                let x = as_f64(v, &format!("limits.{key}"))?;
                if x <= 0.0 {
                    return Err(err(format!(
                        "limits.{key} must be > 0 (or null: not checked), got {x}"
                    )));
                }
                if key == "max_saturation_fraction" && x > 1.0 {
                    return Err(err(format!(
                        "limits.{key} is a fraction of the rows: 0 .. 1, got {x}"
                    )));
                }
                *slot = Some(x);
            }
        }
    }
    Ok(l)
}

/// A parsed scenario file.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub name: String,
    pub description: Option<String>,
    pub duration: f64,
    pub start_time: f64,
    pub step: f64,
    pub algorithm: Algorithm,
    /// How communication points are computed.
    pub clock: Clock,
    /// Row spacing in seconds; `None` = every step.
    pub output_interval: Option<f64>,
    /// The system description flown (the key `system`, default `systems/quadrotor.json`).
    pub system: System,
    /// The scenario names its system (the key `system` is there).
    pub system_given: bool,
    /// A section per component of the system, in its order (empty when the file has none).
    pub sections: Vec<(String, Section)>,
    pub reference: Reference,
    /// The tracking limits of the verdict.
    pub limits: Limits,
    /// `fmi_version`: which FMUs fly by default, 2 (`"2.0"`, `dist/<id>.fmu`) or 3 (`"3.0"`,
    /// `dist/fmi3/<id>.fmu`).
    pub fmi_version: u8,
    /// The file says `fmi_version` (kept in [`Scenario::to_json`] only then).
    pub fmi_version_given: bool,
}

impl Scenario {
    /// The defaults, flying `system`.
    pub fn defaults(system: System) -> Scenario {
        let sections = system
            .components
            .iter()
            .map(|c| (c.name.clone(), Section::default()))
            .collect();
        Scenario {
            name: "scenario".into(),
            description: None,
            duration: 120.0,
            start_time: 0.0,
            step: 0.001,
            algorithm: Algorithm::GaussSeidel,
            clock: Clock::Exact,
            output_interval: None,
            system,
            system_given: false,
            sections,
            reference: Reference::PaperHelix,
            limits: Limits::default(),
            fmi_version: 2,
            fmi_version_given: false,
        }
    }

    /// The section of component `name`.
    pub fn section(&self, name: &str) -> Option<&Section> {
        self.sections
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| s)
    }
}

fn err(msg: String) -> Error {
    Error::Scenario(msg)
}

/// The names of `known` close to `name` (a typo's), best first, at most 3.
pub fn close_matches<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let mut scored: Vec<(f64, &str)> = known
        .into_iter()
        .map(|k| (strsim::normalized_damerau_levenshtein(name, k), k))
        .filter(|(s, _)| *s >= 0.5)
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(b.1)));
    scored.into_iter().take(3).map(|(_, k)| k).collect()
}

/// " (did you mean a, b?)" for the names of `known` close to `name`, else "".
pub fn did_you_mean<'a>(name: &str, known: impl IntoIterator<Item = &'a str>) -> String {
    let close = close_matches(name, known);
    if close.is_empty() {
        String::new()
    } else {
        format!(" (did you mean {}?)", close.join(", "))
    }
}

fn check_keys(obj: &Map<String, Value>, what: &str, known: &[&str]) -> Result<(), Error> {
    let unknown: Vec<&String> = obj
        .keys()
        .filter(|k| !known.contains(&k.as_str()))
        .collect();
    if unknown.is_empty() {
        return Ok(());
    }
    let hints: String = unknown
        .iter()
        .map(|k| did_you_mean(k, known.iter().copied()))
        .collect();
    Err(err(format!(
        "unknown key{} {} in {what}{hints} (known keys: {})",
        if unknown.len() > 1 { "s" } else { "" },
        unknown
            .iter()
            .map(|k| format!("{k:?}"))
            .collect::<Vec<_>>()
            .join(", "),
        known.join(", ")
    )))
}

fn as_object<'a>(v: &'a Value, what: &str) -> Result<&'a Map<String, Value>, Error> {
    v.as_object()
        .ok_or_else(|| err(format!("{what} must be a JSON object, got {v}")))
}

fn as_f64(v: &Value, what: &str) -> Result<f64, Error> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(err(format!("{what} must be a finite number, got {v}"))),
    }
}

fn as_str<'a>(v: &'a Value, what: &str) -> Result<&'a str, Error> {
    v.as_str()
        .ok_or_else(|| err(format!("{what} must be a string, got {v}")))
}

fn parameters(v: &Value, what: &str) -> Result<Vec<(String, Value)>, Error> {
    Ok(as_object(v, what)?
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect())
}

/// A scenario's `"reference"` object (docs/scenario-format.md).
pub fn parse_reference(v: &Value) -> Result<Reference, Error> {
    let obj = as_object(v, "\"reference\"")?;
    let kind = as_str(
        obj.get("kind")
            .ok_or_else(|| err("\"reference\" needs a \"kind\"".into()))?,
        "reference.kind",
    )?;
    let num = |key: &str, default: Option<f64>| -> Result<f64, Error> {
        match (obj.get(key), default) {
            (Some(v), _) => as_f64(v, &format!("reference.{key}")),
            (None, Some(d)) => Ok(d),
            (None, None) => Err(err(format!(
                "reference kind {kind:?} needs the key \"{key}\""
            ))),
        }
    };
    match kind {
        "paper_helix" | "hover" => {
            check_keys(obj, "\"reference\"", &["kind"])?;
            Ok(if kind == "hover" {
                Reference::Hover
            } else {
                Reference::PaperHelix
            })
        }
        "figure_eight" => {
            check_keys(
                obj,
                "\"reference\" (figure_eight)",
                &["kind", "center", "a", "b", "period", "climb", "psi"],
            )?;
            let c = obj
                .get("center")
                .ok_or_else(|| err("reference kind \"figure_eight\" needs \"center\"".into()))?;
            let arr = c
                .as_array()
                .filter(|a| a.len() == 3)
                .ok_or_else(|| err(format!("reference.center must be [cx, cy, cz], got {c}")))?;
            let mut center = [0.0; 3];
            for (i, x) in arr.iter().enumerate() {
                center[i] = as_f64(x, "reference.center[i]")?;
            }
            let period = num("period", Some(40.0))?;
            if period <= 0.0 {
                return Err(err(format!("reference.period must be > 0, got {period}")));
            }
            Ok(Reference::FigureEight {
                center,
                a: num("a", Some(2.0))?,
                b: num("b", Some(1.0))?,
                period,
                climb: num("climb", Some(0.0))?,
                psi: num("psi", Some(0.0))?,
            })
        }
        "table" => {
            check_keys(obj, "\"reference\" (table)", &["kind", "points"])?;
            let pts = obj.get("points").and_then(Value::as_array).ok_or_else(|| {
                err("reference kind \"table\" needs \"points\": [[t, x, y, z, psi], ...]".into())
            })?;
            if pts.is_empty() {
                return Err(err("reference.points is empty".into()));
            }
            let mut points = Vec::with_capacity(pts.len());
            for (i, p) in pts.iter().enumerate() {
                let row = p.as_array().filter(|r| r.len() == 5).ok_or_else(|| {
                    err(format!(
                        "reference.points[{i}] must be [t, x, y, z, psi], got {p}"
                    ))
                })?;
                let mut r = [0.0; 5];
                for (j, x) in row.iter().enumerate() {
                    r[j] = as_f64(x, &format!("reference.points[{i}][{j}]"))?;
                }
                if let Some(prev) = points.last().map(|q: &[f64; 5]| q[0]) {
                    if r[0] <= prev {
                        return Err(err(format!(
                            "reference.points must have strictly increasing t: points[{i}] has t = {} after {prev}",
                            r[0]
                        )));
                    }
                }
                points.push(r);
            }
            Ok(Reference::Table { points })
        }
        other => Err(err(format!(
            "unknown reference kind {other:?} (known: paper_helix, hover, figure_eight, table)"
        ))),
    }
}

impl Scenario {
    /// Read a scenario file; the name defaults to the file name without `.json`.
    pub fn from_path(path: impl AsRef<Path>) -> Result<Scenario, Error> {
        Scenario::from_path_on(path, None)
    }

    /// [`Scenario::from_path`] with `default` the system when the file has no `system`
    /// (`None`: `systems/quadrotor.json`).
    pub fn from_path_on(
        path: impl AsRef<Path>,
        default: Option<System>,
    ) -> Result<Scenario, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io {
            path: path.to_path_buf(),
            what: "cannot read the scenario file".into(),
            source: e,
        })?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".into());
        let v: Value = serde_json::from_str(&text)
            .map_err(|e| Error::Scenario(format!("{}: invalid JSON: {e}", path.display())))?;
        Scenario::from_json_on(&v, &stem, path.parent(), default)
            .map_err(|e| Error::Scenario(format!("{}: {}", path.display(), e.message())))
    }

    /// Parse scenario JSON text; `default_name` names it when it has no `"name"`.
    pub fn from_json_str(text: &str, default_name: &str) -> Result<Scenario, Error> {
        let v: Value = serde_json::from_str(text).map_err(|e| err(format!("invalid JSON: {e}")))?;
        Scenario::from_json(&v, default_name)
    }

    /// Build from a parsed JSON value (a relative `system`: in the working folder, then in
    /// the repository).
    pub fn from_json(v: &Value, default_name: &str) -> Result<Scenario, Error> {
        Scenario::from_json_in(v, default_name, None)
    }

    /// Build from a parsed JSON value of a file in the folder `dir` (where a relative
    /// `system` is looked up first).
    pub fn from_json_in(
        v: &Value,
        default_name: &str,
        dir: Option<&Path>,
    ) -> Result<Scenario, Error> {
        Scenario::from_json_on(v, default_name, dir, None)
    }

    /// [`Scenario::from_json_in`] with `default` the system of a scenario without the key
    /// `system` (`None`: `systems/quadrotor.json`).
    pub fn from_json_on(
        v: &Value,
        default_name: &str,
        dir: Option<&Path>,
        default: Option<System>,
    ) -> Result<Scenario, Error> {
        let obj = as_object(v, "the scenario")?;
        let system = match (obj.get("system"), default) {
            (None, Some(d)) => d,
            (None, None) => default_system()?,
            (Some(v), _) => {
                let given = as_str(v, "\"system\"")?;
                System::from_path(find_system(given, dir)?)
                    .map_err(|e| err(format!("system: {e}")))?
            }
        };
        let mut known: Vec<&str> = cosim::SCENARIO_KEYS.to_vec();
        let names: Vec<String> = system.components.iter().map(|c| c.name.clone()).collect();
        known.extend(names.iter().map(String::as_str));
        check_keys(
            obj,
            &format!(
                "the scenario (components of {}: {})",
                system.source,
                names.join(", ")
            ),
            &known,
        )?;
        let mut s = Scenario {
            name: default_name.to_string(),
            system_given: obj.contains_key("system"),
            ..Scenario::defaults(system)
        };
        if let Some(v) = obj.get("name") {
            s.name = as_str(v, "\"name\"")?.to_string();
        }
        if s.name.is_empty() || s.name.contains(['/', '\\']) || s.name == "." || s.name == ".." {
            return Err(err(format!(
                "\"name\" {:?} cannot name a folder under out/",
                s.name
            )));
        }
        if let Some(v) = obj.get("description") {
            s.description = Some(as_str(v, "\"description\"")?.to_string());
        }
        if let Some(v) = obj.get("duration") {
            s.duration = as_f64(v, "\"duration\"")?;
        }
        if let Some(v) = obj.get("start_time") {
            s.start_time = as_f64(v, "\"start_time\"")?;
        }
        if let Some(v) = obj.get("step") {
            s.step = as_f64(v, "\"step\"")?;
        }
        if let Some(v) = obj.get("algorithm") {
            s.algorithm = as_str(v, "\"algorithm\"")?
                .parse()
                .map_err(Error::Scenario)?;
        }
        if let Some(v) = obj.get("clock") {
            s.clock = as_str(v, "\"clock\"")?.parse().map_err(Error::Scenario)?;
        }
        if let Some(v) = obj.get("output_interval") {
            s.output_interval = Some(as_f64(v, "\"output_interval\"")?);
        }
        for (i, (name, section)) in s.sections.iter_mut().enumerate() {
            let Some(v) = obj.get(name.as_str()) else {
                continue;
            };
            let model = &s.system.components[i].model;
            let what = format!("\"{name}\"");
            let c = as_object(v, &what)?;
            if model == PRESETS_MODEL {
                let mut known = vec!["preset"];
                known.extend(SECTION_KEYS);
                check_keys(c, &what, &known)?;
            } else if c.contains_key("preset") {
                return Err(err(format!(
                    "{name}.preset: component {name} ({model}) has no presets (the presets of \
                     fmu-controller/presets are {PRESETS_MODEL}'s)"
                )));
            } else {
                check_keys(c, &what, &SECTION_KEYS)?;
            }
            section.interface = Interface::parse(c, name)?;
            match c.get("preset") {
                None | Some(Value::Null) => {}
                Some(v) => section.preset = Some(as_str(v, &format!("{name}.preset"))?.to_string()),
            }
            if let Some(v) = c.get("parameters") {
                section.parameters = parameters(v, &format!("{name}.parameters"))?;
            }
        }
        if let Some(v) = obj.get("reference") {
            s.reference = parse_reference(v)?;
        }
        if let Some(v) = obj.get("fmi_version") {
            s.fmi_version_given = true;
            s.fmi_version = match as_str(v, "\"fmi_version\"")? {
                "2.0" => 2,
                "3.0" => 3,
                other => {
                    return Err(err(format!(
                        "\"fmi_version\" must be \"2.0\" or \"3.0\", got {other:?}"
                    )))
                }
            };
        }
        if let Some(v) = obj.get("limits").filter(|v| !v.is_null()) {
            s.limits = parse_limits(v)?;
        }
        s.validate()?;
        Ok(s)
    }

    /// Check the numbers (also after command-line overrides).
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.step > 0.0 && self.step.is_finite()) {
            return Err(err(format!("\"step\" must be > 0, got {}", self.step)));
        }
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return Err(err(format!(
                "\"duration\" must be > 0, got {}",
                self.duration
            )));
        }
        let n = self.num_steps();
        if n < 1 || (n as f64 * self.step - self.duration).abs() > 1e-9 * self.duration.max(1.0) {
            return Err(err(format!(
                "\"duration\" = {} s is not a whole number of steps of {} s (the last step would pass the stop time)",
                self.duration, self.step
            )));
        }
        if let Some(dt) = self.output_interval {
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(err(format!("\"output_interval\" must be > 0, got {dt}")));
            }
        }
        Ok(())
    }

    /// `N = round(duration / step)` (half away from zero, as the fmpy master).
    pub fn num_steps(&self) -> u64 {
        (self.duration / self.step).round().max(0.0) as u64
    }

    /// Steps per CSV row: `output_interval / step` rounded, at least 1.
    pub fn output_every(&self) -> u64 {
        match self.output_interval {
            None => 1,
            Some(dt) => ((dt / self.step).round() as u64).max(1),
        }
    }
}

impl Reference {
    /// The reference as a normalized scenario writes it, every default filled in.
    pub fn to_json(&self) -> Value {
        match self {
            Reference::PaperHelix => json!({"kind": "paper_helix"}),
            Reference::Hover => json!({"kind": "hover"}),
            Reference::FigureEight {
                center,
                a,
                b,
                period,
                climb,
                psi,
            } => json!({"kind": "figure_eight", "center": center, "a": a, "b": b,
                        "period": period, "climb": climb, "psi": psi}),
            Reference::Table { points } => json!({"kind": "table", "points": points}),
        }
    }
}

impl Limits {
    /// The limits as a normalized scenario writes them (`null`: not checked; `max_tilt`,
    /// off by default, only when given).
    pub fn to_json(&self) -> Value {
        let mut v = json!({"after": self.after, "max_position_error": self.max_position_error,
               "max_rmse": self.max_rmse,
               "max_saturation_fraction": self.max_saturation_fraction});
        if let Some(x) = self.max_tilt {
            v["max_tilt"] = json!(x);
        }
        v
    }
}

impl Scenario {
    /// The scenario normalized (docs/scenario-format.md), every default filled in: the dict
    /// the Python masters fly (`quadsim.scenario.load_scenario`) and that
    /// [`Scenario::from_json`] reads back as the same scenario. `fmi_version` and `system`
    /// are written only when the file gives them (`system` as the absolute path of the
    /// system file); a section per component of the system, `interface` and `tolerance` only
    /// for Model Exchange.
    pub fn to_json(&self) -> Value {
        let mut m = Map::new();
        m.insert("name".into(), json!(self.name));
        if let Some(d) = &self.description {
            m.insert("description".into(), json!(d));
        }
        m.insert("duration".into(), json!(self.duration));
        m.insert("start_time".into(), json!(self.start_time));
        m.insert("step".into(), json!(self.step));
        m.insert("algorithm".into(), json!(self.algorithm.as_str()));
        m.insert("clock".into(), json!(self.clock.as_str()));
        if self.fmi_version_given {
            let v = if self.fmi_version == 3 { "3.0" } else { "2.0" };
            m.insert("fmi_version".into(), json!(v));
        }
        m.insert(
            "output_interval".into(),
            json!(self.output_interval.unwrap_or(self.step)),
        );
        if self.system_given {
            // the file's full path (resolved, as the fmpy master's)
            let p = Path::new(&self.system.source);
            let abs = std::fs::canonicalize(p)
                .or_else(|_| std::path::absolute(p))
                .unwrap_or_else(|_| p.to_path_buf());
            m.insert("system".into(), json!(abs.display().to_string()));
        }
        for (name, sec) in &self.sections {
            let mut s = Map::new();
            let params: Map<String, Value> = sec.parameters.iter().cloned().collect();
            s.insert("parameters".into(), Value::Object(params));
            if let Some(p) = &sec.preset {
                s.insert("preset".into(), json!(p));
            }
            if let Interface::ModelExchange { tolerance } = sec.interface {
                s.insert("interface".into(), json!("model-exchange"));
                s.insert("tolerance".into(), json!(tolerance));
            }
            m.insert(name.clone(), Value::Object(s));
        }
        m.insert("reference".into(), self.reference.to_json());
        m.insert("limits".into(), self.limits.to_json());
        Value::Object(m)
    }
}

/// A scenario file as given: the path when it is a file, else (relative) the repository's
/// file of that path, so that `scenarios/paper_mission.json` works from any folder.
pub fn find_scenario(given: &Path) -> Result<PathBuf, Error> {
    if given.is_file() {
        return Ok(given.to_path_buf());
    }
    let in_repo = crate::repo_root().join(given);
    if !given.is_absolute() && in_repo.is_file() {
        return Ok(in_repo);
    }
    Err(err(if given.is_absolute() {
        format!("scenario file {} does not exist", given.display())
    } else {
        format!(
            "scenario file {} does not exist (nor {})",
            given.display(),
            in_repo.display()
        )
    }))
}
