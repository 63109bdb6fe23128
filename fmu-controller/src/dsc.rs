//! First-order dynamic-surface filter (docs/model.md "Controller" step 3, paper
//! `tau s' + s = nu`, `s(0) = nu(0)`), updated exactly under a zero-order hold of `nu`.
//!
//! With `nu` held over a step of length `h`, `tau s' = nu - s` has the exact solution
//! `s(t + h) = nu + (s(t) - nu) exp(-h / tau)`: unconditionally stable, and exact for a
//! piecewise-constant input at any step.

use serde::{Deserialize, Serialize};

/// State `s` (the paper's `varsigma`) of one dynamic-surface filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Dsc {
    pub s: f64,
}

impl Dsc {
    /// `s(0) = nu(0)` (paper).
    pub fn start(nu0: f64) -> Self {
        Dsc { s: nu0 }
    }

    /// One exact ZOH step: `s <- nu + (s - nu) exp(-h / tau)`.
    pub fn step(&mut self, nu: f64, h: f64, tau: f64) {
        self.step_decayed(nu, Self::decay(h, tau));
    }

    /// The step's decay `exp(-h / tau)` (the same for every step of length `h`).
    #[inline]
    pub fn decay(h: f64, tau: f64) -> f64 {
        libm::exp(-h / tau)
    }

    /// [`Self::step`] with its decay `e = Dsc::decay(h, tau)` given.
    #[inline]
    pub fn step_decayed(&mut self, nu: f64, e: f64) {
        // docs/model.md step 3, exact solution of tau s' = nu - s with nu held
        self.s = nu + (self.s - nu) * e;
    }

    /// The filter's rate `s' = (nu - s) / tau` (the term of the control law, docs/model.md step 5).
    pub fn rate(&self, nu: f64, tau: f64) -> f64 {
        (nu - self.s) / tau
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions as independent references
mod tests {
    use super::*;

    #[test]
    fn step_response_is_exact_at_any_step() {
        let tau = 0.1;
        for &h in &[1e-4f64, 1e-3, 0.05, 1.0] {
            let mut f = Dsc::start(0.0);
            let n = (0.3 / h).round() as usize;
            for _ in 0..n {
                f.step(2.0, h, tau);
            }
            let t = n as f64 * h;
            let exact = 2.0 * (1.0 - (-t / tau).exp());
            assert!((f.s - exact).abs() < 1e-12, "h={h}: {} vs {exact}", f.s);
        }
    }

    #[test]
    fn starts_on_nu_and_stays_there() {
        let mut f = Dsc::start(1.5);
        f.step(1.5, 1e-3, 0.1);
        assert_eq!(f.s, 1.5);
        assert_eq!(f.rate(1.5, 0.1), 0.0);
    }
}
