//! `modelDescription.xml` generated from a model's variable table (FMI 2.0, co-simulation).

use std::io;

use quick_xml::Writer;
use sha2::{Digest, Sha256};

use crate::log::STANDARD_CATEGORIES;
use crate::model::{
    event_indicators_of, states_of, Causality, EnumType, Initial, Model, Role, Var, VarType,
    Variability,
};

pub(crate) type W = Writer<Vec<u8>>;
pub(crate) type Attrs = Vec<(&'static str, String)>;
pub(crate) type Inner<'a> = &'a dyn Fn(&mut W) -> io::Result<()>;

/// Format a Real the way the XML carries it (shortest representation that round-trips).
pub fn real_str(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

pub(crate) fn causality_str(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub(crate) fn variability_str(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub(crate) fn initial_str(i: Initial) -> &'static str {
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

pub(crate) fn elem(
    w: &mut W,
    name: &str,
    attrs: &Attrs,
    inner: Option<Inner<'_>>,
) -> io::Result<()> {
    let mut e = w.create_element(name);
    for (k, v) in attrs {
        e = e.with_attribute((*k, v.as_str()));
    }
    match inner {
        None => e.write_empty().map(|_| ()),
        Some(f) => e.write_inner_content(|w| f(w)).map(|_| ()),
    }
}

pub(crate) fn start_str(v: &Var, x: f64) -> String {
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
    if let Role::Derivative { of } = v.role {
        // the state's ScalarVariable index (1-based)
        t_attrs.push(("derivative", (of + 1).to_string()));
    }
    if is_state::<M>(v.vr) {
        // Model Exchange: the FMU may reset the state at an event
        t_attrs.push(("reinit", "true".into()));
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

/// Whether `vr` is a continuous state of `M` (a Model Exchange model's derivative names it).
pub(crate) fn is_state<M: Model>(vr: u32) -> bool {
    M::CAPABILITIES.model_exchange && states_of(M::VARIABLES).any(|(s, _)| s == vr)
}

/// The variables `ModelStructure/InitialUnknowns` lists: outputs (initial = calculated by
/// default) and calculated parameters, and under Model Exchange the states and derivatives
/// whose initial value is calculated.
pub(crate) fn initial_unknowns<M: Model>() -> impl Iterator<Item = &'static Var> {
    M::VARIABLES.iter().filter(|v| {
        let calculated = v.initial != Some(Initial::Exact);
        (v.causality == Causality::Output && calculated)
            || v.causality == Causality::CalculatedParameter
            || (M::CAPABILITIES.model_exchange
                && calculated
                && (matches!(v.role, Role::Derivative { .. }) || is_state::<M>(v.vr)))
    })
}

/// Display units the FMUs offer for a unit (FMI 3.0 `DisplayUnit`): `(name, factor)`, the
/// displayed value being `factor * value`.
pub(crate) fn display_units(unit: &str) -> &'static [(&'static str, f64)] {
    const DEG: f64 = 180.0 / std::f64::consts::PI;
    match unit {
        "rad" => &[("deg", DEG)],
        "rad/s" => &[("deg/s", DEG), ("rpm", 30.0 / std::f64::consts::PI)],
        "rad/s2" => &[("deg/s2", DEG)],
        "m" => &[("mm", 1000.0)],
        "s" => &[("ms", 1000.0)],
        _ => &[],
    }
}

/// `UnitDefinitions`: every unit of `vars` and `extra` (Float64 / Real variables), once, in
/// first-use order, with its SI base units and (if `display`) its display units.
pub(crate) fn write_unit_definitions(
    w: &mut W,
    vars: &[Var],
    extra: &[Var],
    display: bool,
) -> io::Result<()> {
    let mut units: Vec<&str> = Vec::new();
    for v in extra.iter().chain(vars) {
        if let (VarType::Real, Some(u)) = (v.ty, v.unit) {
            if !units.contains(&u) {
                units.push(u);
            }
        }
    }
    if units.is_empty() {
        return Ok(());
    }
    let defs = |w: &mut W| -> io::Result<()> {
        for u in &units {
            let e = base_units(u).map_err(io::Error::other)?;
            let shown: &[(&str, f64)] = if display { display_units(u) } else { &[] };
            let inner = |w: &mut W| -> io::Result<()> {
                // half-integer exponents (e.g. Levant gains) have no BaseUnit
                if let Some(e) = e {
                    let names = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];
                    let bu: Attrs = names
                        .iter()
                        .zip(e)
                        .filter(|(_, x)| *x != 0)
                        .map(|(n, x)| (*n, x.to_string()))
                        .collect();
                    elem(w, "BaseUnit", &bu, None)?;
                }
                for (name, factor) in shown {
                    let a: Attrs = vec![("name", name.to_string()), ("factor", real_str(*factor))];
                    elem(w, "DisplayUnit", &a, None)?;
                }
                Ok(())
            };
            let a: Attrs = vec![("name", u.to_string())];
            if e.is_none() && shown.is_empty() {
                elem(w, "Unit", &a, None)?;
            } else {
                elem(w, "Unit", &a, Some(&inner))?;
            }
        }
        Ok(())
    };
    elem(w, "UnitDefinitions", &vec![], Some(&defs))
}

/// The `Item`s of an enumeration type (the same in FMI 2.0 and FMI 3.0).
pub(crate) fn write_items(w: &mut W, t: &EnumType) -> io::Result<()> {
    for (name, value, desc) in t.items {
        let mut a: Attrs = vec![("name", name.to_string()), ("value", value.to_string())];
        if !desc.is_empty() {
            a.push(("description", desc.to_string()));
        }
        elem(w, "Item", &a, None)?;
    }
    Ok(())
}

/// `name` and `description` of an enumeration type's element.
pub(crate) fn type_attrs(t: &EnumType) -> Attrs {
    let mut a: Attrs = vec![("name", t.name.to_string())];
    if !t.description.is_empty() {
        a.push(("description", t.description.to_string()));
    }
    a
}

/// `LogCategories`: the layer's standard categories, then the model's.
pub(crate) fn write_log_categories<M: Model>(w: &mut W) -> io::Result<()> {
    let cats = |w: &mut W| -> io::Result<()> {
        let model = M::INFO
            .log_categories
            .iter()
            .map(|c| (c.name, c.description));
        for (name, desc) in STANDARD_CATEGORIES.iter().copied().chain(model) {
            let a: Attrs = vec![
                ("name", name.to_string()),
                ("description", desc.to_string()),
            ];
            elem(w, "Category", &a, None)?;
        }
        Ok(())
    };
    elem(w, "LogCategories", &vec![], Some(&cats))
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
        (
            "numberOfEventIndicators",
            event_indicators_of(vars).count().to_string(),
        ),
    ];
    let body = |w: &mut W| -> io::Result<()> {
        if M::CAPABILITIES.model_exchange {
            let me: Attrs = vec![
                ("modelIdentifier", info.model_identifier.into()),
                ("needsExecutionTool", "false".into()),
                ("completedIntegratorStepNotNeeded", "false".into()),
                ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
                ("canNotUseMemoryManagementFunctions", "true".into()),
                ("canGetAndSetFMUstate", "true".into()),
                ("canSerializeFMUstate", "true".into()),
                (
                    "providesDirectionalDerivative",
                    M::CAPABILITIES.provides_directional_derivatives.to_string(),
                ),
            ];
            elem(w, "ModelExchange", &me, None)?;
        }
        let cs: Attrs = vec![
            ("modelIdentifier", info.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            (
                "maxOutputDerivativeOrder",
                M::CAPABILITIES.max_output_derivative_order.to_string(),
            ),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            (
                "providesDirectionalDerivative",
                M::CAPABILITIES.provides_directional_derivatives.to_string(),
            ),
        ];
        elem(w, "CoSimulation", &cs, None)?;

        write_unit_definitions(w, vars, &[], false)?;

        if !info.enum_types.is_empty() {
            let types = |w: &mut W| -> io::Result<()> {
                for t in info.enum_types {
                    let items = |w: &mut W| -> io::Result<()> {
                        elem(
                            w,
                            "Enumeration",
                            &vec![],
                            Some(&|w: &mut W| write_items(w, t)),
                        )
                    };
                    elem(w, "SimpleType", &type_attrs(t), Some(&items))?;
                }
                Ok(())
            };
            elem(w, "TypeDefinitions", &vec![], Some(&types))?;
        }

        write_log_categories::<M>(w)?;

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
            if M::CAPABILITIES.model_exchange {
                let ders = |w: &mut W| -> io::Result<()> {
                    for (_, d) in states_of(vars) {
                        let v = &vars[d as usize];
                        let deps: Vec<String> =
                            v.depends_on.iter().map(|d| (d + 1).to_string()).collect();
                        let mut a: Attrs = vec![
                            ("index", (d + 1).to_string()),
                            ("dependencies", deps.join(" ")),
                        ];
                        if !deps.is_empty() {
                            a.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
                        }
                        elem(w, "Unknown", &a, None)?;
                    }
                    Ok(())
                };
                elem(w, "Derivatives", &vec![], Some(&ders))?;
            }
            // Initial unknowns. No `dependencies` attribute: each may depend on every known.
            let init: Vec<&Var> = initial_unknowns::<M>().collect();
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
    M::guid_cell().fmi2.get(compute_guid::<M>)
}

/// Length of a GUID string: `{8-4-4-4-12}` hex digits.
pub const GUID_LEN: usize = 38;

/// A GUID computed once per process: a write-once cell of inline bytes (no heap, so nothing
/// is left behind when the library is unloaded).
pub struct GuidCell(std::sync::OnceLock<[u8; GUID_LEN]>);

impl GuidCell {
    pub const fn new() -> Self {
        GuidCell(std::sync::OnceLock::new())
    }

    /// The GUID, computed by `f` on first use.
    pub fn get(&'static self, f: impl FnOnce() -> String) -> &'static str {
        let bytes = self.0.get_or_init(|| {
            let g = f();
            let mut b = [0u8; GUID_LEN];
            b.copy_from_slice(g.as_bytes());
            b
        });
        std::str::from_utf8(bytes).expect("a GUID is ASCII")
    }
}

impl Default for GuidCell {
    fn default() -> Self {
        Self::new()
    }
}

/// Where a model keeps its FMI 2.0 GUID and its FMI 3.0 instantiation token
/// ([`Model::guid_cell`]).
pub struct GuidCells {
    pub fmi2: GuidCell,
    pub fmi3: GuidCell,
}

impl GuidCells {
    pub const fn new() -> Self {
        GuidCells {
            fmi2: GuidCell::new(),
            fmi3: GuidCell::new(),
        }
    }
}

impl Default for GuidCells {
    fn default() -> Self {
        Self::new()
    }
}

/// A braced UUID-style string of the first 16 bytes of the SHA-256 of `body`.
pub(crate) fn hash_guid(body: &[u8]) -> String {
    let h = Sha256::digest(body);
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

/// Compute the GUID: write the modelDescription without it and hash that (SHA-256, the first
/// 16 bytes as a braced UUID-style string).
pub fn compute_guid<M: Model>() -> String {
    hash_guid(&write_md::<M>("").expect("modelDescription generation failed"))
}

/// The complete `modelDescription.xml` of model `M`.
pub fn model_description<M: Model>() -> String {
    let bytes = write_md::<M>(guid::<M>()).expect("modelDescription generation failed");
    String::from_utf8(bytes).expect("modelDescription is UTF-8")
}
