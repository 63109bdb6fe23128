//! A closed loop for the noise and start-up studies (docs/robustness.md): the in-process loop
//! of `tests/common/mod.rs` with two more choices, whether the master hands the plant's outputs
//! to the controller in initialization mode, and a record of the trajectory; it counts rotor
//! saturation after the take-off separately and reads the adaptive HGO's outputs at the end.

#![allow(dead_code)]

use fmi2_cs::{Instance, Log, Model, Status};
use fmu_controller::{Controller, FROM_PLANT, TO_PLANT};
use fmu_plant::Plant;

#[allow(unused_imports)]
pub use crate::common::{figure_eight, helix, Config, Master};

/// Saturation is counted "after the take-off" from this time on [s].
pub const T_AFTER_TAKEOFF: f64 = 2.0;

/// What a flight measured.
#[derive(Clone, Debug, Default)]
pub struct Out {
    /// RMSE of x, y, z over t >= 10 s [m].
    pub rmse: [f64; 3],
    /// Max |error| of x, y, z over t >= 10 s [m].
    pub max_err: [f64; 3],
    /// Largest z - z_r during the first 10 s [m].
    pub overshoot_z: f64,
    /// Steps with a saturated rotor command (controller flag or plant limits), all of them.
    pub sat_steps: usize,
    /// The same from `T_AFTER_TAKEOFF` on.
    pub sat_after: usize,
    /// Failed at this time, if so.
    pub failed_at: Option<f64>,
    /// `t, x, y, z` after every step (if recorded).
    pub traj: Vec<[f64; 4]>,
    /// The controller's `eps_hat_*` and `sigma_hat_*` at the end (channel order).
    pub eps_end: [f64; 6],
    pub sigma_end: [f64; 6],
}

fn vrs<M: Model>(names: &[&str]) -> Vec<u32> {
    names
        .iter()
        .map(|n| Instance::<M>::vr(n).unwrap_or_else(|| panic!("no variable {n}")))
        .collect()
}

fn ok(s: Status, what: &str) {
    assert!(matches!(s, Status::Ok | Status::Warning), "{what}: {s:?}");
}

