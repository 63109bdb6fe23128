//! Inversion of the plant's rotor mixing (docs/model.md "Plant", plus configuration) to rotor speeds.
//!
//! The plant maps squared speeds `W_i = w_i^2` to
//!
//! ```text
//! U_p     = b (W1 + W2 + W3 + W4)
//! U_phi   = b (W4 - W2)            (the paper prints a sum: errata)
//! U_theta = b (W3 - W1)            (likewise)
//! U_psi   = d (W1 - W2 + W3 - W4)
//! Omega_r = w1 - w2 + w3 - w4
//! ```
//!
//! With `S = U_p / b` and `Y = U_psi / d`: `W1 + W3 = (S + Y)/2`, `W2 + W4 = (S - Y)/2`, so
//!
//! ```text
//! W1 = S/4 + Y/4 - U_theta/(2b)      W3 = S/4 + Y/4 + U_theta/(2b)
//! W2 = S/4 - Y/4 - U_phi/(2b)        W4 = S/4 - Y/4 + U_phi/(2b)
//! ```
//!
//! Each `W_i` is clamped to `[omega_min^2, omega_max^2]` and square-rooted. When a clamp is
//! active the controller warns through the log, at most once per `WARN_INTERVAL` of simulated
//! time (with the number of saturated steps since the last warning).

use fmi_cs::Log;
use serde::{Deserialize, Serialize};

/// The four inputs of the plant's rotor model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Total thrust [N].
    pub u_p: f64,
    /// Roll input [N] (torque = l U_phi).
    pub u_phi: f64,
    /// Pitch input [N] (torque = l U_theta).
    pub u_theta: f64,
    /// Yaw torque [N m].
    pub u_psi: f64,
}

/// Squared rotor speeds that produce `u` exactly (module docs).
pub fn invert(u: &Inputs, b: f64, d: f64) -> [f64; 4] {
    let s4 = u.u_p / (4.0 * b); // S/4
    let y4 = u.u_psi / (4.0 * d); // Y/4
    let ph = u.u_phi / (2.0 * b);
    let th = u.u_theta / (2.0 * b);
    [s4 + y4 - th, s4 - y4 - ph, s4 + y4 + th, s4 - y4 + ph]
}

/// The plant's mixing: the inputs and `Omega_r` the rotor speeds `w` produce.
pub fn forward(w: &[f64; 4], b: f64, d: f64) -> (Inputs, f64) {
    let sq = [w[0] * w[0], w[1] * w[1], w[2] * w[2], w[3] * w[3]];
    let u = Inputs {
        u_p: b * (sq[0] + sq[1] + sq[2] + sq[3]),
        u_phi: b * (sq[3] - sq[1]),
        u_theta: b * (sq[2] - sq[0]),
        u_psi: d * (sq[0] - sq[1] + sq[2] - sq[3]),
    };
    (u, w[0] - w[1] + w[2] - w[3])
}

/// Rotor speeds from squared speeds, clamped to `[omega_min, omega_max]`; `true` if a clamp
/// was active.
pub fn rotor_speeds(w_sq: &[f64; 4], omega_min: f64, omega_max: f64) -> ([f64; 4], bool) {
    let (lo, hi) = (omega_min * omega_min, omega_max * omega_max);
    let mut w = [0.0; 4];
    let mut sat = false;
    for (wi, &sq) in w.iter_mut().zip(w_sq) {
        if sq < lo || sq > hi {
            sat = true;
        }
        *wi = sq.clamp(lo, hi).sqrt();
    }
    (w, sat)
}

/// Minimum simulated time between two saturation warnings [s].
pub const WARN_INTERVAL: f64 = 1.0;

/// Rate limiter of the saturation warning.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SaturationWarner {
    /// Time of the last warning (`None` before the first).
    pub last: Option<f64>,
    /// Saturated steps since the last warning.
    pub pending: u64,
    /// Saturated steps in total.
    pub total: u64,
}

