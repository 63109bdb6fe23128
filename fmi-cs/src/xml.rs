//! `modelDescription.xml` generated from a model's variable table (FMI 2.0, co-simulation).

use std::io;

use quick_xml::Writer;
use sha2::{Digest, Sha256};

use crate::log::STANDARD_CATEGORIES;
use crate::model::{Causality, Initial, Model, Var, VarType, Variability};

type W = Writer<Vec<u8>>;
type Attrs = Vec<(&'static str, String)>;
type Inner<'a> = &'a dyn Fn(&mut W) -> io::Result<()>;

/// Format a Real the way the XML carries it (shortest representation that round-trips).
pub fn real_str(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

fn causality_str(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn variability_str(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

fn initial_str(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// SI base-unit exponents `(kg, m, s, A, K, mol, cd, rad)` of a unit string such as
/// `m/s2`, `N.m.s2` or `kg.m2`: factors joined by `.`, an optional `/` before the
/// denominator, each factor a symbol with an optional integer exponent. A unit with a
/// `sqrt(...)` factor (half-integer exponents, e.g. Levant gains in `sqrt(m)/s`) is checked
/// for known symbols and gives `None`: FMI 2.0's `BaseUnit` has integer exponents only.
pub fn base_units(unit: &str) -> Result<Option<[i32; 8]>, String> {
    if unit.contains("sqrt(") {
        let plain = unit.replace("sqrt(", "").replace(')', "");
        return integer_base_units(&plain).map(|_| None);
    }
    integer_base_units(unit).map(Some)
}

fn integer_base_units(unit: &str) -> Result<[i32; 8], String> {
    let mut exps = [0i32; 8];
    let (num, den) = match unit.split_once('/') {
        Some((n, d)) => (n, Some(d)),
        None => (unit, None),
    };
    let mut add = |factors: &str, sign: i32| -> Result<(), String> {
        for f in factors.split('.') {
            if f == "1" {
                continue; // dimensionless factor, as in "1" or "1/s"
            }
            let split = f
                .find(|c: char| c.is_ascii_digit() || c == '-')
                .unwrap_or(f.len());
            let (sym, pow) = f.split_at(split);
            let pow: i32 = if pow.is_empty() {
                1
            } else {
                pow.parse()
                    .map_err(|_| format!("bad exponent in unit {unit}"))?
            };
            let e: [i32; 8] = match sym {
                "kg" => [1, 0, 0, 0, 0, 0, 0, 0],
                "m" => [0, 1, 0, 0, 0, 0, 0, 0],
                "s" => [0, 0, 1, 0, 0, 0, 0, 0],
                "A" => [0, 0, 0, 1, 0, 0, 0, 0],
                "K" => [0, 0, 0, 0, 1, 0, 0, 0],
                "mol" => [0, 0, 0, 0, 0, 1, 0, 0],
                "cd" => [0, 0, 0, 0, 0, 0, 1, 0],
                "rad" => [0, 0, 0, 0, 0, 0, 0, 1],
                "N" => [1, 1, -2, 0, 0, 0, 0, 0],
                _ => return Err(format!("unknown unit symbol {sym:?} in unit {unit:?}")),
            };
            for (x, y) in exps.iter_mut().zip(e) {
                *x += sign * pow * y;
            }
        }
        Ok(())
    };
    add(num, 1)?;
    if let Some(d) = den {
        add(d, -1)?;
    }
    Ok(exps)
}

fn elem(w: &mut W, name: &str, attrs: &Attrs, inner: Option<Inner<'_>>) -> io::Result<()> {
    let mut e = w.create_element(name);
    for (k, v) in attrs {
        e = e.with_attribute((*k, v.as_str()));
    }
    match inner {
        None => e.write_empty().map(|_| ()),
        Some(f) => e.write_inner_content(|w| f(w)).map(|_| ()),
    }
}

fn start_str(v: &Var, x: f64) -> String {
    match v.ty {
        VarType::Real => real_str(x),
        VarType::Integer | VarType::Enumeration(_) => format!("{}", x as i64),
        VarType::Boolean => (if x != 0.0 { "true" } else { "false" }).to_string(),
    }
}

fn write_variable<M: Model>(w: &mut W, v: &Var) -> io::Result<()> {
    let mut attrs: Attrs = vec![
        ("name", v.name.to_string()),
        ("valueReference", v.vr.to_string()),
    ];
    if !v.description.is_empty() {
        attrs.push(("description", v.description.to_string()));
    }
    attrs.push(("causality", causality_str(v.causality).into()));
    attrs.push(("variability", variability_str(v.variability).into()));
    if let Some(i) = v.initial {
        attrs.push(("initial", initial_str(i).into()));
    }
    let (tag, mut t_attrs): (&str, Attrs) = match v.ty {
        VarType::Real => ("Real", vec![]),
        VarType::Integer => ("Integer", vec![]),
        VarType::Boolean => ("Boolean", vec![]),
        VarType::Enumeration(t) => (
            "Enumeration",
            vec![("declaredType", M::INFO.enum_types[t].name.to_string())],
        ),
    };
    if let (VarType::Real, Some(u)) = (v.ty, v.unit) {
        t_attrs.push(("unit", u.to_string()));
    }
    if let Some(s) = v.start {
        t_attrs.push(("start", start_str(v, s)));
    }
    if !matches!(v.ty, VarType::Boolean) {
        if let Some(m) = v.min {
            t_attrs.push(("min", start_str(v, m)));
        }
        if let Some(m) = v.max {
            t_attrs.push(("max", start_str(v, m)));
        }
    }
    let inner = |w: &mut W| elem(w, tag, &t_attrs, None);
    elem(w, "ScalarVariable", &attrs, Some(&inner))
}

fn write_md<M: Model>(guid: &str) -> io::Result<Vec<u8>> {
    let info = M::INFO;
    let vars = M::VARIABLES;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.get_mut()
        .extend_from_slice(b"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let root: Attrs = vec![
        ("fmiVersion", "2.0".into()),
        ("modelName", info.model_name.into()),
        ("guid", guid.into()),
        ("description", info.description.into()),
        ("author", info.author.into()),
        ("version", info.version.into()),
        ("generationTool", "fmi-cs (quadrotor FMUs, Rust)".into()),
        ("variableNamingConvention", "flat".into()),
        ("numberOfEventIndicators", "0".into()),
    ];
    let body = |w: &mut W| -> io::Result<()> {
        let cs: Attrs = vec![
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "false".into()),
        ];
        elem(w, "CoSimulation", &cs, None)?;

        // UnitDefinitions: every unit used, once, in first-use order
        let mut units: Vec<&str> = Vec::new();
        for v in vars {
            if let (VarType::Real, Some(u)) = (v.ty, v.unit) {
                if !units.contains(&u) {
                    units.push(u);
                }
            }
        }
        if !units.is_empty() {
            let defs = |w: &mut W| -> io::Result<()> {
                for u in &units {
                    let Some(e) = base_units(u).map_err(io::Error::other)? else {
                        // half-integer exponents (e.g. Levant gains) have no BaseUnit in FMI 2.0
                        elem(w, "Unit", &vec![("name", u.to_string())], None)?;
                        continue;
                    };
                    let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
                    let bu: Attrs = names
                        .iter()
                        .zip(e)
                        .filter(|(_, x)| *x != 0)
                        .map(|(n, x)| (*n, x.to_string()))
                        .collect();
                    let inner = |w: &mut W| elem(w, "BaseUnit", &bu, None);
                    elem(w, "Unit", &vec![("name", u.to_string())], Some(&inner))?;
                }
                Ok(())
            };
            elem(w, "UnitDefinitions", &vec![], Some(&defs))?;
        }

        if !info.enum_types.is_empty() {
            let types = |w: &mut W| -> io::Result<()> {
                for t in info.enum_types {
                    let items = |w: &mut W| -> io::Result<()> {
                        let en = |w: &mut W| -> io::Result<()> {
                            for (name, value, desc) in t.items {
                                let mut a: Attrs =
                                    vec![("name", name.to_string()), ("value", value.to_string())];
                                if !desc.is_empty() {
                                    a.push(("description", desc.to_string()));
                                }
                                elem(w, "Item", &a, None)?;
                            }
                            Ok(())
                        };
                        elem(w, "Enumeration", &vec![], Some(&en))
                    };
                    let mut a: Attrs = vec![("name", t.name.to_string())];
                    if !t.description.is_empty() {
                        a.push(("description", t.description.to_string()));
                    }
                    elem(w, "SimpleType", &a, Some(&items))?;
                }
                Ok(())
            };
            elem(w, "TypeDefinitions", &vec![], Some(&types))?;
        }

        let cats = |w: &mut W| -> io::Result<()> {
            for (name, desc) in STANDARD_CATEGORIES {
                elem(
                    w,
                    "Category",
                    &vec![
                        ("name", name.to_string()),
                        ("description", desc.to_string()),
                    ],
                    None,
                )?;
            }
            for c in info.log_categories {
                elem(
                    w,
                    "Category",
                    &vec![
                        ("name", c.name.to_string()),
                        ("description", c.description.to_string()),
                    ],
                    None,
                )?;
            }
            Ok(())
        };
        elem(w, "LogCategories", &vec![], Some(&cats))?;

        let de: Attrs = vec![
            ("startTime", real_str(info.default_start_time)),
            ("stopTime", real_str(info.default_stop_time)),
            ("stepSize", real_str(info.default_step_size)),
        ];
        elem(w, "DefaultExperiment", &de, None)?;

        let mv = |w: &mut W| -> io::Result<()> {
            for v in vars {
                write_variable::<M>(w, v)?;
            }
            Ok(())
        };
        elem(w, "ModelVariables", &vec![], Some(&mv))?;

        let ms = |w: &mut W| -> io::Result<()> {
            let outputs: Vec<&Var> = vars
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .collect();
            if !outputs.is_empty() {
                let outs = |w: &mut W| -> io::Result<()> {
                    for v in &outputs {
                        let deps: Vec<String> =
                            v.depends_on.iter().map(|d| (d + 1).to_string()).collect();
                        let mut a: Attrs = vec![
                            ("index", (v.vr + 1).to_string()),
                            ("dependencies", deps.join(" ")),
                        ];
                        if !deps.is_empty() {
                            a.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
                        }
                        elem(w, "Unknown", &a, None)?;
                    }
                    Ok(())
                };
                elem(w, "Outputs", &vec![], Some(&outs))?;
            }
            // Initial unknowns: outputs (initial = calculated by default) and calculated
            // parameters. No `dependencies` attribute: each may depend on every known.
            let init: Vec<&Var> = vars
                .iter()
                .filter(|v| {
                    (v.causality == Causality::Output && v.initial != Some(Initial::Exact))
                        || v.causality == Causality::CalculatedParameter
                })
                .collect();
            if !init.is_empty() {
                let iu = |w: &mut W| -> io::Result<()> {
                    for v in &init {
                        elem(w, "Unknown", &vec![("index", (v.vr + 1).to_string())], None)?;
                    }
                    Ok(())
                };
                elem(w, "InitialUnknowns", &vec![], Some(&iu))?;
            }
            Ok(())
        };
        elem(w, "ModelStructure", &vec![], Some(&ms))?;
        Ok(())
    };
    elem(&mut w, "fmiModelDescription", &root, Some(&body))?;
    let mut out = w.into_inner();
    out.push(b'\n');
    Ok(out)
}

/// The model's GUID: derived from everything else in its modelDescription.xml, so it changes
/// exactly when the interface changes.
///
/// Computed once per process and kept in [`Model::guid_cell`]; [`compute_guid`] computes it.
pub fn guid<M: Model>() -> &'static str {
    let bytes = M::guid_cell().get_or_init(|| {
        let g = compute_guid::<M>();
        let mut b = [0u8; GUID_LEN];
        b.copy_from_slice(g.as_bytes());
        b
    });
    std::str::from_utf8(bytes).expect("a GUID is ASCII")
}

/// Length of a GUID string: `{8-4-4-4-12}` hex digits.
pub const GUID_LEN: usize = 38;

/// Compute the GUID: write the modelDescription without it and hash that (SHA-256, the first
/// 16 bytes as a braced UUID-style string).
pub fn compute_guid<M: Model>() -> String {
    let body = write_md::<M>("").expect("modelDescription generation failed");
    let h = Sha256::digest(&body);
    let hex: String = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The complete `modelDescription.xml` of model `M`.
pub fn model_description<M: Model>() -> String {
    let bytes = write_md::<M>(guid::<M>()).expect("modelDescription generation failed");
    String::from_utf8(bytes).expect("modelDescription is UTF-8")
}