/// Fly `cfg`; `init_exchange`: the master sets the plant's outputs into the controller in
/// initialization mode (otherwise the first values the controller sees come before its first
/// `do_step`); `record`: keep the trajectory.
pub fn fly(cfg: &Config, init_exchange: bool, record: bool) -> Out {
    let mut plant =
        Instance::<Plant>::new("plant", Log::capture(Plant::INFO.log_categories), false);
    let mut ctrl = Instance::<Controller>::new(
        "controller",
        Log::capture(Controller::INFO.log_categories),
        false,
    );
    ok(plant.setup_experiment(None, 0.0, Some(cfg.t_end)), "setup");
    ok(ctrl.setup_experiment(None, 0.0, Some(cfg.t_end)), "setup");
    ok(plant.enter_initialization_mode(), "plant init");
    ok(ctrl.enter_initialization_mode(), "controller init");
    for (k, v) in &cfg.plant {
        ok(plant.set_by_name(k, *v), k);
    }
    for (k, v) in &cfg.controller {
        ok(ctrl.set_by_name(k, *v), k);
    }
    if cfg.external.is_some() {
        ok(ctrl.set_by_name("reference", 2.0), "reference");
    }
    ok(plant.exit_initialization_mode(), "plant exit init");
    let p_meas = vrs::<Plant>(&FROM_PLANT);
    let c_meas = vrs::<Controller>(&FROM_PLANT);
    let p_truth = vrs::<Plant>(&["x", "y", "z"]);
    let c_ext = vrs::<Controller>(&["x_ref", "y_ref", "z_ref", "psi_ref"]);
    let c_omega = vrs::<Controller>(&TO_PLANT);
    let p_omega = vrs::<Plant>(&TO_PLANT);
    let c_sat = vrs::<Controller>(&["rotor_saturated"]);
    let names: Vec<String> = ["eps_hat", "sigma_hat"]
        .iter()
        .flat_map(|g| {
            fmu_controller::CHANNELS
                .iter()
                .map(move |c| format!("{g}_{c}"))
        })
        .collect();
    let c_adapt = vrs::<Controller>(&names.iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let omega_max = cfg
        .plant
        .iter()
        .rev()
        .find(|p| p.0 == "omega_max")
        .map_or(1500.0, |p| p.1);
    let mut meas = [0.0; 12];
    if init_exchange {
        ok(plant.get_real(&p_meas, &mut meas), "get meas");
        ok(ctrl.set_real(&c_meas, &meas), "set meas");
        if let Some(f) = cfg.external {
            ok(ctrl.set_real(&c_ext, &f(0.0)), "set ext");
        }
    }
    ok(ctrl.exit_initialization_mode(), "controller exit init");
    let n = (cfg.t_end / cfg.h).round() as usize;
    let reference = cfg.external.or(cfg.compare).unwrap_or(helix);
    let mut out = Out {
        overshoot_z: f64::NEG_INFINITY,
        ..Default::default()
    };
    let (mut w, mut truth, mut sat) = ([0.0; 4], [0.0; 3], [false]);
    let mut se = [0.0; 3];
    let mut ne = 0usize;
    for k in 0..n {
        let t = k as f64 * cfg.h;
        let t1 = t + cfg.h;
        ok(ctrl.get_real(&c_omega, &mut w), "get omega");
        let plant_limit = w.iter().any(|&x| x <= 0.0 || x >= omega_max);
        ok(plant.set_real(&p_omega, &w), "set omega");
        if cfg.master == Master::Jacobi {
            ok(plant.get_real(&p_meas, &mut meas), "get meas");
            ok(ctrl.set_real(&c_meas, &meas), "set meas");
            if let Some(f) = cfg.external {
                ok(ctrl.set_real(&c_ext, &f(t)), "set ext");
            }
        }
        if !matches!(plant.do_step(t, cfg.h), Status::Ok | Status::Warning) {
            out.failed_at = Some(t);
            break;
        }
        if cfg.master == Master::GaussSeidel {
            ok(plant.get_real(&p_meas, &mut meas), "get meas");
            ok(ctrl.set_real(&c_meas, &meas), "set meas");
            if let Some(f) = cfg.external {
                ok(ctrl.set_real(&c_ext, &f(t1)), "set ext");
            }
        }
        if !matches!(ctrl.do_step(t, cfg.h), Status::Ok | Status::Warning) {
            out.failed_at = Some(t);
            break;
        }
        ok(plant.get_real(&p_truth, &mut truth), "get truth");
        ok(ctrl.get_boolean(&c_sat, &mut sat), "get saturated");
        if sat[0] || plant_limit {
            out.sat_steps += 1;
            if t1 >= T_AFTER_TAKEOFF {
                out.sat_after += 1;
            }
        }
        if record {
            out.traj.push([t1, truth[0], truth[1], truth[2]]);
        }
        if !truth.iter().all(|x| x.is_finite()) || truth[2].abs() > 1e3 {
            out.failed_at = Some(t1);
            break;
        }
        let r = reference(t1);
        if t1 < 10.0 {
            out.overshoot_z = out.overshoot_z.max(truth[2] - r[2]);
        } else {
            ne += 1;
            for i in 0..3 {
                let e = truth[i] - r[i];
                se[i] += e * e;
                out.max_err[i] = out.max_err[i].max(e.abs());
            }
        }
    }
    out.rmse = se.map(|x| (x / ne.max(1) as f64).sqrt());
    if out.failed_at.is_some() || ne == 0 {
        out.rmse = [f64::INFINITY; 3];
        out.max_err = [f64::INFINITY; 3];
    }
    let mut a = [0.0; 12];
    ok(ctrl.get_real(&c_adapt, &mut a), "get eps_hat, sigma_hat");
    out.eps_end.copy_from_slice(&a[..6]);
    out.sigma_end.copy_from_slice(&a[6..]);
    out
}

/// The noise levels of the study: `(noise_std_pos [m], noise_std_att [rad])`.
pub const LEVELS: [(f64, f64); 5] = [
    (0.0, 0.0),
    (1e-3, 1e-3),
    (5e-3, 2e-3),
    (1e-2, 5e-3),
    (2e-2, 1e-2),
];

/// `cfg` with the plant's noise and seed set.
pub fn noisy(cfg: Config, level: (f64, f64), seed: i32) -> Config {
    cfg.plant("noise_std_pos", level.0)
        .plant("noise_std_att", level.1)
        .plant("noise_seed", seed as f64)
}

/// `cfg` with a fixed eps: all six `eps_*` set to `eps` and the adaptation off.
pub fn fixed_eps(mut cfg: Config, eps: f64) -> Config {
    for c in fmu_controller::CHANNELS {
        cfg = cfg.ctrl(&format!("eps_{c}"), eps);
    }
    cfg.ctrl("hgo_c_pos", 0.0).ctrl("hgo_c_att", 0.0)
}
