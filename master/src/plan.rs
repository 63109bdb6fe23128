//! The plan of a run: from the scenario (with the command-line overrides) and the loaded FMUs
//! of its system to what the loop sets: typed start values per component (preset first, then
//! the scenario's, then the reference selector), the system's links, the experiment.

use std::path::{Path, PathBuf};

use cosim::{Links, Setup, System, Typed};
use serde_json::Value;

use crate::{Algorithm, Error, Fmu, Kind, Scenario};

/// Where the FMUs and presets are, and command-line overrides of the scenario.
#[derive(Clone, Debug)]
pub struct Options {
    /// FMU files by component name (`--fmu NAME=FILE`); a component not named here flies the
    /// system's `fmu`, else `dist/<model>.fmu` (FMI 2.0) or `dist/fmi3/<model>.fmu` (FMI
    /// 3.0), by [`Options::fmi_version`] or the scenario's `fmi_version`. A given file is
    /// flown in the FMI version of its modelDescription.
    pub fmus: Vec<(String, PathBuf)>,
    /// The system a [`crate::Session`] flies when made with [`crate::Session::new`] (`None`:
    /// `systems/quadrotor.json`); [`crate::run`] flies the scenario's.
    pub system: Option<PathBuf>,
    /// Overrides the scenario's `fmi_version` (2 or 3): which default FMUs fly.
    pub fmi_version: Option<u8>,
    /// Folder of the presets `<name>.json` (of the components of
    /// [`crate::scenario::PRESETS_MODEL`]).
    pub presets_dir: PathBuf,
    /// Overrides the scenario's algorithm.
    pub algorithm: Option<Algorithm>,
    /// Overrides the scenario's step.
    pub step: Option<f64>,
    /// `loggingOn` of fmi2Instantiate / fmi3InstantiateCoSimulation (every category); off, an
    /// FMI 2.0 FMU of this layer still logs warnings and errors, and the master switches on an
    /// FMI 3.0 FMU's status categories (`fmu::FMI3_STATUS_CATEGORIES`).
    pub fmu_logging: bool,
    /// Print the FMUs' messages to stderr as they arrive.
    pub echo_fmu_log: bool,
}

/// The repository root: the working directory when it holds `fmu-controller/presets`,
/// otherwise the workspace this crate was built in.
pub fn repo_root() -> PathBuf {
    if Path::new("fmu-controller/presets").is_dir() {
        // (absolute: the messages and summaries name whole paths)
        std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."))
    } else {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
    }
}

impl Default for Options {
    fn default() -> Self {
        let root = repo_root();
        Options {
            fmus: vec![],
            system: None,
            fmi_version: None,
            presets_dir: root.join("fmu-controller/presets"),
            algorithm: None,
            step: None,
            fmu_logging: false,
            echo_fmu_log: false,
        }
    }
}

impl Options {
    /// The FMU file of component `i` of `system` for FMI version `version` (2 or 3): the one
    /// given ([`Options::fmus`]), else the system's `fmu`, else `dist/<model>.fmu` (2) or
    /// `dist/fmi3/<model>.fmu` (3) of the repository.
    pub fn fmu_path(&self, system: &System, i: usize, version: u8) -> PathBuf {
        let c = &system.components[i];
        if let Some((_, f)) = self.fmus.iter().rev().find(|(n, _)| *n == c.name) {
            return f.clone();
        }
        if let Some(f) = &c.fmu {
            return f.clone();
        }
        let dist = repo_root().join(if version == 3 { "dist/fmi3" } else { "dist" });
        dist.join(format!("{}.fmu", c.model))
    }

    /// An FMU file given for a name that is no component of `system`.
    pub fn check_fmus(&self, system: &System) -> Result<(), Error> {
        match self.fmus.iter().find(|(n, _)| system.index(n).is_none()) {
            None => Ok(()),
            Some((n, f)) => Err(Error::Scenario(format!(
                "an FMU file for {n:?} ({}): {} has no component {n:?} (components: {})",
                f.display(),
                system.source,
                system.names().join(", ")
            ))),
        }
    }
}

