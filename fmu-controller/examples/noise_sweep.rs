//! The sensor-noise study of docs/robustness.md: the paper mission (and other paths and
//! masters) at the noise levels of the study, with fixed eps and with the adaptive HGO.
//!
//! `cargo run --release -p fmu-controller --example noise_sweep -- MODE [SEED...]`, MODE one of
//! `fixed` (all six eps alike), `split` (position x attitude eps), `adaptive` (the defaults),
//! `cgrid` (hgo_c_pos x hgo_c_att), `paths` (figure-eight, Jacobi, steps of 10 and 50 ms,
//! start-up without initialization-mode exchange), `table` (the done-when table: the defaults
//! against the best fixed eps per axis over 1e-5, 0.01, 0.02, 0.05, 0.1, with the ratio),
//! `startup` (the largest position difference between a start with and without
//! initialization-mode exchange, both masters). Seeds default to 2 (the plant's default);
//! `LEVELS=0,2` picks levels of the study by index (`table`).

#[path = "../tests/common/mod.rs"]
mod common;
#[path = "../tests/robust/mod.rs"]
mod robust;

use robust::*;

fn mm(x: [f64; 3]) -> String {
    format!("{:.1} / {:.1} / {:.1}", 1e3 * x[0], 1e3 * x[1], 1e3 * x[2])
}

fn line(level: (f64, f64), what: &str, seed: i32, o: &Out) {
    println!(
        "| {:.0} mm / {:.0} mrad | {what} | {seed} | {} | {} | {} / {} | eps x {:.4} phi {:.4} psi {:.4} | sigma x {:.2e} phi {:.2e}{} |",
        level.0 * 1e3,
        level.1 * 1e3,
        mm(o.rmse),
        mm(o.max_err),
        o.sat_steps,
        o.sat_after,
        o.eps_end[3],
        o.eps_end[0],
        o.eps_end[2],
        o.sigma_end[3],
        o.sigma_end[0],
        o.failed_at.map_or(String::new(), |t| format!(" FAILED at {t:.2}")),
    );
}

