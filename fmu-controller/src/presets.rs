//! Named parameter sets (overrides by variable name), also shipped as JSON under
//! `fmu-controller/presets/` for scripts and SSP parameter sets (a test keeps both in sync).
//!
//! * `default`: the shipped start values (docs/model.md "Default set": the author's-code `p, k,
//!   lambda, tau, eps, beta` with Levant gains `m1 = 5, m2 = 10` attitude and `m1 = 1.5,
//!   m2 = 1` position, drag modelled).
//! * `table2`: the paper's Table 2 as printed (`p, k, beta1, beta2, m1, m2`); the values it
//!   leaves out (`eps, tau, lambda`) are the author's code's.
//! * `authors_code`: the output-feedback gains of the author's MATLAB script
//!   (`CFBTTCQIED.m`): `p = 20, k = 5` attitude, `p = k = 2` position, `lambda = 10 / 2`,
//!   `eps = 1e-5`, `tau = 0.1`, `beta = 1, 2`, command filter `m1 = 1, m2 = 1` attitude and
//!   `m1 = 1, m2 = 0.1` position.
//!
//! * `paper`: the `default` gains with the paper's fixed high-gain observer (`eps = 1e-5` on
//!   every channel, the adaptation off: `hgo_c_pos = hgo_c_att = 0`), i.e. the shipped default
//!   before the adaptive HGO (adaptive_eps.rs); it reproduces that flight bit for bit.
//!
//! `default` sets the adaptive HGO's gains `hgo_c_pos, hgo_c_att` (their start values);
//! `table2`, `authors_code` and `paper` set them to 0 (the fixed-eps observer they were
//! published with).
//!
//! Presets set controller gains only; the reference (yaw, start height) and the switches keep
//! their values.

use crate::variables::{vr, VARIABLES};

/// The names of the presets.
pub const NAMES: &[&str] = &["default", "table2", "authors_code", "paper"];

macro_rules! channels {
    ($g:literal: $a:expr, $b:expr, $c:expr, $d:expr, $e:expr, $f:expr) => {
        [
            (concat!($g, "_phi"), $a),
            (concat!($g, "_theta"), $b),
            (concat!($g, "_psi"), $c),
            (concat!($g, "_x"), $d),
            (concat!($g, "_y"), $e),
            (concat!($g, "_z"), $f),
        ]
    };
}

