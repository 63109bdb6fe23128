//! Fly the paper mission in process and print the figures of every configuration of
//! docs/controller.md: `cargo run --release -p fmu-controller --example mission [name...]`.

#[path = "../tests/common/mod.rs"]
mod common;

use common::*;

/// A fixed eps on every channel (the adaptive HGO off).
fn eps_all(mut c: Config, eps: f64) -> Config {
    for ch in ["phi", "theta", "psi", "x", "y", "z"] {
        c = c.ctrl(&format!("eps_{ch}"), eps);
    }
    c.ctrl("hgo_c_pos", 0.0).ctrl("hgo_c_att", 0.0)
}

fn noisy_eps(eps: f64) -> Config {
    eps_all(
        Config::default()
            .plant("noise_std_pos", 1e-3)
            .plant("noise_std_att", 1e-3),
        eps,
    )
}

fn main() {
    let all: Vec<(&str, Config)> = vec![
        ("defaults", Config::default()),
        ("table2 preset", Config::default().preset("table2")),
        (
            "authors_code preset",
            Config::default().preset("authors_code"),
        ),
        (
            "DO off",
            Config::default().ctrl("use_disturbance_observer", 0.0),
        ),
        (
            "state feedback",
            Config::default().ctrl("use_state_observer", 0.0),
        ),
        ("PID", Config::default().ctrl("control_law", 2.0)),
        (
            "Jacobi",
            Config {
                master: Master::Jacobi,
                ..Config::default()
            },
        ),
        (
            "h = 0.5 ms",
            Config {
                h: 5e-4,
                ..Config::default()
            },
        ),
        (
            "mass/inertia +20 %",
            Config::default()
                .plant("mass", 0.78)
                .plant("Ix", 9e-3)
                .plant("Iy", 9e-3)
                .plant("Iz", 1.56e-3),
        ),
        (
            "mass/inertia -20 %",
            Config::default()
                .plant("mass", 0.52)
                .plant("Ix", 6e-3)
                .plant("Iy", 6e-3)
                .plant("Iz", 1.04e-3),
        ),
        (
            "figure-eight (external)",
            Config {
                external: Some(figure_eight),
                ..Config::default()
            },
        ),
        (
            "figure-eight, state feedback",
            Config {
                external: Some(figure_eight),
                ..Config::default().ctrl("use_state_observer", 0.0)
            },
        ),
        (
            "ramps (external)",
            Config {
                external: Some(ramps),
                ..Config::default()
            },
        ),
        (
            "disturbances off",
            Config::default().plant("disturbances", 0.0),
        ),
        (
            "h = 5 ms",
            Config {
                h: 5e-3,
                ..Config::default()
            },
        ),
        (
            "h = 10 ms",
            Config {
                h: 1e-2,
                ..Config::default()
            },
        ),
        (
            "table2 + z fix (p_z=1 k_z=5)",
            Config::default()
                .preset("table2")
                .ctrl("p_z", 1.0)
                .ctrl("k_z", 5.0),
        ),
        (
            "authors_code, drag unmodelled",
            Config::default()
                .preset("authors_code")
                .ctrl("model_drag", 0.0),
        ),
        (
            "defaults, drag unmodelled",
            Config::default().ctrl("model_drag", 0.0),
        ),
        (
            "defaults, HGO uses d_hat",
            Config::default().ctrl("hgo_uses_d_hat", 1.0),
        ),
        (
            "lambda_pos = 5",
            Config::default()
                .ctrl("lambda_x", 5.0)
                .ctrl("lambda_y", 5.0)
                .ctrl("lambda_z", 5.0),
        ),
        ("noise 1 mm / 1 mrad, eps 1e-5", noisy_eps(1e-5)),
        (
            "noise 1 mm / 1 mrad, defaults (adaptive eps)",
            Config::default()
                .plant("noise_std_pos", 1e-3)
                .plant("noise_std_att", 1e-3),
        ),
        (
            "paper preset (fixed eps 1e-5)",
            Config::default().preset("paper"),
        ),
        ("noise 1 mm / 1 mrad, eps 0.02", noisy_eps(0.02)),
        ("noise 1 mm / 1 mrad, eps 0.05", noisy_eps(0.05)),
        ("eps = 0.01 (no noise)", eps_all(Config::default(), 0.01)),
        (
            "lambda_pos = 10",
            Config::default()
                .ctrl("lambda_x", 10.0)
                .ctrl("lambda_y", 10.0)
                .ctrl("lambda_z", 10.0),
        ),
        (
            "lambda_pos = 20",
            Config::default()
                .ctrl("lambda_x", 20.0)
                .ctrl("lambda_y", 20.0)
                .ctrl("lambda_z", 20.0),
        ),
        ("tau = 0.02", Config::default().ctrl("tau", 0.02)),
        ("tau = 0.5", Config::default().ctrl("tau", 0.5)),
    ];
    let want: Vec<String> = std::env::args().skip(1).collect();
    for (name, cfg) in all {
        if !want.is_empty() && !want.iter().any(|w| name.contains(w.as_str())) {
            continue;
        }
        let f = fly(&cfg);
        println!("{}", report(name, &f));
    }
}
