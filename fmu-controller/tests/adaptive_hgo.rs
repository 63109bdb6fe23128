//! The adaptive high-gain observer (adaptive_eps.rs, docs/robustness.md) and the start-up that
//! does not depend on the master (startup.rs), in the closed loop with the plant.
//!
//! The 1.15 criterion is checked against a sweep flown here, not against stored numbers: at each
//! noise level of the study, for noise seeds other than the tuning seed (2), the defaults' RMSE
//! per axis must be at most 1.15 times the best RMSE of that axis over the fixed-eps columns
//! `eps = 1e-5, 0.01, 0.02, 0.05, 0.1` (all six eps alike), with no rotor saturation after the
//! take-off.

#![allow(clippy::needless_range_loop)]

mod common;
mod robust;

use robust::*;

/// The fixed-eps columns of the study.
const COLUMNS: [f64; 5] = [1e-5, 0.01, 0.02, 0.05, 0.1];

/// Fly `cfgs` on two threads (the flights are independent).
fn fly_all(cfgs: Vec<Config>) -> Vec<Out> {
    let half = cfgs.len().div_ceil(2);
    let (a, b) = cfgs.split_at(half);
    std::thread::scope(|s| {
        let ha = s.spawn(|| a.iter().map(|c| fly(c, true, false)).collect::<Vec<_>>());
        let hb = s.spawn(|| b.iter().map(|c| fly(c, true, false)).collect::<Vec<_>>());
        let mut out = ha.join().unwrap();
        out.extend(hb.join().unwrap());
        out
    })
}

/// The columns flown at the noisy levels: `eps = 1e-5` diverges or saturates there and `0.1` is
/// worse than `0.05` on every axis (docs/robustness.md, seeds 2, 3, 4), so neither can be the
/// best of an axis; leaving them out keeps the debug-build test short without loosening it.
const NOISY_COLUMNS: [f64; 3] = [0.01, 0.02, 0.05];

#[test]
fn defaults_within_1_15_of_the_best_fixed_eps_for_seeds_3_and_4() {
    // noise-free flights do not depend on the seed: flown once
    let mut rows: Vec<(String, Vec<Config>)> = vec![(
        "noise-free".into(),
        std::iter::once(Config::default())
            .chain(COLUMNS.iter().map(|&e| fixed_eps(Config::default(), e)))
            .collect(),
    )];
    for seed in [3, 4] {
        for level in &LEVELS[1..] {
            let row = std::iter::once(noisy(Config::default(), *level, seed))
                .chain(
                    NOISY_COLUMNS
                        .iter()
                        .map(|&e| fixed_eps(noisy(Config::default(), *level, seed), e)),
                )
                .collect();
            rows.push((format!("seed {seed}, noise {level:?}"), row));
        }
    }
    let lens: Vec<usize> = rows.iter().map(|r| r.1.len()).collect();
    let mut outs = fly_all(rows.iter().flat_map(|r| r.1.clone()).collect()).into_iter();
    let mut bad = vec![];
    for ((name, _), n) in rows.iter().zip(lens) {
        let row: Vec<Out> = outs.by_ref().take(n).collect();
        let adaptive = &row[0];
        let best: [f64; 3] = std::array::from_fn(|i| {
            row[1..]
                .iter()
                .map(|o| o.rmse[i])
                .fold(f64::INFINITY, f64::min)
        });
        println!(
            "{name}: adaptive RMSE {:.4?} (eps_x {:.4}, eps_phi {:.4}), best fixed {:.4?}, sat after take-off {}",
            adaptive.rmse, adaptive.eps_end[3], adaptive.eps_end[0], best, adaptive.sat_after
        );
        assert!(adaptive.failed_at.is_none(), "{name}: failed");
        for i in 0..3 {
            if adaptive.rmse[i] > 1.15 * best[i] {
                bad.push(format!(
                    "{name} axis {i}: {} > 1.15 x {}",
                    adaptive.rmse[i], best[i]
                ));
            }
        }
        if adaptive.sat_after != 0 {
            bad.push(format!("{name}: {} saturated steps", adaptive.sat_after));
        }
    }
    assert!(bad.is_empty(), "{bad:#?}");
}