fn att_pos(mut cfg: Config, ep: f64, ea: f64) -> Config {
    for (i, c) in fmu_controller::CHANNELS.iter().enumerate() {
        cfg = cfg.ctrl(&format!("eps_{c}"), if i >= 3 { ep } else { ea });
    }
    cfg.ctrl("hgo_c_pos", 0.0).ctrl("hgo_c_att", 0.0)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().map_or("adaptive", |s| s.as_str()).to_string();
    let seeds: Vec<i32> = if args.len() > 1 {
        args[1..].iter().map(|s| s.parse().expect("seed")).collect()
    } else {
        vec![2]
    };
    println!("| noise pos / att | setting | seed | RMSE x / y / z [mm] | max err x / y / z [mm] | sat steps all / after 2 s | eps, sigma_hat at 120 s |");
    println!("|---|---|---|---|---|---|---|");
    match mode.as_str() {
        "fixed" => {
            for &seed in &seeds {
                for level in LEVELS {
                    for eps in [1e-5, 0.005, 0.01, 0.02, 0.03, 0.05, 0.1] {
                        let o = fly(
                            &fixed_eps(noisy(Config::default(), level, seed), eps),
                            true,
                            false,
                        );
                        line(level, &format!("eps {eps}"), seed, &o);
                    }
                }
            }
        }
        "split" => {
            for &seed in &seeds {
                for level in LEVELS {
                    for ep in [0.01, 0.02, 0.03, 0.05] {
                        for ea in [0.003, 0.01, 0.02, 0.03, 0.05] {
                            let o = fly(
                                &att_pos(noisy(Config::default(), level, seed), ep, ea),
                                true,
                                false,
                            );
                            line(level, &format!("eps pos {ep} att {ea}"), seed, &o);
                        }
                    }
                }
            }
        }
        "cgrid" => {
            let cp: Vec<f64> = std::env::var("CP").map_or(vec![0.2, 0.3, 0.4], |s| {
                s.split(',').map(|x| x.parse().unwrap()).collect()
            });
            let ca: Vec<f64> = std::env::var("CA").map_or(vec![0.1, 0.2, 0.3], |s| {
                s.split(',').map(|x| x.parse().unwrap()).collect()
            });
            for &seed in &seeds {
                for &a in &cp {
                    for &b in &ca {
                        for level in LEVELS {
                            let cfg = noisy(Config::default(), level, seed)
                                .ctrl("hgo_c_pos", a)
                                .ctrl("hgo_c_att", b);
                            let o = fly(&cfg, true, false);
                            line(level, &format!("c_pos {a} c_att {b}"), seed, &o);
                        }
                    }
                }
            }
        }
        "adaptive" => {
            for &seed in &seeds {
                for level in LEVELS {
                    let o = fly(&noisy(Config::default(), level, seed), true, false);
                    line(level, "adaptive (defaults)", seed, &o);
                }
            }
        }
        "paths" => {
            for &seed in &seeds {
                for level in LEVELS {
                    let f8 = Config {
                        external: Some(figure_eight),
                        ..Config::default()
                    };
                    let jac = Config {
                        master: Master::Jacobi,
                        ..Config::default()
                    };
                    let h10 = Config {
                        h: 1e-2,
                        ..Config::default()
                    };
                    let h50 = Config {
                        h: 5e-2,
                        ..Config::default()
                    };
                    for (name, cfg) in [
                        ("figure-eight", f8),
                        ("Jacobi", jac),
                        ("h = 10 ms", h10),
                        ("h = 50 ms", h50),
                    ] {
                        let o = fly(&noisy(cfg.clone(), level, seed), true, false);
                        line(level, &format!("{name}, adaptive"), seed, &o);
                        for eps in [0.01, 0.02, 0.05] {
                            let o = fly(
                                &fixed_eps(noisy(cfg.clone(), level, seed), eps),
                                true,
                                false,
                            );
                            line(level, &format!("{name}, eps {eps}"), seed, &o);
                        }
                    }
                }
            }
        }
        "table" => {
            let pick: Vec<usize> = std::env::var("LEVELS")
                .map_or((0..LEVELS.len()).collect(), |s| {
                    s.split(',').map(|x| x.parse().unwrap()).collect()
                });
            println!();
            println!("| noise pos / att | seed | defaults RMSE x / y / z [mm] | best fixed x / y / z [mm] (eps) | ratio x / y / z | worst | sat after 2 s | eps_x / eps_phi at 120 s |");
            println!("|---|---|---|---|---|---|---|---|");
            for &seed in &seeds {
                for &li in &pick {
                    let level = LEVELS[li];
                    let a = fly(&noisy(Config::default(), level, seed), true, false);
                    let mut best = [(f64::INFINITY, 0.0); 3];
                    for eps in [1e-5, 0.01, 0.02, 0.05, 0.1] {
                        let o = fly(
                            &fixed_eps(noisy(Config::default(), level, seed), eps),
                            true,
                            false,
                        );
                        for (b, &r) in best.iter_mut().zip(&o.rmse) {
                            if r < b.0 {
                                *b = (r, eps);
                            }
                        }
                    }
                    let ratio: [f64; 3] = std::array::from_fn(|i| a.rmse[i] / best[i].0);
                    println!(
                        "| {:.0} mm / {:.0} mrad | {seed} | {} | {:.1} / {:.1} / {:.1} ({} / {} / {}) | {:.3} / {:.3} / {:.3} | {:.3} | {} | {:.4} / {:.4} |",
                        level.0 * 1e3,
                        level.1 * 1e3,
                        mm(a.rmse),
                        1e3 * best[0].0,
                        1e3 * best[1].0,
                        1e3 * best[2].0,
                        best[0].1,
                        best[1].1,
                        best[2].1,
                        ratio[0],
                        ratio[1],
                        ratio[2],
                        ratio.iter().cloned().fold(0.0, f64::max),
                        a.sat_after,
                        a.eps_end[3],
                        a.eps_end[0],
                    );
                }
            }
        }
        "startup" => {
            // the paper mission at the defaults, noise-free, with and without the exchange
            println!();
            println!(
                "| master | max \\|p_init - p_none\\| over the flight [mm] | axis | at t [s] |"
            );
            println!("|---|---|---|---|");
            for (name, master) in [
                ("Gauss-Seidel", Master::GaussSeidel),
                ("Jacobi", Master::Jacobi),
            ] {
                let cfg = Config {
                    master,
                    ..Config::default()
                };
                let (a, b) = (fly(&cfg, true, true), fly(&cfg, false, true));
                assert_eq!(a.traj.len(), b.traj.len());
                let mut worst = (0.0, 0, 0.0);
                for (ra, rb) in a.traj.iter().zip(&b.traj) {
                    for i in 0..3 {
                        let d = (ra[1 + i] - rb[1 + i]).abs();
                        if d > worst.0 {
                            worst = (d, i, ra[0]);
                        }
                    }
                }
                println!(
                    "| {name} | {:.4} | {} | {:.3} |",
                    1e3 * worst.0,
                    ["x", "y", "z"][worst.1],
                    worst.2
                );
            }
        }
        "dump" => {
            // dump PRESET: the paper mission's t, x, y, z at full precision (CSV, no header)
            let preset = std::env::var("PRESET").unwrap_or_else(|_| "default".into());
            let master = if std::env::var("JACOBI").is_ok() {
                Master::Jacobi
            } else {
                Master::GaussSeidel
            };
            let cfg = Config {
                master,
                ..Config::default().preset(&preset)
            };
            let o = fly(&cfg, std::env::var("NO_INIT").is_err(), true);
            for r in &o.traj {
                eprintln!("{:?},{:?},{:?},{:?}", r[0], r[1], r[2], r[3]);
            }
        }
        m => panic!("unknown mode {m}"),
    }
}