/// The 48 per-channel gains, `tau`, then the adaptive HGO's gains `hgo_c_pos, hgo_c_att`.
const fn concat_sets<const N: usize>(
    sets: [[(&'static str, f64); 6]; 8],
    tau: f64,
    hgo_c: [f64; 2],
) -> [(&'static str, f64); N] {
    let mut out = [("tau", tau); N];
    let mut i = 0;
    while i < 8 {
        let mut j = 0;
        while j < 6 {
            out[i * 6 + j] = sets[i][j];
            j += 1;
        }
        i += 1;
    }
    out[49] = ("hgo_c_pos", hgo_c[0]);
    out[50] = ("hgo_c_att", hgo_c[1]);
    out
}

/// The shipped start values of the gains `p_phi ..= lambda_z` and `tau` (contiguous in the
/// table, in this order), then of `hgo_c_pos, hgo_c_att` (contiguous too), from the
/// declarations: the defaults are stated there only.
static DEFAULT: [(&str, f64); 51] = start_values(false);

/// The `default` gains with the adaptation off (`hgo_c_pos = hgo_c_att = 0`): the fixed
/// `eps = 1e-5` of the paper (the declared `eps_*`).
static PAPER: [(&str, f64); 51] = start_values(true);

const fn start_values<const N: usize>(fixed_eps: bool) -> [(&'static str, f64); N] {
    let mut out = [("", 0.0); N];
    let gains = N - 2;
    let mut i = 0;
    while i < N {
        let var = if i < gains {
            &VARIABLES[vr::p_phi as usize + i]
        } else {
            &VARIABLES[vr::hgo_c_pos as usize + i - gains]
        };
        out[i] = match var.start {
            Some(_) if i >= gains && fixed_eps => (var.name, 0.0),
            Some(x) => (var.name, x),
            None => panic!("a gain without a start value"),
        };
        i += 1;
    }
    out
}

static TABLE2: [(&str, f64); 51] = concat_sets(
    [
        channels!("p": 100.0, 100.0, 1.0, 0.1, 0.1, 0.1),
        channels!("k": 120.0, 120.0, 10.0, 5.0, 5.0, 1.0),
        channels!("beta1": 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        channels!("beta2": 2.0, 2.0, 2.0, 2.0, 2.0, 2.0),
        channels!("eps": 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5),
        channels!("m1": 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        channels!("m2": 1.0, 1.0, 1.0, 0.1, 0.1, 0.1),
        channels!("lambda": 10.0, 10.0, 10.0, 2.0, 2.0, 2.0),
    ],
    0.1,
    [0.0, 0.0],
);

static AUTHORS_CODE: [(&str, f64); 51] = concat_sets(
    [
        channels!("p": 20.0, 20.0, 20.0, 2.0, 2.0, 2.0),
        channels!("k": 5.0, 5.0, 5.0, 2.0, 2.0, 2.0),
        channels!("beta1": 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        channels!("beta2": 2.0, 2.0, 2.0, 2.0, 2.0, 2.0),
        channels!("eps": 1e-5, 1e-5, 1e-5, 1e-5, 1e-5, 1e-5),
        channels!("m1": 1.0, 1.0, 1.0, 1.0, 1.0, 1.0),
        channels!("m2": 1.0, 1.0, 1.0, 0.1, 0.1, 0.1),
        channels!("lambda": 10.0, 10.0, 10.0, 2.0, 2.0, 2.0),
    ],
    0.1,
    [0.0, 0.0],
);

/// The parameter overrides of a named preset, by variable name (empty for an unknown name;
/// [`NAMES`] lists the known ones).
pub fn preset(name: &str) -> &'static [(&'static str, f64)] {
    match name {
        "default" => &DEFAULT,
        "table2" => &TABLE2,
        "authors_code" => &AUTHORS_CODE,
        "paper" => &PAPER,
        _ => &[],
    }
}

/// A preset as the JSON text of `presets/<name>.json`.
pub fn to_json(name: &str) -> Option<String> {
    let set = preset(name);
    if set.is_empty() {
        return None;
    }
    let mut s = format!("{{\n  \"name\": \"{name}\",\n  \"parameters\": {{\n");
    for (i, (k, v)) in set.iter().enumerate() {
        let sep = if i + 1 == set.len() { "" } else { "," };
        s.push_str(&format!("    \"{k}\": {v:?}{sep}\n"));
    }
    s.push_str("  }\n}\n");
    Some(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_cs::find_var;

    #[test]
    fn every_override_names_a_parameter_in_range() {
        for name in NAMES {
            let set = preset(name);
            assert!(!set.is_empty());
            for (k, v) in set {
                let var =
                    find_var(VARIABLES, k).unwrap_or_else(|| panic!("{name}: no variable {k}"));
                assert_eq!(var.causality, fmi_cs::Causality::Parameter, "{k}");
                assert!(
                    var.min.is_none_or(|m| *v >= m) && var.max.is_none_or(|m| *v <= m),
                    "{k}"
                );
            }
            let mut keys: Vec<_> = set.iter().map(|p| p.0).collect();
            keys.sort();
            keys.dedup();
            assert_eq!(keys.len(), set.len(), "{name}: duplicate keys");
        }
        assert!(preset("nope").is_empty());
    }

    #[test]
    fn default_preset_equals_the_start_values() {
        for (k, v) in preset("default") {
            assert_eq!(find_var(VARIABLES, k).unwrap().start, Some(*v), "{k}");
        }
    }

    /// `paper` is `default` with the adaptation off and the paper's eps.
    #[test]
    fn paper_preset_is_default_with_fixed_eps() {
        for ((k, v), (kd, vd)) in preset("paper").iter().zip(preset("default")) {
            assert_eq!(k, kd);
            match *k {
                "hgo_c_pos" | "hgo_c_att" => assert_eq!(*v, 0.0),
                _ if k.starts_with("eps_") => assert_eq!(*v, 1e-5),
                _ => assert_eq!(v, vd, "{k}"),
            }
        }
    }

    #[test]
    fn json_files_match_the_rust_presets() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets");
        for name in NAMES {
            let path = dir.join(format!("{name}.json"));
            let want = to_json(name).unwrap();
            if std::env::var_os("UPDATE_PRESETS").is_some() {
                std::fs::write(&path, &want).unwrap();
            }
            let got = std::fs::read_to_string(&path).unwrap_or_default();
            assert_eq!(
                got,
                want,
                "{} is stale: run UPDATE_PRESETS=1 cargo test -p fmu-controller",
                path.display()
            );
        }
    }
}
