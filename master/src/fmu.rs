//! One loaded FMU: the fmi crate's import (FMI 2.0 or FMI 3.0, told by the archive's
//! modelDescription.xml), its variables by name and typed parameter setting. FMI 2.0
//! variables come from the crate's schema; FMI 3.0 ones are read from the XML text here (the
//! same facts: name, value reference, type, causality, variability, range, enumeration items),
//! so the rest of the master sees one [`Var`] whatever the version.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::{Causality, ScalarVariableElement, Variability};
use fmi::fmi3::import::Fmi3Import;
use fmi::traits::FmiImport;
use serde_json::Value;

use crate::{Error, Typed};

/// The type of a scalar variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    /// Items `(name, value)` of its declared type.
    Enumeration(Vec<(String, i32)>),
}

impl Kind {
    pub fn as_str(&self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
            Kind::Enumeration(_) => "Enumeration",
        }
    }
}

/// A scalar variable of the modelDescription.
#[derive(Clone, Debug)]
pub struct Var {
    pub name: String,
    pub vr: u32,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Option<Variability>,
    /// `(min, max)` of a Real or Integer.
    pub range: (Option<f64>, Option<f64>),
}

/// What the Model Exchange interface of an FMU declares (its `<ModelExchange>` element and
/// the sizes of its model structure).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeInfo {
    /// Continuous states (FMI 2.0: `<Derivatives>` unknowns; FMI 3.0:
    /// `<ContinuousStateDerivative>` elements).
    pub states: usize,
    /// Event indicators (FMI 2.0: `numberOfEventIndicators`; FMI 3.0: `<EventIndicator>`).
    pub event_indicators: usize,
    /// `fmi2CompletedIntegratorStep` / `fmi3CompletedIntegratorStep` must be called after
    /// each accepted step (FMI 2.0: `completedIntegratorStepNotNeeded` false, its default;
    /// FMI 3.0: `needsCompletedIntegratorStep` true; a master may call it anyway).
    pub needs_completed_step: bool,
}

/// The Model Exchange interface of a modelDescription.xml, or None when it has none.
fn me_info(xml: &str) -> Result<Option<MeInfo>, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let (mut me, mut needs, mut nz_attr) = (false, true, None);
    let (mut states, mut indicators, mut in_derivatives) = (0usize, 0usize, false);
    let flag = |e: &quick_xml::events::BytesStart, key: &str| -> Option<bool> {
        e.try_get_attribute(key)
            .ok()
            .flatten()
            .map(|a| a.value.as_ref() == b"true")
    };
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(ref e) | Event::Empty(ref e) => match e.local_name().as_ref() {
                b"fmiModelDescription" => {
                    nz_attr = e
                        .try_get_attribute("numberOfEventIndicators")
                        .ok()
                        .flatten()
                        .and_then(|a| std::str::from_utf8(&a.value).ok()?.trim().parse().ok());
                }
                b"ModelExchange" => {
                    me = true;
                    if let Some(not_needed) = flag(e, "completedIntegratorStepNotNeeded") {
                        needs = !not_needed;
                    }
                    if let Some(n) = flag(e, "needsCompletedIntegratorStep") {
                        needs = n;
                    }
                }
                b"Derivatives" => in_derivatives = true,
                b"Unknown" if in_derivatives => states += 1,
                b"ContinuousStateDerivative" => states += 1,
                b"EventIndicator" => indicators += 1,
                _ => {}
            },
            Event::End(ref e) if e.local_name().as_ref() == b"Derivatives" => {
                in_derivatives = false
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(me.then_some(MeInfo {
        states,
        event_indicators: nz_attr.unwrap_or(indicators),
        needs_completed_step: needs,
    }))
}

