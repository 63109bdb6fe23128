//! Classic cascaded PID baseline (`control_law = pid`): the linear controller practitioners
//! reach for first (docs/model.md "The comparison in the paper").
//!
//! Outer loop, per position axis: `U = kp e + ki int(e) + kd e'`, `e = z1 - a`, `e' = z2 - r`
//! (reference and its rate from the same command filters, state from the same observer or
//! sensors as the backstepping law), then the same coupling to `phi_des, theta_des, U_p`.
//! Inner loop, per attitude axis: angular acceleration `alpha = kp e + ki int(e) + kd e'`,
//! torque inputs `U_phi = alpha Ix / l`, `U_theta = alpha Iy / l`, `U_psi = alpha Iz`, then the
//! same mixing. No model terms, no disturbance observer. The integral is clamped so that
//! `|ki int(e)|` stays below a fixed authority (anti-windup).

use serde::{Deserialize, Serialize};

/// Authority of the integral term of the position loops [m/s2].
pub const I_LIMIT_POSITION: f64 = 3.0;
/// Authority of the integral term of the attitude loops [rad/s2].
pub const I_LIMIT_ATTITUDE: f64 = 20.0;

/// One PID channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    /// Integral of the error.
    pub integral: f64,
}

impl Pid {
    /// The PID output for error `e` and error rate `e_dot`.
    pub fn output(&self, kp: f64, ki: f64, kd: f64, e: f64, e_dot: f64) -> f64 {
        kp * e + ki * self.integral + kd * e_dot
    }

    /// Integrate the error over a step of length `h` (rectangle rule), clamped so that
    /// `|ki integral| <= limit`.
    pub fn integrate(&mut self, ki: f64, e: f64, h: f64, limit: f64) {
        self.integral += e * h;
        if ki > 0.0 {
            let m = limit / ki;
            self.integral = self.integral.clamp(-m, m);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pid_rejects_a_constant_disturbance_on_a_double_integrator() {
        // a'' = u + d with the default position gains: the integral removes the offset.
        let (kp, ki, kd, d) = (4.0, 1.0, 3.0, 0.5);
        let mut pid = Pid::default();
        let (mut a, mut r) = (0.0f64, 0.0f64);
        let h = 1e-3;
        for _ in 0..60_000 {
            let e = 1.0 - a;
            let u = pid.output(kp, ki, kd, e, -r);
            pid.integrate(ki, e, h, I_LIMIT_POSITION);
            r += h * (u + d);
            a += h * r;
        }
        assert!((a - 1.0).abs() < 1e-4, "a = {a}");
        assert!((ki * pid.integral + d).abs() < 1e-3);
    }

    #[test]
    fn integral_is_clamped() {
        let mut pid = Pid::default();
        for _ in 0..1000 {
            pid.integrate(2.0, 10.0, 0.1, 3.0);
        }
        assert_eq!(pid.integral, 1.5);
    }
}