/// Load a preset `{"name": ..., "parameters": {...}}` (the key `<component>.preset`).
pub(crate) fn load_preset(
    dir: &Path,
    component: &str,
    name: &str,
) -> Result<(PathBuf, Vec<(String, Value)>), Error> {
    if name.is_empty() || name.contains(['/', '\\']) || name.starts_with('.') {
        return Err(Error::Scenario(format!(
            "{component}.preset {name:?} is not a preset name"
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
            "{component}.preset {name:?}: no file {} (presets: {})",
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

/// Everything the loop needs, resolved once.
pub(crate) struct Plan {
    pub sc: Scenario,
    /// Per component, the start values in the order set.
    pub starts: Vec<Vec<(u32, Typed)>>,
    /// Their variable names, in the same order.
    pub names: Vec<Vec<String>>,
}

impl Plan {
    /// The scenario as run: `scenario` with the overrides of `opts`, validated.
    pub fn scenario(scenario: &Scenario, opts: &Options) -> Result<Scenario, Error> {
        let mut sc = scenario.clone();
        if let Some(a) = opts.algorithm {
            sc.algorithm = a;
        }
        if let Some(h) = opts.step {
            sc.step = h;
        }
        sc.validate()?;
        Ok(sc)
    }

    /// Type every start value by name against the FMUs of `system` (one per component, in
    /// its order): each component's preset, then its parameters, then the reference
    /// selector from the scenario's reference kind.
    pub fn new(
        sc: Scenario,
        opts: &Options,
        system: &System,
        fmus: &[&Fmu],
    ) -> Result<Plan, Error> {
        let mut starts = vec![vec![]; fmus.len()];
        let mut names = vec![vec![]; fmus.len()];
        let selector = system.reference.as_ref().and_then(|r| r.selector.as_ref());
        if sc.reference.is_external() && system.reference.is_none() {
            return Err(Error::Scenario(format!(
                "reference: an external reference needs the system's \"reference\" inputs; {} has none",
                system.source
            )));
        }
        if selector.is_none() && sc.reference != crate::Reference::PaperHelix {
            return Err(Error::Scenario(format!(
                "reference: {} has no reference.selector to set the reference kind into",
                system.source
            )));
        }
        for (i, fmu) in fmus.iter().enumerate() {
            let cname = &system.components[i].name;
            let check = |name: &str, origin: &str| -> Result<(), Error> {
                if let Some(s) = selector.filter(|s| s.component == i && s.name == name) {
                    return Err(Error::Parameter(format!(
                        "{origin}: the {cname}'s {} is chosen by the scenario's \"reference\" key \
                         ({{\"kind\": \"paper_helix\" | \"hover\" | \"figure_eight\" | \"table\"}}), not as a parameter",
                        s.name
                    )));
                }
                if system.drives(i, name) {
                    return Err(Error::Parameter(format!(
                        "{origin}: {name:?} is an input the master drives every step (it cannot take a start value)"
                    )));
                }
                Ok(())
            };
            let section = sc.section(cname).cloned().unwrap_or_default();
            if let Some(preset) = &section.preset {
                let (path, list) = load_preset(&opts.presets_dir, cname, preset)?;
                let origin = format!("preset {}", path.display());
                for (name, v) in &list {
                    starts[i].push(fmu.typed(name, v, &origin)?);
                    names[i].push(name.clone());
                    check(name, &origin)?;
                }
            }
            let origin = format!("{cname}.parameters");
            for (name, v) in &section.parameters {
                starts[i].push(fmu.typed(name, v, &origin)?);
                names[i].push(name.clone());
                check(name, &origin)?;
            }
            // the reference kind decides the selector
            if let Some(s) = selector.filter(|s| s.component == i) {
                let var = fmu.var(&s.name).filter(|v| {
                    matches!(v.kind, Kind::Integer | Kind::Enumeration(_))
                        && matches!(
                            v.causality,
                            fmi::fmi2::schema::Causality::Input
                                | fmi::fmi2::schema::Causality::Parameter
                        )
                });
                let var = var.ok_or_else(|| Error::Scenario(format!(
                    "{}: reference.selector {cname}.{}: {} has no Enumeration or Integer input or parameter {:?}",
                    system.source,
                    s.name,
                    fmu.model_identifier(),
                    s.name
                )))?;
                starts[i].push((var.vr, Typed::Integer(sc.reference.enum_value())));
                names[i].push(s.name.clone());
            }
        }
        Ok(Plan { sc, starts, names })
    }

    /// What the shared loop runs.
    pub fn setup<'a>(&'a self, links: &'a Links) -> Setup<'a> {
        let sc = &self.sc;
        Setup {
            algorithm: sc.algorithm,
            clock: sc.clock,
            start: sc.start_time,
            stop: sc.start_time + sc.duration,
            h: sc.step,
            steps: sc.num_steps(),
            starts: &self.starts,
            links,
        }
    }
}
