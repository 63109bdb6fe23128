//! Nonlinear disturbance observer of Chen (2000) for one channel (docs/model.md "Controller"
//! step 6), with `p(x) = lambda r`, so `l(x) g2 = lambda`:
//!
//! ```text
//! gamma' = -lambda gamma - lambda (lambda r_hat + f(x_hat) + g u)
//! d_hat  = gamma + lambda r_hat                        =>   d_hat' = lambda (d - d_hat)
//! ```
//!
//! # Exact discretization
//!
//! Over a step of length `h` the forcing `F = f(x_hat) + g u` is held (zero-order hold: `u` is
//! held by the plant, `f` is evaluated at the start of the step) and `r_hat` moves linearly
//! from `r0` to `r1` (first-order hold; `r1` is the rate estimate at the end of the step from
//! the state observer, or the measured rate). With `E = exp(-lambda h)` the exact solution of
//! the linear `gamma` equation is
//!
//! ```text
//! gamma1 = E gamma0 - (1 - E) F - lambda [ (1 - E) r0 + (r1 - r0) (1 - (1 - E)/(lambda h)) ]
//! ```
//!
//! (the last term is `lambda^2 int_0^h exp(-lambda (h - s)) r(s) ds` for the linear `r`).
//! Adding `lambda r1` it collapses to
//!
//! ```text
//! d_hat1 = E d_hat0 + (1 - E) ( (r1 - r0)/h - F )
//! ```
//!
//! which is what [`Do::step`] evaluates: the estimate relaxes, exactly like
//! `exp(-lambda t)`, towards the disturbance the rate change over the step reveals. The
//! observer's state is kept as `gamma` (the paper's variable); `d_hat` follows from it.

use serde::{Deserialize, Serialize};

/// State of one disturbance observer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Do {
    /// The paper's `gamma`.
    pub gamma: f64,
}

impl Do {
    /// An observer whose estimate starts at `d_hat(0) = d0` with rate `r0`.
    pub fn start(d0: f64, lambda: f64, r0: f64) -> Self {
        Do {
            gamma: d0 - lambda * r0,
        }
    }

    /// The estimate `d_hat = gamma + lambda r` (docs/model.md step 6).
    #[inline]
    pub fn d_hat(&self, lambda: f64, r: f64) -> f64 {
        self.gamma + lambda * r
    }

    /// One exact step of length `h` (derivation above): `r0`, `r1` the rate at the start and
    /// end of the step, `forcing = f(x_hat) + g u` held over it.
    pub fn step(&mut self, lambda: f64, h: f64, r0: f64, r1: f64, forcing: f64) {
        self.step_decayed(lambda, h, Self::decay(lambda, h), r0, r1, forcing);
    }

    /// The step's `E = exp(-lambda h)` (the same for every step of length `h`).
    #[inline]
    pub fn decay(lambda: f64, h: f64) -> f64 {
        libm::exp(-lambda * h)
    }

    /// [`Self::step`] with its `E = Do::decay(lambda, h)` given.
    #[inline]
    pub fn step_decayed(&mut self, lambda: f64, h: f64, e: f64, r0: f64, r1: f64, forcing: f64) {
        let d0 = self.d_hat(lambda, r0);
        // d_hat1 = E d_hat0 + (1 - E)((r1 - r0)/h - F)
        let d1 = e * d0 + (1.0 - e) * ((r1 - r0) / h - forcing);
        self.gamma = d1 - lambda * r1;
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions as independent references
mod tests {
    use super::*;

    /// A double integrator r' = F + d with a constant d: the estimate is d (1 - exp(-lambda t))
    /// at every sample, whatever the step.
    #[test]
    fn converges_to_a_constant_disturbance_like_exp_minus_lambda_t() {
        let (lambda, d) = (2.0, 0.37);
        for &h in &[1e-3f64, 1e-2, 0.1] {
            let mut r = 0.0;
            let mut obs = Do::start(0.0, lambda, r);
            let n = (5.0 / h).round() as usize;
            for k in 1..=n {
                let forcing = (k as f64 * 0.1).sin(); // any known input
                let r1 = r + h * (forcing + d);
                obs.step(lambda, h, r, r1, forcing);
                r = r1;
                let t = k as f64 * h;
                let expect = d * (1.0 - (-lambda * t).exp());
                assert!(
                    (obs.d_hat(lambda, r) - expect).abs() < 1e-12,
                    "h={h} t={t}: {} vs {expect}",
                    obs.d_hat(lambda, r)
                );
            }
        }
    }

    /// The closed form equals a fine integration of the gamma equation with linear r.
    #[test]
    fn closed_form_matches_the_gamma_equation() {
        let (lambda, h, r0, r1, forcing) = (10.0, 0.05, 0.3, -0.2, 1.7);
        let mut obs = Do::start(0.5, lambda, r0);
        let mut gamma = obs.gamma;
        let n = 200_000;
        let dt = h / n as f64;
        for i in 0..n {
            // RK2 (midpoint) on gamma' = -lambda gamma - lambda (lambda r(s) + F)
            let s = i as f64 * dt;
            let r = |s: f64| r0 + (r1 - r0) * s / h;
            let fg = |g: f64, s: f64| -lambda * g - lambda * (lambda * r(s) + forcing);
            let k1 = fg(gamma, s);
            gamma += dt * fg(gamma + 0.5 * dt * k1, s + 0.5 * dt);
        }
        obs.step(lambda, h, r0, r1, forcing);
        assert!((obs.gamma - gamma).abs() < 1e-8, "{} vs {gamma}", obs.gamma);
    }
}