/// The value references of the outputs whose `<ModelStructure>` entry declares dependencies
/// on no input (FMI 2.0 `<Outputs><Unknown index dependencies>`, the indices 1-based into the
/// ScalarVariables `vars`; FMI 3.0 `<Output valueReference dependencies>`, value references):
/// setting an input cannot change them. An entry without `dependencies` depends on every
/// known (FMI 2.0 section 2.2.8, FMI 3.0 section 2.4.8), as does one that names a variable
/// the list does not hold.
fn input_free_outputs(xml: &str, vars: &[Var], fmi3: bool) -> Result<HashSet<u32>, String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut out = HashSet::new();
    let (mut in_structure, mut in_outputs) = (false, false);
    let attr = |e: &quick_xml::events::BytesStart, key: &str| -> Result<Option<String>, String> {
        match e.try_get_attribute(key).map_err(|e| e.to_string())? {
            Some(a) => Ok(Some(
                a.unescape_value().map_err(|e| e.to_string())?.into_owned(),
            )),
            None => Ok(None),
        }
    };
    // the variable a known or an unknown names: a 1-based index (FMI 2.0), a value reference
    // (FMI 3.0)
    let named = |k: &str| -> Option<&Var> {
        let k: u32 = k.trim().parse().ok()?;
        if fmi3 {
            vars.iter().find(|v| v.vr == k)
        } else {
            vars.get((k as usize).checked_sub(1)?)
        }
    };
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(ref e) | Event::Empty(ref e) => match e.local_name().as_ref() {
                b"ModelStructure" => in_structure = true,
                b"Outputs" if in_structure => in_outputs = true,
                tag @ (b"Unknown" | b"Output")
                    if in_structure && (tag == b"Output" || in_outputs) =>
                {
                    let key = if fmi3 { "valueReference" } else { "index" };
                    let (Some(unknown), Some(deps)) = (attr(e, key)?, attr(e, "dependencies")?)
                    else {
                        continue;
                    };
                    let Some(v) = named(&unknown) else { continue };
                    let free = deps
                        .split_whitespace()
                        .all(|d| named(d).is_some_and(|k| k.causality != Causality::Input));
                    if free && v.causality == Causality::Output {
                        out.insert(v.vr);
                    }
                }
                _ => {}
            },
            Event::End(ref e) => match e.local_name().as_ref() {
                b"ModelStructure" => in_structure = false,
                b"Outputs" => in_outputs = false,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

/// The fmi crate's import of an FMU of either version.
pub enum Import {
    V2(Fmi2Import),
    V3(Fmi3Import),
}

/// A loaded (unzipped, parsed) FMU.
pub struct Fmu {
    /// The component's name in its system (messages, column prefixes).
    pub role: String,
    pub path: PathBuf,
    pub import: Import,
    pub vars: Vec<Var>,
    by_name: HashMap<String, usize>,
    model_identifier: String,
    /// FMI 3.0: the status categories the FMU declares (`logStatusWarning`, `logStatusDiscard`,
    /// `logStatusError`), switched on after every instantiation and reset (FMI 3.0 section
    /// 2.3.1: with `loggingOn = false` an FMU never calls logMessage, not even for an error).
    pub status_categories: Vec<String>,
    /// Its Model Exchange interface, when it has one.
    pub me: Option<MeInfo>,
    /// The outputs that depend on no input ([`input_free_outputs`]).
    input_free: HashSet<u32>,
}

/// The FMI 3.0 log categories that carry a non-OK status.
pub const FMI3_STATUS_CATEGORIES: [&str; 3] =
    ["logStatusWarning", "logStatusDiscard", "logStatusError"];

/// Variable name -> declaredType of its `<Enumeration>`.
type VarTypes = HashMap<String, String>;
/// Enumeration type name -> its items `(name, value)`.
type TypeItems = HashMap<String, Vec<(String, i32)>>;
/// Variable name -> `(min, max)` of its `<Real>` / `<Integer>` (fmi-schema 0.8 drops them).
type Ranges = HashMap<String, (Option<f64>, Option<f64>)>;

/// `declaredType` of each Enumeration variable and the items of each enumeration type, read
/// from the XML text (fmi-schema 0.8 parses `<Enumeration>` as an empty element).
fn enumerations(xml: &str) -> Result<(VarTypes, TypeItems, Ranges), String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut var_types = HashMap::new();
    let mut type_items = TypeItems::new();
    let mut ranges = Ranges::new();
    let mut cur_var: Option<String> = None;
    let mut cur_type: Option<String> = None;
    let attr = |e: &quick_xml::events::BytesStart, key: &str| -> Result<Option<String>, String> {
        match e.try_get_attribute(key).map_err(|e| e.to_string())? {
            Some(a) => Ok(Some(
                a.unescape_value().map_err(|e| e.to_string())?.into_owned(),
            )),
            None => Ok(None),
        }
    };
    loop {
        let ev = reader.read_event().map_err(|e| e.to_string())?;
        match ev {
            Event::Start(ref e) | Event::Empty(ref e) => match e.local_name().as_ref() {
                b"ScalarVariable" => cur_var = attr(e, "name")?,
                b"SimpleType" | b"EnumerationType" => cur_type = attr(e, "name")?,
                b"Enumeration" if cur_var.is_none() => {
                    // FMI 3.0: <Enumeration name=... declaredType=...> is the variable
                    if let (Some(v), Some(t)) = (attr(e, "name")?, attr(e, "declaredType")?) {
                        var_types.insert(v, t);
                    }
                }
                b"Float64" | b"Int32" => {
                    if let Some(v) = attr(e, "name")? {
                        let num = |a: Option<String>| a.and_then(|x| x.trim().parse::<f64>().ok());
                        let (lo, hi) = (num(attr(e, "min")?), num(attr(e, "max")?));
                        if lo.is_some() || hi.is_some() {
                            ranges.insert(v, (lo, hi));
                        }
                    }
                }
                b"Enumeration" => {
                    if let (Some(v), Some(t)) = (&cur_var, attr(e, "declaredType")?) {
                        var_types.insert(v.clone(), t);
                    }
                }
                b"Real" | b"Integer" => {
                    if let Some(v) = &cur_var {
                        let num = |a: Option<String>| a.and_then(|x| x.trim().parse::<f64>().ok());
                        let (lo, hi) = (num(attr(e, "min")?), num(attr(e, "max")?));
                        if lo.is_some() || hi.is_some() {
                            ranges.insert(v.clone(), (lo, hi));
                        }
                    }
                }
                b"Item" => {
                    if let Some(t) = &cur_type {
                        let name = attr(e, "name")?.unwrap_or_default();
                        let value = attr(e, "value")?
                            .and_then(|v| v.trim().parse::<i32>().ok())
                            .ok_or_else(|| {
                                format!(
                                    "enumeration type {t:?}: item {name:?} has no integer value"
                                )
                            })?;
                        type_items.entry(t.clone()).or_default().push((name, value));
                    }
                }
                _ => {}
            },
            Event::End(ref e) => match e.local_name().as_ref() {
                b"ScalarVariable" => cur_var = None,
                b"SimpleType" | b"EnumerationType" => cur_type = None,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    Ok((var_types, type_items, ranges))
}

/// The scalar variables of an FMI 3.0 modelDescription.xml, in document order: `(name,
/// value reference, element, causality, variability)` of every `Float64`, `Int32`, `Boolean`,
/// `String` and `Enumeration` under `ModelVariables` (other types would be refused by the
/// loop's wiring and parameter checks), and the CoSimulation model identifier.
type Fmi3Row = (String, u32, String, String, Option<String>);

fn fmi3_variables(xml: &str) -> Result<(Vec<Fmi3Row>, String), String> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut rows = Vec::new();
    let mut id = String::new();
    let mut in_vars = false;
    let attr = |e: &quick_xml::events::BytesStart, key: &str| -> Result<Option<String>, String> {
        match e.try_get_attribute(key).map_err(|e| e.to_string())? {
            Some(a) => Ok(Some(
                a.unescape_value().map_err(|e| e.to_string())?.into_owned(),
            )),
            None => Ok(None),
        }
    };
    loop {
        match reader.read_event().map_err(|e| e.to_string())? {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let tag = e.local_name();
                let tag = std::str::from_utf8(tag.as_ref()).unwrap_or("");
                match tag {
                    "ModelVariables" => in_vars = true,
                    "CoSimulation" => id = attr(e, "modelIdentifier")?.unwrap_or_default(),
                    "Float32" | "Float64" | "Int8" | "UInt8" | "Int16" | "UInt16" | "Int32"
                    | "UInt32" | "Int64" | "UInt64" | "Boolean" | "String" | "Binary" | "Clock"
                    | "Enumeration"
                        if in_vars =>
                    {
                        let name = attr(e, "name")?.ok_or("a variable has no name")?;
                        let vr = attr(e, "valueReference")?
                            .and_then(|v| v.trim().parse::<u32>().ok())
                            .ok_or_else(|| format!("variable {name:?} has no valueReference"))?;
                        let causality = attr(e, "causality")?.unwrap_or_else(|| "local".into());
                        rows.push((
                            name,
                            vr,
                            tag.to_string(),
                            causality,
                            attr(e, "variability")?,
                        ));
                    }
                    _ => {}
                }
            }
            Event::End(ref e) if e.local_name().as_ref() == b"ModelVariables" => in_vars = false,
            Event::Eof => break,
            _ => {}
        }
    }
    Ok((rows, id))
}

impl Fmu {
    /// Unzip and parse an FMU through the fmi crate (FMI 2.0 or FMI 3.0).
    pub fn load(role: &str, path: &Path) -> Result<Fmu, Error> {
        if !path.is_file() {
            return Err(Error::Fmu {
                path: path.to_path_buf(),
                // the hint only for the repository's own FMUs (a mistyped --plant is not
                // helped by building)
                msg: if is_ours(path) {
                    "not found (run scripts/build_fmus.sh first)".into()
                } else {
                    "not found".into()
                },
            });
        }
        let fail = |msg: String| Error::Fmu {
            path: path.to_path_buf(),
            msg,
        };
        let version = fmi::import::peek_descr_path(path)
            .map_err(|e| {
                fail(format!(
                    "cannot be read as an FMU (a zip archive with a modelDescription.xml; \
                     damaged or truncated?): {e}"
                ))
            })?
            .fmi_version;
        let (import, archive) = if version.starts_with("3.") {
            let i: Fmi3Import = fmi::import::from_path(path)
                .map_err(|e| fail(format!("the fmi crate cannot import it: {e}")))?;
            let dir = i.archive_path().to_path_buf();
            (Import::V3(i), dir)
        } else {
            let i: Fmi2Import = fmi::import::from_path(path)
                .map_err(|e| fail(format!("the fmi crate cannot import it: {e}")))?;
            if i.model_description().co_simulation.is_none() {
                return Err(fail("it has no CoSimulation interface".into()));
            }
            let dir = i.archive_path().to_path_buf();
            (Import::V2(i), dir)
        };
        let xml_path = archive.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| fail(format!("cannot read its modelDescription.xml: {e}")))?;
        let (var_types, type_items, ranges) =
            enumerations(&xml).map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
        let me = me_info(&xml).map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
        let items_of = |name: &str| -> Vec<(String, i32)> {
            var_types
                .get(name)
                .and_then(|t| type_items.get(t))
                .cloned()
                .unwrap_or_default()
        };

        let mut vars = Vec::new();
        let model_identifier;
        let mut status_categories = vec![];
        match &import {
            Import::V2(i) => {
                let md = i.model_description();
                model_identifier = md
                    .co_simulation
                    .as_ref()
                    .map(|c| c.model_identifier.clone())
                    .unwrap_or_default();
                for sv in &md.model_variables.variables {
                    let kind = match &sv.elem {
                        ScalarVariableElement::Real(_) => Kind::Real,
                        ScalarVariableElement::Integer(_) => Kind::Integer,
                        ScalarVariableElement::Boolean(_) => Kind::Boolean,
                        ScalarVariableElement::String => Kind::String,
                        ScalarVariableElement::Enumeration => Kind::Enumeration(items_of(&sv.name)),
                    };
                    vars.push(Var {
                        name: sv.name.clone(),
                        vr: sv.value_reference,
                        kind,
                        causality: sv.causality.clone(),
                        variability: sv.variability,
                        range: ranges.get(&sv.name).copied().unwrap_or((None, None)),
                    });
                }
            }
            Import::V3(i) => {
                status_categories = i
                    .model_description()
                    .log_categories
                    .iter()
                    .flat_map(|c| &c.categories)
                    .map(|c| c.name.clone())
                    .filter(|n| FMI3_STATUS_CATEGORIES.contains(&n.as_str()))
                    .collect();
                let (rows, id) =
                    fmi3_variables(&xml).map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
                if id.is_empty() {
                    return Err(fail("it has no CoSimulation interface".into()));
                }
                model_identifier = id;
                for (name, vr, tag, causality, variability) in rows {
                    let kind = match tag.as_str() {
                        "Float64" => Kind::Real,
                        "Int32" => Kind::Integer,
                        "Boolean" => Kind::Boolean,
                        "Enumeration" => Kind::Enumeration(items_of(&name)),
                        // every other type: not a number the loop moves or sets (no column)
                        _ => Kind::String,
                    };
                    let causality = match causality.as_str() {
                        "parameter" | "structuralParameter" => Causality::Parameter,
                        "calculatedParameter" => Causality::CalculatedParameter,
                        "input" => Causality::Input,
                        "output" => Causality::Output,
                        "independent" => Causality::Independent,
                        _ => Causality::Local,
                    };
                    let variability = variability.as_deref().map(|v| match v {
                        "constant" => Variability::Constant,
                        "fixed" => Variability::Fixed,
                        "tunable" => Variability::Tunable,
                        "discrete" => Variability::Discrete,
                        _ => Variability::Continuous,
                    });
                    let range = ranges.get(&name).copied().unwrap_or((None, None));
                    vars.push(Var {
                        name,
                        vr,
                        kind,
                        causality,
                        variability,
                        range,
                    });
                }
            }
        }
        let lib = match &import {
            Import::V2(i) => i.shared_lib_path(&model_identifier),
            Import::V3(i) => i.shared_lib_path(&model_identifier),
        }
        .map_err(|e| fail(format!("no binary for this platform: {e}")))?;
        // (relative to the extracted archive, as the crate's `binding` joins it)
        let lib = archive.join(lib);
        let fmi = fmu_binary::FmiVersion::of(&version)
            .ok_or_else(|| fail(format!("FMI {version}: neither 2.0 nor 3.0")))?;
        check_binary(&archive, &lib, fmi).map_err(fail)?;
        let by_name = vars
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        let input_free = input_free_outputs(&xml, &vars, matches!(import, Import::V3(_)))
            .map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
        Ok(Fmu {
            role: role.to_string(),
            path: path.to_path_buf(),
            import,
            vars,
            by_name,
            model_identifier,
            status_categories,
            me,
            input_free,
        })
    }

    /// Whether output `v` is declared to depend on no input (its `<ModelStructure>` entry):
    /// setting inputs leaves it as it is.
    pub fn depends_on_no_input(&self, v: &Var) -> bool {
        self.input_free.contains(&v.vr)
    }

    /// The FMI version of the FMU: 2 or 3.
    pub fn fmi_version(&self) -> u8 {
        match self.import {
            Import::V2(_) => 2,
            Import::V3(_) => 3,
        }
    }

    /// The value references of the Enumeration variables (FMI 3.0 sets them as Int64).
    pub fn enum_vrs(&self) -> Vec<u32> {
        self.vars
            .iter()
            .filter(|v| matches!(v.kind, Kind::Enumeration(_)))
            .map(|v| v.vr)
            .collect()
    }

    /// The model identifier of the CoSimulation interface.
    pub fn model_identifier(&self) -> &str {
        &self.model_identifier
    }

    pub fn var(&self, name: &str) -> Option<&Var> {
        self.by_name.get(name).map(|&i| &self.vars[i])
    }

    /// The variable `name` as a system's lookup sees it ([`cosim::Links::resolve`]).
    pub fn port(&self, name: &str) -> Option<cosim::Port> {
        let v = self.var(name)?;
        Some(cosim::Port {
            vr: v.vr,
            causality: match v.causality {
                Causality::Input => cosim::Causality::Input,
                Causality::Output => cosim::Causality::Output,
                Causality::Parameter => cosim::Causality::Parameter,
                _ => cosim::Causality::Other,
            },
            ty: match v.kind {
                Kind::Real => cosim::VarType::Real,
                Kind::Integer => cosim::VarType::Integer,
                Kind::Boolean => cosim::VarType::Boolean,
                Kind::Enumeration(_) => cosim::VarType::Enumeration,
                Kind::String => cosim::VarType::Other,
            },
        })
    }

    /// Outputs in modelDescription order.
    pub fn outputs(&self) -> impl Iterator<Item = &Var> {
        self.vars
            .iter()
            .filter(|v| v.causality == Causality::Output)
    }

    /// Check a JSON value against the variable `name` (which must be a parameter or an input).
    pub fn typed(&self, name: &str, value: &Value, origin: &str) -> Result<(u32, Typed), Error> {
        let bad = |msg: String| Error::Parameter(format!("{origin}: {msg}"));
        let v = self.var(name).ok_or_else(|| {
            let hint = crate::scenario::did_you_mean(
                name,
                self.vars
                    .iter()
                    .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
                    .map(|v| v.name.as_str()),
            );
            bad(format!(
                "{} {} has no variable {name:?}{hint}",
                self.model_identifier(),
                self.role
            ))
        })?;
        if !matches!(v.causality, Causality::Parameter | Causality::Input)
            || v.variability == Some(Variability::Constant)
        {
            return Err(bad(format!(
                "{}.{name} has causality {}; only parameters and inputs take start values",
                self.role, v.causality
            )));
        }
        let typed = match &v.kind {
            Kind::Real => match value.as_f64() {
                Some(x) if x.is_finite() && !value.is_boolean() => Typed::Real(x),
                _ => return Err(bad(format!("{name} is a Real, got {value}"))),
            },
            Kind::Integer => match value.as_i64().and_then(|i| i32::try_from(i).ok()) {
                Some(i) => Typed::Integer(i),
                None => return Err(bad(format!("{name} is an Integer, got {value}"))),
            },
            Kind::Boolean => match value.as_bool() {
                Some(b) => Typed::Boolean(b),
                None => {
                    return Err(bad(format!(
                        "{name} is a Boolean: give true or false, got {value}"
                    )))
                }
            },
            Kind::Enumeration(items) => {
                let listing = || {
                    items
                        .iter()
                        .map(|(n, v)| format!("{n} = {v}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                if let Some(s) = value.as_str() {
                    match items.iter().find(|(n, _)| n == s) {
                        Some((_, i)) => Typed::Integer(*i),
                        None => {
                            return Err(bad(format!(
                                "{name} has no item {s:?} (items: {})",
                                listing()
                            )))
                        }
                    }
                } else if let Some(i) = value.as_i64().and_then(|i| i32::try_from(i).ok()) {
                    if !items.is_empty() && !items.iter().any(|(_, v)| *v == i) {
                        return Err(bad(format!(
                            "{name} has no item with value {i} (items: {})",
                            listing()
                        )));
                    }
                    Typed::Integer(i)
                } else {
                    return Err(bad(format!(
                        "{name} is an Enumeration: give an item name or its integer (items: {}), got {value}",
                        listing()
                    )));
                }
            }
            Kind::String => {
                return Err(bad(format!(
                    "{name} is a String; this master sets no String variables"
                )))
            }
        };
        let x = match typed {
            Typed::Real(x) => Some(x),
            Typed::Integer(i) if v.kind == Kind::Integer => Some(i as f64),
            _ => None,
        };
        if let Some(x) = x {
            if let Some(lo) = v.range.0.filter(|&lo| x < lo) {
                return Err(bad(format!(
                    "{name} = {x} is below its minimum {lo} (modelDescription.xml)"
                )));
            }
            if let Some(hi) = v.range.1.filter(|&hi| x > hi) {
                return Err(bad(format!(
                    "{name} = {x} is above its maximum {hi} (modelDescription.xml)"
                )));
            }
        }
        Ok((v.vr, typed))
    }
}

/// The shared library the fmi crate will load (`lib`, inside the extracted `archive`), checked
/// before it is loaded: there, readable, and whole for this platform (fmu-binary's checks), so
/// that a damaged FMU is a message and not a crash of the master (SIGBUS in `dlopen`).
fn check_binary(archive: &Path, lib: &Path, fmi: fmu_binary::FmiVersion) -> Result<(), String> {
    let rel = lib
        .strip_prefix(archive)
        .unwrap_or(lib)
        .display()
        .to_string();
    if !lib.is_file() {
        let mut have: Vec<String> = std::fs::read_dir(archive.join("binaries"))
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .filter(|e| e.path().is_dir())
                    .map(|e| e.file_name().to_string_lossy().into_owned())
                    .collect()
            })
            .unwrap_or_default();
        have.sort();
        return Err(format!(
            "it has no binary for this platform ({rel}); its binaries/ holds: {}",
            if have.is_empty() {
                "nothing".to_string()
            } else {
                have.join(", ")
            }
        ));
    }
    fmu_binary::check_file(lib, fmi).map_err(|e| format!("its binary {rel} {e}"))
}

