//! Noise-adaptive gain of the high-gain observer (docs/controller.md "Adaptive eps"): each
//! channel estimates the standard deviation `sigma` of its measurement noise online, from the
//! samples alone, and runs its HGO with
//!
//! ```text
//! eps = max(eps_floor, c sqrt(sigma_hat))          (eps_floor = the eps_* parameter)
//! ```
//!
//! # Why `sqrt(sigma)`
//!
//! For the 2nd-order HGO the steady rate-estimate error has two parts (Khalil, "High-gain
//! observers in nonlinear feedback control", the `eps M + sigma / eps` trade-off): the model
//! error `M` (unmodelled acceleration) passes with gain `~ eps`, the measurement noise `sigma`
//! with gain `~ 1/eps`. Their sum is smallest at `eps* = sqrt(sigma / M)`, i.e. `c = 1/sqrt(M)`
//! with `M` a property of the channel (the study in docs/robustness.md measures `c`).
//!
//! # Noise estimate: model-corrected second differences
//!
//! With samples `y_k = a(t_k) + n_k`, `n_k` white with variance `sigma^2`, at equal steps `h`,
//! the second difference `y_k - 2 y_{k-1} + y_{k-2}` has noise variance `(1 + 4 + 1) sigma^2 =
//! 6 sigma^2` and a trajectory part `h^2 a''` (triangular average over the two steps). The
//! observer's own model term `w` (held per internal step: `f(x_hat) + g u`, the applied input)
//! predicts most of `a''`; with `w_k` its mean over step `k` the trajectory part is removed to
//! first order by
//!
//! ```text
//! e_k = y_k - 2 y_{k-1} + y_{k-2} - h^2 (w_k + w_{k-1}) / 2,     E[e_k^2] = 6 sigma^2 + (h^2 d)^2
//! ```
//!
//! (`d` the unmodelled acceleration: the disturbances, the model errors). The variance is
//! averaged by a first-order filter of time constant `tau` (the `hgo_noise_tau` parameter),
//! started as a running mean: `var_k = var_{k-1} + alpha_k (e_k^2 / 6 - var_{k-1})`, `alpha_k =
//! max(h / tau, 1 / k)`. So the estimate is right after a few samples and then moves only
//! slowly: a disturbance step (one or two large `e_k`) shifts it by `h / tau` of its square.
//! Nothing here depends on `eps`: the estimate is open-loop in the measurements.
//!
//! # Switching `eps`
//!
//! `eps` starts at `eps_floor`. During the first [`WARMUP`] residuals the estimate is a mean of
//! few samples, and an HGO with the paper's tiny `eps` hands the noise differentiated to the law
//! (a rate error of `sqrt(2) sigma / h`); so until then `eps` is at least [`EPS_WARMUP`], a value
//! that flies every noise level of the study (and costs nothing noise-free over so short a
//! time). After that `eps` follows the law above, changed only when it moves by more than
//! [`HYSTERESIS`] (relative), so the transition matrix `exp(A h)` is recomputed rarely
//! ([`PhiCache`]). With `c = 0` (the `paper` preset) `eps` is `eps_floor` at every step, and the
//! observer is exactly the fixed-gain one.
//!
//! Unequal communication steps (`h` differs from the previous step's) skip the update: the
//! second difference above assumes equal steps. The equality is exact, which is safe because
//! the layer hands the model its own grid (`fmi_cs::clock`): a master's step that differs from
//! the previous one only by clock round-off arrives here as exactly the previous `h`.

use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};

use crate::hgo;

/// Residuals averaged before the estimate sets `eps` on its own.
pub const WARMUP: u32 = 20;

/// Lower bound on `eps` during the warm-up [s] (with `c > 0`).
pub const EPS_WARMUP: f64 = 0.02;

/// Relative change of the target `eps` that is applied (smaller ones are ignored).
pub const HYSTERESIS: f64 = 0.05;