/// The noise estimate of the closed loop recovers the plant's sigma on every channel (the
/// plant's noise is white per sample; the estimate is open-loop in the samples).
#[test]
fn closed_loop_noise_estimate_recovers_the_plant_sigma() {
    let o = fly(&noisy(Config::default(), (1e-2, 5e-3), 7), true, false);
    for i in 0..6 {
        let want = if i >= 3 { 1e-2 } else { 5e-3 };
        assert!(
            (o.sigma_end[i] / want - 1.0).abs() < 0.1,
            "channel {i}: sigma_hat {} vs {want}",
            o.sigma_end[i]
        );
        // eps = c sqrt(sigma_hat), c = 0.35 position, 0.3 attitude (within the hysteresis)
        let c = if i >= 3 { 0.35 } else { 0.3 };
        let e = c * o.sigma_end[i].sqrt();
        assert!(
            (o.eps_end[i] / e - 1.0).abs() <= 0.051,
            "channel {i}: eps {} vs {e}",
            o.eps_end[i]
        );
    }
}

/// Noise-free, the defaults still meet the paper-mission bounds of the controller issue.
#[test]
fn noise_free_defaults_keep_the_issue_bounds() {
    let o = fly(&Config::default(), true, false);
    assert!(o.failed_at.is_none());
    for i in 0..3 {
        assert!(o.rmse[i] <= 0.02 && o.max_err[i] <= 0.1, "{o:?}");
    }
    assert!(o.overshoot_z <= 0.01, "overshoot {}", o.overshoot_z);
    assert_eq!(o.sat_steps, 0);
    // the floor: the residual model error alone keeps eps far below a noisy flight's
    assert!(o.eps_end.iter().all(|&e| e < 1e-3), "{:?}", o.eps_end);
}

/// The `paper` preset is the fixed observer: eps stays exactly 1e-5 on every channel, and the
/// flight measures like the pre-adaptive default (docs/controller.md, defaults row: RMSE 6.9 /
/// 6.6 / 7.2 mm).
#[test]
fn paper_preset_is_the_fixed_eps_observer() {
    let o = fly(&Config::default().preset("paper"), true, false);
    assert!(o.eps_end.iter().all(|&e| e == 1e-5), "{:?}", o.eps_end);
    let want = [0.0069, 0.0066, 0.0072];
    for i in 0..3 {
        assert!((o.rmse[i] - want[i]).abs() < 5e-5, "{:?}", o.rmse);
    }
}

fn max_diff(a: &Out, b: &Out) -> f64 {
    assert_eq!(a.traj.len(), b.traj.len());
    a.traj
        .iter()
        .zip(&b.traj)
        .map(|(p, q)| (1..4).map(|i| (p[i] - q[i]).abs()).fold(0.0, f64::max))
        .fold(0.0, f64::max)
}

/// The paper mission with and without the initialization-mode exchange agrees within 1 mm over
/// the whole flight, in a Jacobi loop (libcosim) and in a Gauss-Seidel one.
#[test]
fn start_does_not_depend_on_the_initialization_exchange() {
    for master in [Master::Jacobi, Master::GaussSeidel] {
        let cfg = Config {
            master,
            ..Config::default()
        };
        let (a, b) = std::thread::scope(|s| {
            let ha = s.spawn(|| fly(&cfg, true, true));
            let hb = s.spawn(|| fly(&cfg, false, true));
            (ha.join().unwrap(), hb.join().unwrap())
        });
        let d = max_diff(&a, &b);
        println!("{master:?}: max |difference| with and without exchange = {d:.3e} m");
        assert!(b.failed_at.is_none() && b.sat_after == 0);
        assert!(d < 1e-3, "{master:?}: {d} m");
    }
}
