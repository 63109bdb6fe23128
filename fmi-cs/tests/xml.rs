//! modelDescription.xml and documentation generated from the toy's table, read back with an
//! XML parser and checked against the table and the FMI 2.0 rules.

mod common;

use common::*;
use quick_xml::events::Event;
use quick_xml::Reader;

fn elements(xml: &str) -> Vec<(String, Vec<(String, String)>)> {
    let mut r = Reader::from_str(xml);
    let mut out = Vec::new();
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Start(e) | Event::Empty(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                let attrs = e
                    .attributes()
                    .map(|a| {
                        let a = a.unwrap();
                        (
                            String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                            a.unescape_value().unwrap().into_owned(),
                        )
                    })
                    .collect();
                out.push((name, attrs));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

fn attr<'a>(a: &'a [(String, String)], k: &str) -> Option<&'a str> {
    a.iter().find(|(n, _)| n == k).map(|(_, v)| v.as_str())
}

#[test]
fn model_description_follows_the_table() {
    let xml = fmi_cs::xml::model_description::<Toy>();
    let els = elements(&xml);
    let root = &els[0];
    assert_eq!(root.0, "fmiModelDescription");
    assert_eq!(attr(&root.1, "fmiVersion"), Some("2.0"));
    assert_eq!(attr(&root.1, "guid").unwrap(), fmi_cs::xml::guid::<Toy>());
    let cs = els.iter().find(|e| e.0 == "CoSimulation").unwrap();
    assert_eq!(attr(&cs.1, "modelIdentifier"), Some("Toy"));
    assert_eq!(attr(&cs.1, "canGetAndSetFMUstate"), Some("true"));
    assert_eq!(attr(&cs.1, "canSerializeFMUstate"), Some("true"));

    let svs: Vec<_> = els.iter().filter(|e| e.0 == "ScalarVariable").collect();
    assert_eq!(svs.len(), VARS.len());
    for (sv, v) in svs.iter().zip(VARS) {
        assert_eq!(attr(&sv.1, "name"), Some(v.name));
        assert_eq!(
            attr(&sv.1, "valueReference"),
            Some(v.vr.to_string().as_str())
        );
    }
    // every unit used is defined
    let units: Vec<&str> = els
        .iter()
        .filter(|e| e.0 == "Unit")
        .map(|e| attr(&e.1, "name").unwrap())
        .collect();
    for e in els.iter().filter(|e| e.0 == "Real") {
        if let Some(u) = attr(&e.1, "unit") {
            assert!(units.contains(&u), "unit {u} not defined");
        }
    }
    // enumeration type and its use
    assert!(els
        .iter()
        .any(|e| e.0 == "SimpleType" && attr(&e.1, "name") == Some("Mode")));
    assert!(els
        .iter()
        .any(|e| e.0 == "Enumeration" && attr(&e.1, "declaredType") == Some("Mode")));
    // categories: standard and model
    let cats: Vec<&str> = els
        .iter()
        .filter(|e| e.0 == "Category")
        .map(|e| attr(&e.1, "name").unwrap())
        .collect();
    for c in ["logStatusWarning", "logStatusError", "logAll", "logEvents"] {
        assert!(cats.contains(&c), "category {c}");
    }
    // outputs: indices of outputs, dependencies on inputs only
    let pos = |tag: &str| els.iter().position(|e| e.0 == tag).unwrap();
    let (o, iu) = (pos("Outputs"), pos("InitialUnknowns"));
    let outs: Vec<_> = els[o + 1..iu].iter().filter(|e| e.0 == "Unknown").collect();
    let n_out = VARS
        .iter()
        .filter(|v| v.causality == fmi_cs::Causality::Output)
        .count();
    assert_eq!(outs.len(), n_out);
    for u in outs {
        let idx: usize = attr(&u.1, "index").unwrap().parse().unwrap();
        let v = &VARS[idx - 1];
        assert_eq!(v.causality, fmi_cs::Causality::Output);
        let deps: Vec<u32> = attr(&u.1, "dependencies")
            .unwrap()
            .split_whitespace()
            .map(|d| d.parse::<u32>().unwrap() - 1)
            .collect();
        assert_eq!(deps, v.depends_on, "{}", v.name);
    }
    // z = gain * u depends on u
    assert_eq!(VARS[vr::Z as usize].depends_on, &[vr::U]);
}

#[test]
fn base_units_of_unit_strings() {
    use fmi_cs::xml::base_units;
    assert_eq!(base_units("m/s2").unwrap(), Some([0, 1, -2, 0, 0, 0, 0, 0]));
    assert_eq!(
        base_units("N.m.s2").unwrap(),
        Some([1, 2, 0, 0, 0, 0, 0, 0])
    );
    assert_eq!(base_units("kg.m2").unwrap(), Some([1, 2, 0, 0, 0, 0, 0, 0]));
    assert_eq!(
        base_units("rad/s").unwrap(),
        Some([0, 0, -1, 0, 0, 0, 0, 1])
    );
    assert_eq!(base_units("1/s").unwrap(), Some([0, 0, -1, 0, 0, 0, 0, 0]));
    assert_eq!(base_units("1").unwrap(), Some([0; 8]));
    assert!(base_units("furlong").is_err());
    assert_eq!(base_units("sqrt(m)/s").unwrap(), None);
    assert!(base_units("sqrt(furlong)/s").is_err());
}

#[test]
fn guid_depends_on_the_interface() {
    assert_eq!(fmi_cs::xml::guid::<Toy>(), fmi_cs::xml::guid::<Toy>());
    assert_ne!(fmi_cs::xml::guid::<Toy>(), fmi_cs::xml::guid::<Other>());
    let g = fmi_cs::xml::guid::<Toy>();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    // the per-process cache holds what a fresh computation gives, per model type
    assert_eq!(g, fmi_cs::xml::compute_guid::<Toy>());
    assert_eq!(
        fmi_cs::xml::guid::<Other>(),
        fmi_cs::xml::compute_guid::<Other>()
    );
}

#[test]
fn documentation_lists_every_variable() {
    let html = fmi_cs::html::documentation::<Toy>();
    for v in VARS {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{}",
            v.name
        );
    }
    assert!(html.contains("<p>toy</p>"));
    assert!(fmi_cs::Instance::<Toy>::check_table().is_ok());
}
