//! `modelDescription.xml` of the FMI 3.0 face, generated from the same variable table as the
//! FMI 2.0 one ([`crate::xml`]): the same names, value references, causality, variability,
//! units, starts and bounds, in FMI 3.0's form (`Float64` / `Int32` / `Boolean` /
//! `Enumeration` elements, `EnumerationType`, `ModelStructure` by value reference), plus the
//! independent variable `time` FMI 3.0 requires ([`crate::model::TIME`]).

use std::io;

use quick_xml::Writer;

use crate::model::{
    event_indicators_of, states_of, time_vr, Causality, Model, Role, Var, VarType, TIME,
};
use crate::xml::{
    causality_str, elem, hash_guid, initial_str, initial_unknowns, is_state, real_str, start_str,
    type_attrs, variability_str, write_items, write_log_categories, write_unit_definitions, Attrs,
    W,
};

fn write_variable<M: Model>(w: &mut W, v: &Var, vr: u32) -> io::Result<()> {
    let (tag, declared) = match v.ty {
        VarType::Real => ("Float64", None),
        VarType::Integer => ("Int32", None),
        VarType::Boolean => ("Boolean", None),
        VarType::Enumeration(t) => ("Enumeration", Some(M::INFO.enum_types[t].name)),
    };
    let mut a: Attrs = vec![
        ("name", v.name.to_string()),
        ("valueReference", vr.to_string()),
    ];
    if !v.description.is_empty() {
        a.push(("description", v.description.to_string()));
    }
    a.push(("causality", causality_str(v.causality).into()));
    a.push(("variability", variability_str(v.variability).into()));
    // a Float64's unit comes with its declared type (one Float64Type per unit, named by it):
    // the form every FMI 3.0 importer reads, including those that do not accept a `unit`
    // attribute on the variable itself (the `fmi` crate's schema)
    let declared = match (v.ty, v.unit) {
        (VarType::Real, Some(u)) => Some(u),
        _ => declared,
    };
    if let Some(t) = declared {
        a.push(("declaredType", t.to_string()));
    }
    if let Some(i) = v.initial {
        a.push(("initial", initial_str(i).into()));
    }
    if !matches!(v.ty, VarType::Boolean) {
        if let Some(m) = v.min {
            a.push(("min", start_str(v, m)));
        }
        if let Some(m) = v.max {
            a.push(("max", start_str(v, m)));
        }
    }
    if let Some(s) = v.start {
        a.push(("start", start_str(v, s)));
    }
    if let Role::Derivative { of } = v.role {
        a.push(("derivative", of.to_string()));
    }
    if is_state::<M>(v.vr) {
        // Model Exchange: the FMU may reset the state at an event
        a.push(("reinit", "true".into()));
    }
    elem(w, tag, &a, None)
}

/// The attributes the `ModelExchange` and `CoSimulation` elements share, in FMI 3.0's order.
fn interface_attrs<M: Model>() -> Attrs {
    let d = M::CAPABILITIES.provides_directional_derivatives.to_string();
    vec![
        ("modelIdentifier", M::INFO.model_identifier.into()),
        ("needsExecutionTool", "false".into()),
        ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
        ("canGetAndSetFMUState", "true".into()),
        ("canSerializeFMUState", "true".into()),
        ("providesDirectionalDerivatives", d.clone()),
        ("providesAdjointDerivatives", d),
        ("providesPerElementDependencies", "false".into()),
    ]
}