impl SaturationWarner {
    /// Record whether the command at time `t` saturated; warn at most once per
    /// `WARN_INTERVAL`.
    pub fn record(
        &mut self,
        t: f64,
        saturated: bool,
        w_sq: &[f64; 4],
        omega_min: f64,
        omega_max: f64,
        log: &mut Log,
    ) {
        if !saturated {
            return;
        }
        self.pending += 1;
        self.total += 1;
        let due = match self.last {
            None => true,
            Some(t0) => t - t0 >= WARN_INTERVAL,
        };
        if due {
            let w: [f64; 4] = w_sq.map(|x| x.max(0.0).sqrt());
            log.warning(format_args!(
                "t = {t:.6} s: rotor command saturated (wanted omega = [{:.1}, {:.1}, {:.1}, {:.1}] rad/s, \
                 limits [{omega_min}, {omega_max}]); {} saturated step(s) since the last warning",
                w[0], w[1], w[2], w[3], self.pending
            ));
            self.last = Some(t);
            self.pending = 0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const B: f64 = 2.980e-6;
    const D: f64 = 7.5e-7;

    #[test]
    fn inversion_round_trips_with_the_mixing() {
        for u in [
            Inputs {
                u_p: 6.3765,
                u_phi: 0.0,
                u_theta: 0.0,
                u_psi: 0.0,
            },
            Inputs {
                u_p: 8.0,
                u_phi: 0.3,
                u_theta: -0.2,
                u_psi: 0.01,
            },
            Inputs {
                u_p: 5.0,
                u_phi: -0.4,
                u_theta: 0.5,
                u_psi: -0.02,
            },
        ] {
            let w_sq = invert(&u, B, D);
            let (w, sat) = rotor_speeds(&w_sq, 0.0, 1500.0);
            assert!(!sat);
            let (v, _) = forward(&w, B, D);
            assert!((v.u_p - u.u_p).abs() < 1e-12 * u.u_p.abs().max(1.0));
            assert!((v.u_phi - u.u_phi).abs() < 1e-12);
            assert!((v.u_theta - u.u_theta).abs() < 1e-12);
            assert!((v.u_psi - u.u_psi).abs() < 1e-13);
        }
    }

    #[test]
    fn signs_follow_the_plant() {
        // positive roll input speeds up rotor 4 and slows rotor 2, etc.
        let w = invert(
            &Inputs {
                u_p: 6.0,
                u_phi: 0.1,
                u_theta: 0.0,
                u_psi: 0.0,
            },
            B,
            D,
        );
        assert!(w[3] > w[1] && w[0] == w[2]);
        let w = invert(
            &Inputs {
                u_p: 6.0,
                u_phi: 0.0,
                u_theta: 0.1,
                u_psi: 0.0,
            },
            B,
            D,
        );
        assert!(w[2] > w[0] && w[1] == w[3]);
        let w = invert(
            &Inputs {
                u_p: 6.0,
                u_phi: 0.0,
                u_theta: 0.0,
                u_psi: 0.01,
            },
            B,
            D,
        );
        assert!(w[0] > w[1] && w[2] > w[3]);
    }

    #[test]
    fn clamps_and_warns_at_a_limited_rate() {
        let w_sq = invert(
            &Inputs {
                u_p: 100.0,
                u_phi: 0.0,
                u_theta: 0.0,
                u_psi: 0.0,
            },
            B,
            D,
        );
        let (w, sat) = rotor_speeds(&w_sq, 100.0, 1500.0);
        assert!(sat && w.iter().all(|&x| x == 1500.0));
        let w_sq = invert(
            &Inputs {
                u_p: 0.0,
                u_phi: 0.0,
                u_theta: 0.0,
                u_psi: 0.0,
            },
            B,
            D,
        );
        let (w, sat) = rotor_speeds(&w_sq, 100.0, 1500.0);
        assert!(sat && w.iter().all(|&x| x == 100.0));

        let mut log = Log::capture(&[]);
        let mut warn = SaturationWarner::default();
        for k in 0..3000 {
            warn.record(k as f64 * 1e-3, true, &w_sq, 100.0, 1500.0, &mut log);
        }
        // t = 0, 1, 2 s
        assert_eq!(log.captured().len(), 3);
        assert_eq!(warn.total, 3000);
    }
}