/// Noise estimate and `eps` of one channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NoiseEps {
    /// The last two samples `y_{k-1}, y_{k-2}`.
    y1: f64,
    y2: f64,
    /// Communication step of the last sample.
    h1: f64,
    /// Mean model term over the last step (`w_{k-1}`).
    w1: f64,
    /// Sum and count of the model term over the current step.
    w_sum: f64,
    w_n: u32,
    /// Samples since the start sample (saturating).
    samples: u32,
    /// Residuals averaged.
    residuals: u32,
    /// Noise variance estimate `sigma_hat^2`.
    pub var: f64,
    /// The `eps` in use.
    pub eps: f64,
}

impl NoiseEps {
    /// Start on the first sample `y0` with `eps = eps_floor` (and at least [`EPS_WARMUP`] when
    /// the adaptation is on, `c > 0`).
    pub fn start(y0: f64, c: f64, eps_floor: f64) -> Self {
        NoiseEps {
            y1: y0,
            y2: y0,
            eps: if c > 0.0 {
                eps_floor.max(EPS_WARMUP)
            } else {
                eps_floor
            },
            ..Self::default()
        }
    }

    /// Add the model term `w` of one internal step of the current communication step.
    #[inline]
    pub fn accumulate(&mut self, w: f64) {
        self.w_sum += w;
        self.w_n += 1;
    }

    /// The sample `y` at the end of a communication step of length `h`: update the noise
    /// estimate (filter time constant `tau`) and `eps` (gain `c`, floor `eps_floor`).
    pub fn sample(&mut self, y: f64, h: f64, tau: f64, c: f64, eps_floor: f64) {
        let w = if self.w_n > 0 {
            self.w_sum / self.w_n as f64
        } else {
            0.0
        };
        self.w_sum = 0.0;
        self.w_n = 0;
        if self.samples >= 1 && h == self.h1 {
            // e_k = y_k - 2 y_{k-1} + y_{k-2} - h^2 (w_k + w_{k-1})/2   (module docs)
            let e = y - 2.0 * self.y1 + self.y2 - h * h * 0.5 * (w + self.w1);
            self.residuals = self.residuals.saturating_add(1);
            // var_k = var_{k-1} + alpha (e^2/6 - var_{k-1}), alpha = max(h/tau, 1/k)
            let alpha = (h / tau).max(1.0 / self.residuals as f64).min(1.0);
            self.var += alpha * (e * e / 6.0 - self.var);
        }
        self.samples = self.samples.saturating_add(1);
        self.y2 = self.y1;
        self.y1 = y;
        self.h1 = h;
        self.w1 = w;
        // eps = max(eps_floor, c sqrt(sigma_hat)), at least EPS_WARMUP while warming up
        let mut target = if c > 0.0 {
            (c * self.var.sqrt().sqrt()).max(eps_floor)
        } else {
            eps_floor
        };
        if c > 0.0 && self.residuals < WARMUP {
            target = target.max(EPS_WARMUP);
        }
        if (target - self.eps).abs() > HYSTERESIS * self.eps {
            self.eps = target;
        }
    }

    /// The noise standard deviation estimate `sigma_hat`.
    #[inline]
    pub fn sigma(&self) -> f64 {
        self.var.sqrt()
    }
}

/// `hgo::transition` of every channel for the `(hs, eps)` it was computed for: recomputed
/// only when a channel's key changes (a cache: not part of the FMU state).
#[derive(Clone, Copy, Debug)]
pub struct PhiCache {
    key: [(f64, f64); 6],
    phi: [Matrix2<f64>; 6],
}

impl Default for PhiCache {
    fn default() -> Self {
        PhiCache {
            key: [(f64::NAN, f64::NAN); 6],
            phi: [Matrix2::zeros(); 6],
        }
    }
}

impl PhiCache {
    /// `exp(A hs)` of channel `i` for `beta1, beta2, eps`.
    #[inline]
    pub fn get(&mut self, i: usize, beta1: f64, beta2: f64, eps: f64, hs: f64) -> Matrix2<f64> {
        self.update(i, beta1, beta2, eps, hs);
        self.phi[i]
    }