fn write_md<M: Model>(token: &str) -> io::Result<Vec<u8>> {
    let info = M::INFO;
    let vars = M::VARIABLES;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.get_mut()
        .extend_from_slice(b"<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut root: Attrs = vec![
        ("fmiVersion", "3.0".into()),
        ("modelName", info.model_name.into()),
        ("instantiationToken", token.into()),
        ("description", info.description.into()),
    ];
    if !info.author.is_empty() {
        root.push(("author", info.author.into()));
    }
    root.extend([
        ("version", info.version.into()),
        ("generationTool", "fmi-cs (quadrotor FMUs, Rust)".into()),
        ("variableNamingConvention", "flat".into()),
    ]);
    let body = |w: &mut W| -> io::Result<()> {
        if M::CAPABILITIES.model_exchange {
            let mut me = interface_attrs::<M>();
            me.extend([
                ("needsCompletedIntegratorStep", "true".into()),
                ("providesEvaluateDiscreteStates", "false".into()),
            ]);
            elem(w, "ModelExchange", &me, None)?;
        }
        let mut cs = interface_attrs::<M>();
        cs.extend([
            ("canHandleVariableCommunicationStepSize", "true".into()),
            (
                "maxOutputDerivativeOrder",
                M::CAPABILITIES.max_output_derivative_order.to_string(),
            ),
            ("providesIntermediateUpdate", "false".into()),
            ("mightReturnEarlyFromDoStep", "false".into()),
            ("canReturnEarlyAfterIntermediateUpdate", "false".into()),
            ("hasEventMode", "false".into()),
            ("providesEvaluateDiscreteStates", "false".into()),
        ]);
        elem(w, "CoSimulation", &cs, None)?;

        write_unit_definitions(w, vars, &[TIME], true)?;

        let mut units: Vec<&str> = Vec::new();
        for v in std::iter::once(&TIME).chain(vars) {
            if let (VarType::Real, Some(u)) = (v.ty, v.unit) {
                if !units.contains(&u) {
                    units.push(u);
                }
            }
        }
        if !info.enum_types.is_empty() || !units.is_empty() {
            let types = |w: &mut W| -> io::Result<()> {
                for u in &units {
                    let a: Attrs = vec![("name", u.to_string()), ("unit", u.to_string())];
                    elem(w, "Float64Type", &a, None)?;
                }
                for t in info.enum_types {
                    let items = |w: &mut W| write_items(w, t);
                    elem(w, "EnumerationType", &type_attrs(t), Some(&items))?;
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
            write_variable::<M>(w, &TIME, time_vr::<M>())?;
            for v in vars {
                write_variable::<M>(w, v, v.vr)?;
            }
            Ok(())
        };
        elem(w, "ModelVariables", &vec![], Some(&mv))?;

        let ms = |w: &mut W| -> io::Result<()> {
            for v in vars.iter().filter(|v| v.causality == Causality::Output) {
                let deps: Vec<String> = v.depends_on.iter().map(|d| d.to_string()).collect();
                let mut a: Attrs = vec![
                    ("valueReference", v.vr.to_string()),
                    ("dependencies", deps.join(" ")),
                ];
                if !deps.is_empty() {
                    a.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
                }
                elem(w, "Output", &a, None)?;
            }
            if M::CAPABILITIES.model_exchange {
                for (_, d) in states_of(vars) {
                    let v = &vars[d as usize];
                    let deps: Vec<String> = v.depends_on.iter().map(|d| d.to_string()).collect();
                    let mut a: Attrs = vec![
                        ("valueReference", d.to_string()),
                        ("dependencies", deps.join(" ")),
                    ];
                    if !deps.is_empty() {
                        a.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
                    }
                    elem(w, "ContinuousStateDerivative", &a, None)?;
                }
            }
            // Initial unknowns. No `dependencies` attribute: each may depend on every known.
            for v in initial_unknowns::<M>() {
                let a: Attrs = vec![("valueReference", v.vr.to_string())];
                elem(w, "InitialUnknown", &a, None)?;
            }
            if M::CAPABILITIES.model_exchange {
                for vr in event_indicators_of(vars) {
                    let a: Attrs = vec![("valueReference", vr.to_string())];
                    elem(w, "EventIndicator", &a, None)?;
                }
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

/// The model's FMI 3.0 `instantiationToken`: the hash of its FMI 3.0 modelDescription.xml
/// written without it, so it changes exactly when that file changes. Computed once per
/// process ([`Model::guid_cell`]).
pub fn instantiation_token<M: Model>() -> &'static str {
    M::guid_cell()
        .fmi3
        .get(|| hash_guid(&write_md::<M>("").expect("modelDescription generation failed")))
}

/// The complete FMI 3.0 `modelDescription.xml` of model `M`.
pub fn model_description<M: Model>() -> String {
    let bytes =
        write_md::<M>(instantiation_token::<M>()).expect("modelDescription generation failed");
    String::from_utf8(bytes).expect("modelDescription is UTF-8")
}