/// Whether `path` is one of the FMUs scripts/build_fmus.sh packs (dist/ or dist/fmi3/).
fn is_ours(path: &Path) -> bool {
    let dist = crate::repo_root().join("dist");
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    abs.parent()
        .is_some_and(|d| d == dist || d == dist.join("fmi3"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi::fmi2::schema::Causality as C;

    fn var(name: &str, vr: u32, causality: C) -> Var {
        Var {
            name: name.into(),
            vr,
            kind: Kind::Real,
            causality,
            variability: None,
            range: (None, None),
        }
    }

    /// Inputs u (1), v (2); state-like local s (3); outputs a..e (4..8), one entry each.
    fn vars() -> Vec<Var> {
        vec![
            var("u", 10, C::Input),
            var("v", 11, C::Input),
            var("s", 12, C::Local),
            var("a", 13, C::Output),
            var("b", 14, C::Output),
            var("c", 15, C::Output),
            var("d", 16, C::Output),
            var("e", 17, C::Output),
        ]
    }

    #[test]
    fn outputs_free_of_inputs_by_their_declared_dependencies() {
        // FMI 2.0: indices; a none, b the local, c an input, d no attribute (all knowns), e
        // a known the list does not hold; the derivatives' and initial unknowns' are not
        // outputs
        let xml2 = r#"<fmiModelDescription><ModelStructure><Outputs>
            <Unknown index="4" dependencies=""/><Unknown index="5" dependencies="3"/>
            <Unknown index="6" dependencies="3 1"/><Unknown index="7"/>
            <Unknown index="8" dependencies="99"/></Outputs>
            <Derivatives><Unknown index="3" dependencies=""/></Derivatives>
            <InitialUnknowns><Unknown index="7" dependencies=""/></InitialUnknowns>
            </ModelStructure></fmiModelDescription>"#;
        let free = input_free_outputs(xml2, &vars(), false).unwrap();
        assert_eq!(free, HashSet::from([13, 14]));
        // FMI 3.0: value references
        let xml3 = r#"<fmiModelDescription><ModelStructure>
            <Output valueReference="13" dependencies=""/>
            <Output valueReference="14" dependencies="12"/>
            <Output valueReference="15" dependencies="12 11"/><Output valueReference="16"/>
            <ContinuousStateDerivative valueReference="12" dependencies=""/>
            <InitialUnknown valueReference="17" dependencies=""/>
            </ModelStructure></fmiModelDescription>"#;
        let free = input_free_outputs(xml3, &vars(), true).unwrap();
        assert_eq!(free, HashSet::from([13, 14]));
    }
}
