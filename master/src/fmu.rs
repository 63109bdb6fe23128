//! One loaded FMU: the fmi crate's import, its variables by name (from the crate's
//! modelDescription schema) and typed parameter setting.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::schema::{Causality, ScalarVariableElement, Variability};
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

/// A loaded (unzipped, parsed) FMU.
pub struct Fmu {
    /// Which side of the loop: "plant" or "controller" (messages, column prefixes).
    pub role: &'static str,
    pub path: PathBuf,
    pub import: Fmi2Import,
    pub vars: Vec<Var>,
    by_name: HashMap<String, usize>,
}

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
                b"SimpleType" => cur_type = attr(e, "name")?,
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
                b"SimpleType" => cur_type = None,
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    Ok((var_types, type_items, ranges))
}

impl Fmu {
    /// Unzip and parse an FMU through the fmi crate.
    pub fn load(role: &'static str, path: &Path) -> Result<Fmu, Error> {
        if !path.is_file() {
            return Err(Error::Fmu {
                path: path.to_path_buf(),
                msg: "not found (run scripts/build_fmus.sh first)".into(),
            });
        }
        let fail = |msg: String| Error::Fmu {
            path: path.to_path_buf(),
            msg,
        };
        let import: Fmi2Import = fmi::import::from_path(path)
            .map_err(|e| fail(format!("the fmi crate cannot import it: {e}")))?;
        let md = import.model_description();
        if md.co_simulation.is_none() {
            return Err(fail("it has no CoSimulation interface".into()));
        }
        let xml_path = import.archive_path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| fail(format!("cannot read its modelDescription.xml: {e}")))?;
        let (var_types, type_items, ranges) =
            enumerations(&xml).map_err(|e| fail(format!("modelDescription.xml: {e}")))?;

        let mut vars = Vec::with_capacity(md.model_variables.variables.len());
        let mut by_name = HashMap::new();
        for sv in &md.model_variables.variables {
            let kind = match &sv.elem {
                ScalarVariableElement::Real(_) => Kind::Real,
                ScalarVariableElement::Integer(_) => Kind::Integer,
                ScalarVariableElement::Boolean(_) => Kind::Boolean,
                ScalarVariableElement::String => Kind::String,
                ScalarVariableElement::Enumeration => {
                    let items = var_types
                        .get(&sv.name)
                        .and_then(|t| type_items.get(t))
                        .cloned()
                        .unwrap_or_default();
                    Kind::Enumeration(items)
                }
            };
            by_name.insert(sv.name.clone(), vars.len());
            vars.push(Var {
                name: sv.name.clone(),
                vr: sv.value_reference,
                kind,
                causality: sv.causality.clone(),
                variability: sv.variability,
                range: ranges.get(&sv.name).copied().unwrap_or((None, None)),
            });
        }
        Ok(Fmu {
            role,
            path: path.to_path_buf(),
            import,
            vars,
            by_name,
        })
    }

    /// The model identifier of the CoSimulation interface.
    pub fn model_identifier(&self) -> &str {
        self.import
            .model_description()
            .co_simulation
            .as_ref()
            .map(|c| c.model_identifier.as_str())
            .unwrap_or("")
    }

    pub fn var(&self, name: &str) -> Option<&Var> {
        self.by_name.get(name).map(|&i| &self.vars[i])
    }

    /// A variable the wiring needs: Real with this causality.
    pub fn wired_real(&self, name: &str, causality: Causality) -> Result<u32, Error> {
        let v = self.var(name).ok_or_else(|| Error::Fmu {
            path: self.path.clone(),
            msg: format!(
                "the {} has no variable {name:?} that the loop wires",
                self.role
            ),
        })?;
        if v.kind != Kind::Real || v.causality != causality {
            return Err(Error::Fmu {
                path: self.path.clone(),
                msg: format!(
                    "{}.{name} is a {} {}, the loop needs a Real {causality}",
                    self.role,
                    v.kind.as_str(),
                    v.causality
                ),
            });
        }
        Ok(v.vr)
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
            let mut close: Vec<&str> = self
                .vars
                .iter()
                .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
                .map(|v| v.name.as_str())
                .filter(|n| n.contains(name) || name.contains(*n))
                .take(5)
                .collect();
            close.sort_unstable();
            let hint = if close.is_empty() {
                String::new()
            } else {
                format!(" (did you mean one of: {}?)", close.join(", "))
            };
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
