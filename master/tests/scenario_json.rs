//! `Scenario::to_json`: the normalized scenario the Python masters fly, read back as the same
//! scenario, with every default written out as docs/scenario-format.md gives it.

use master::Scenario;
use serde_json::json;

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn the_defaults_are_written_out() {
    let s = Scenario::from_json(&json!({"name": "d"}), "x").unwrap();
    let v = s.to_json();
    assert_eq!(v["duration"], json!(120.0));
    assert_eq!(v["start_time"], json!(0.0));
    assert_eq!(v["step"], json!(0.001));
    assert_eq!(v["output_interval"], json!(0.001));
    assert_eq!(v["algorithm"], json!("gauss-seidel"));
    assert_eq!(v["clock"], json!("exact"));
    assert_eq!(v["reference"], json!({"kind": "paper_helix"}));
    assert_eq!(
        v["limits"],
        json!({"after": 2.0, "max_position_error": 1.0, "max_rmse": 0.5,
               "max_saturation_fraction": 0.2})
    );
    assert_eq!(v["plant"], json!({"parameters": {}}));
    assert_eq!(v["controller"], json!({"parameters": {}}));
    // given only when the file says them
    assert!(v.get("fmi_version").is_none() && v.get("system").is_none());
    let s3 = Scenario::from_json(
        &json!({"fmi_version": "3.0", "limits": {"max_rmse": null}}),
        "x",
    )
    .unwrap()
    .to_json();
    assert_eq!(s3["fmi_version"], json!("3.0"));
    assert_eq!(s3["limits"]["max_rmse"], json!(null));
}

#[test]
fn every_shipped_scenario_reads_back_as_itself() {
    let mut n = 0;
    for e in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let s = Scenario::from_path(&p).unwrap();
        let v = s.to_json();
        let back = Scenario::from_json(&v, "other").unwrap();
        assert_eq!(back.to_json(), v, "{}", p.display());
        assert_eq!(v["name"], json!(p.file_stem().unwrap().to_str().unwrap()));
        assert_eq!(back.num_steps(), s.num_steps());
        assert_eq!(back.output_every(), s.output_every());
        assert_eq!(back.reference, s.reference);
        assert_eq!(back.limits, s.limits);
        n += 1;
    }
    assert!(n >= 11, "{n} scenarios");
}

#[test]
fn a_model_exchange_section_keeps_its_tolerance() {
    let v = json!({"plant": {"interface": "model-exchange", "tolerance": 1e-10}});
    let s = Scenario::from_json(&v, "me").unwrap().to_json();
    assert_eq!(
        s["plant"],
        json!({"parameters": {}, "interface": "model-exchange", "tolerance": 1e-10})
    );
    let v = json!({"plant": {"interface": "model-exchange"}});
    let s = Scenario::from_json(&v, "me").unwrap().to_json();
    assert_eq!(
        s["plant"]["tolerance"],
        json!(master::scenario::DEFAULT_TOLERANCE)
    );
}

#[test]
fn a_typo_is_answered_with_the_close_names() {
    let e = Scenario::from_json(&json!({"durration": 5}), "x")
        .unwrap_err()
        .message();
    assert!(
        e.contains("unknown key \"durration\"") && e.contains("did you mean duration"),
        "{e}"
    );
    let e = Scenario::from_json(&json!({"plant": {"parameter": {}}}), "x")
        .unwrap_err()
        .message();
    assert!(e.contains("did you mean parameters?"), "{e}");
    assert_eq!(
        master::scenario::close_matches("lamda_x", ["lambda_x", "tau", "k_x"]),
        ["lambda_x"]
    );
}
