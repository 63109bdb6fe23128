//! `documentation/index.html`, generated from the same variable table as the XML.

use quick_xml::escape::escape;

use crate::face::Face;
use crate::log::STANDARD_CATEGORIES;
use crate::model::{Causality, Model, Var, VarType, Variability};
use crate::xml::real_str;

fn cell(s: &str) -> String {
    format!("<td>{}</td>", escape(s))
}

fn value(v: &Var, x: Option<f64>) -> String {
    match (x, v.ty) {
        (None, _) => String::new(),
        (Some(x), VarType::Boolean) => (if x != 0.0 { "true" } else { "false" }).into(),
        (Some(x), VarType::Integer | VarType::Enumeration(_)) => format!("{}", x as i64),
        (Some(x), VarType::Real) => real_str(x),
    }
}

fn type_name<M: Model>(face: Face, v: &Var) -> String {
    match (v.ty, face) {
        (VarType::Real, Face::Fmi2) => "Real".into(),
        (VarType::Real, Face::Fmi3) => "Float64".into(),
        (VarType::Integer, Face::Fmi2) => "Integer".into(),
        (VarType::Integer, Face::Fmi3) => "Int32".into(),
        (VarType::Boolean, _) => "Boolean".into(),
        (VarType::Enumeration(t), _) => {
            let e = &M::INFO.enum_types[t];
            let items: Vec<String> = e
                .items
                .iter()
                .map(|(n, val, _)| format!("{n}={val}"))
                .collect();
            format!("{} ({})", e.name, items.join(", "))
        }
    }
}

fn table<M: Model>(face: Face, title: &str, vars: &[&Var]) -> String {
    if vars.is_empty() {
        return String::new();
    }
    let mut s = format!(
        "<h3>{}</h3>\n<table>\n<tr><th>name</th><th>vr</th><th>type</th><th>variability</th>\
         <th>start</th><th>unit</th><th>min</th><th>max</th><th>depends on</th><th>description</th></tr>\n",
        escape(title)
    );
    for v in vars {
        let deps: Vec<&str> = v
            .depends_on
            .iter()
            .filter_map(|d| M::VARIABLES.get(*d as usize).map(|w| w.name))
            .collect();
        let variability = match v.variability {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        };
        s += &format!(
            "<tr><td><code>{}</code></td>{}{}{}{}{}{}{}{}{}</tr>\n",
            escape(v.name),
            cell(&v.vr.to_string()),
            cell(&type_name::<M>(face, v)),
            cell(variability),
            cell(&value(v, v.start)),
            cell(v.unit.unwrap_or("")),
            cell(&value(v, v.min)),
            cell(&value(v, v.max)),
            cell(&deps.join(" ")),
            cell(v.description),
        );
    }
    s + "</table>\n"
}

/// The complete `documentation/index.html` of model `M`'s FMI 2.0 FMU.
pub fn documentation<M: Model>() -> String {
    documentation_for::<M>(Face::Fmi2)
}

/// The complete `documentation/index.html` of model `M`'s FMU for FMI version `face`.
pub fn documentation_for<M: Model>(face: Face) -> String {
    let info = M::INFO;
    let (version, token) = match face {
        Face::Fmi2 => (
            "2.0",
            format!("GUID <code>{}</code>", escape(crate::xml::guid::<M>())),
        ),
        Face::Fmi3 => (
            "3.0",
            format!(
                "instantiation token <code>{}</code>; the independent variable <code>time</code> \
                 has value reference {}",
                escape(crate::xml3::instantiation_token::<M>()),
                crate::model::time_vr::<M>()
            ),
        ),
    };
    let by =
        |c: Causality| -> Vec<&Var> { M::VARIABLES.iter().filter(|v| v.causality == c).collect() };
    let mut cats = String::from("<ul>\n");
    for (n, d) in STANDARD_CATEGORIES {
        cats += &format!("<li><code>{}</code>: {}</li>\n", escape(*n), escape(*d));
    }
    for c in info.log_categories {
        cats += &format!(
            "<li><code>{}</code>: {}</li>\n",
            escape(c.name),
            escape(c.description)
        );
    }
    cats += "</ul>\n";
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>{name}</title>
<style>
body {{ font-family: sans-serif; max-width: 70em; margin: 2em auto; line-height: 1.4; }}
table {{ border-collapse: collapse; font-size: 90%; }}
td, th {{ border: 1px solid #bbb; padding: 2px 6px; vertical-align: top; }}
th {{ background: #eee; }}
pre {{ background: #f6f6f6; padding: 0.5em; overflow-x: auto; }}
</style>
</head>
<body>
<h1>{name}</h1>
<p>{desc}</p>
<p>FMI {fmi} co-simulation FMU, model identifier <code>{id}</code>, version {version}, {token}.
Default experiment: start {t0} s, stop {t1} s, step {h} s.
Capabilities: variable communication step size; get, set and serialize FMU state; no directional derivatives,
no input interpolation, no asynchronous steps. It may be instantiated several times per process and the instances
may run in different threads.</p>
{model_doc}
<h2>Variables</h2>
<p>Generated from the model's variable table, like <code>modelDescription.xml</code>.</p>
{params}{inputs}{outputs}{calc}{locals}
<h2>Log categories</h2>
<p>Warnings and errors are delivered unless switched off with <code>{debug}</code>;
<code>loggingOn</code> at instantiation enables every category.</p>
{cats}
</body>
</html>
"#,
        name = escape(info.model_name),
        desc = escape(info.description),
        id = escape(info.model_identifier),
        version = escape(info.version),
        fmi = version,
        token = token,
        debug = face.names().set_debug_logging,
        t0 = real_str(info.default_start_time),
        t1 = real_str(info.default_stop_time),
        h = real_str(info.default_step_size),
        model_doc = info.documentation_html,
        params = table::<M>(face, "Parameters", &by(Causality::Parameter)),
        inputs = table::<M>(face, "Inputs", &by(Causality::Input)),
        outputs = table::<M>(face, "Outputs", &by(Causality::Output)),
        calc = table::<M>(
            face,
            "Calculated parameters",
            &by(Causality::CalculatedParameter)
        ),
        locals = table::<M>(face, "Local variables", &by(Causality::Local)),
        cats = cats,
    )
}