    /// Bring channel `i`'s `exp(A hs)` to `beta1, beta2, eps` ([`PhiCache::phi`] reads it).
    #[inline]
    pub fn update(&mut self, i: usize, beta1: f64, beta2: f64, eps: f64, hs: f64) {
        if self.key[i] != (hs, eps) {
            self.phi[i] = hgo::transition(beta1, beta2, eps, hs);
            self.key[i] = (hs, eps);
        }
    }

    /// Every channel's `exp(A hs)` as last updated.
    #[inline]
    pub fn phi(&self) -> &[Matrix2<f64>; 6] {
        &self.phi
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions in the test's own noise and path
mod tests {
    use super::*;

    /// A small deterministic generator of standard normal numbers (xorshift + Box-Muller), so
    /// the test needs no random crate.
    struct Normal(u64);
    impl Normal {
        fn uniform(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn next(&mut self) -> f64 {
            let (u1, u2) = (self.uniform(), self.uniform());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        }
    }

    /// Known white noise on a smooth path: the estimate recovers sigma. The residuals are an
    /// MA(2) process, so the running mean over N samples has a relative standard error of
    /// sqrt(2 (1 + 2 (16 + 1)/36) / N) ~ 2/sqrt(N): 6 % at N = 1000 (tau = 1 s at 1 ms);
    /// sigma = sqrt(var) halves that: the bound 10 % is > 3 standard errors.
    #[test]
    fn recovers_a_known_sigma_on_white_noise() {
        for &(sigma, h) in &[(1e-3, 1e-3), (2e-2, 1e-3), (5e-3, 1e-2), (1e-2, 5e-2)] {
            let mut rng = Normal(0x9E37_79B9_7F4A_7C15);
            let path = |t: f64| 3.0 - 3.0 * (t / 15.0).cos() + 0.5 * t * t; // a'' known
            let acc = |t: f64| 3.0 / 225.0 * (t / 15.0).cos() + 1.0;
            let mut o = NoiseEps::start(path(0.0) + sigma * rng.next(), 0.3, 1e-5);
            let tau = 1000.0 * h;
            let mut worst: f64 = 0.0;
            for k in 1..=20_000 {
                let t = k as f64 * h;
                o.accumulate(acc(t - 0.5 * h));
                o.sample(path(t) + sigma * rng.next(), h, tau, 0.3, 1e-5);
                if k >= 5000 {
                    worst = worst.max((o.sigma() / sigma - 1.0).abs());
                }
            }
            assert!(
                worst < 0.1,
                "sigma {sigma}, h {h}: worst relative error {worst}"
            );
            // eps = c sqrt(sigma) up to the estimate's error and the hysteresis
            let want = 0.3 * sigma.sqrt();
            assert!((o.eps / want - 1.0).abs() < 0.1, "eps {} vs {want}", o.eps);
        }
    }

    /// Noise-free samples of a path whose acceleration the model term predicts: the estimate
    /// stays at rounding level and eps returns to the floor after the warm-up.
    #[test]
    fn noise_free_keeps_the_floor() {
        let h = 1e-3;
        let mut o = NoiseEps::start(0.0, 0.3, 1e-5);
        assert_eq!(o.eps, EPS_WARMUP);
        for k in 1..=5000 {
            let t = k as f64 * h;
            o.accumulate(2.0);
            o.sample(t * t, h, 2.0, 0.3, 1e-5);
        }
        assert!(o.sigma() < 1e-12, "sigma_hat = {}", o.sigma());
        assert!(o.eps < 1e-4, "eps = {}", o.eps);
    }

    /// c = 0: eps is the floor at every step, whatever the samples.
    #[test]
    fn zero_gain_is_the_fixed_observer() {
        let mut o = NoiseEps::start(0.0, 0.0, 1e-5);
        let mut rng = Normal(7);
        for _ in 0..1000 {
            o.sample(rng.next(), 1e-3, 2.0, 0.0, 1e-5);
            assert_eq!(o.eps, 1e-5);
        }
    }
}
