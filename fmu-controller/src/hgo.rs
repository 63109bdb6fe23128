//! High-gain observer of one channel (docs/model.md "Controller" step 7, paper eq. `eq:HGO_roll`),
//! measured `y = a`:
//!
//! ```text
//! a_hat' = r_hat + (beta1/eps) (y - a_hat)
//! r_hat' = w + (beta2/eps^2) (y - a_hat),      w = f(x_hat) + g u  [+ d_hat, optional]
//! ```
//!
//! # Exact discretization with a first-order hold on the measurement
//!
//! Over a step of length `h` the model term `w` is held (evaluated at the start of the step)
//! and the measurement moves linearly from `y0` to `y1`, `y(s) = y0 + v s`, `v = (y1 - y0)/h`.
//! In the coordinates `Z = (a_hat - y, r_hat)` the observer is linear with a constant forcing:
//!
//! ```text
//! Z' = A Z + c,    A = [ -beta1/eps   1 ]     c = [ -v ]
//!                      [ -beta2/eps^2 0 ],        [  w ]
//! ```
//!
//! Its equilibrium `Z* = -A^-1 c = (w eps^2/beta2, v + beta1 eps w / beta2)` is written out so
//! that no ill-conditioned inverse is formed, and the exact step is
//! `Z(h) = Z* + exp(A h) (Z(0) - Z*)`. `A` is Hurwitz for `beta1, beta2, eps > 0`, so the
//! spectral radius of `exp(A h)` is `exp(-beta1 h / (2 eps)) < 1` (complex pair) or
//! `exp((-beta1 + sqrt(beta1^2 - 4 beta2)) h / (2 eps)) < 1` (real pair): stable for every
//! `eps > 0` and step `h`. For `eps -> 0` the step returns `a_hat -> y1`, `r_hat -> v`: the
//! rate estimate is the slope of the interpolated measurement. Holding the sample constant
//! instead (`y0 = y1`) makes `v = 0` and the rate estimate collapses to `beta1 eps w / beta2`
//! within microseconds; that is why the measurement is interpolated.
//!
//! The 2x2 exponential uses `exp(M) = exp(mu) (cosh(delta) I + sinh(delta)/delta (M - mu I))`
//! with `mu = tr(M)/2`, `delta^2 = mu^2 - det(M)` (`cos`/`sin` for `delta^2 < 0`), each product
//! `exp(mu) cosh(delta)` formed as `(exp(mu + delta) + exp(mu - delta))/2` so nothing
//! overflows when `h / eps` is large.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

/// State of one high-gain observer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Hgo {
    /// Position-like estimate (`x_hat_1`, `x_hat_7`, ...).
    pub a_hat: f64,
    /// Rate-like estimate (`x_hat_2`, `x_hat_8`, ...).
    pub r_hat: f64,
}

/// `exp(A h)` of the observer matrix `A = [[-beta1/eps, 1], [-beta2/eps^2, 0]]`.
pub fn transition(beta1: f64, beta2: f64, eps: f64, h: f64) -> Matrix2<f64> {
    let m = Matrix2::new(-beta1 * h / eps, h, -beta2 * h / (eps * eps), 0.0);
    expm2(&m)
}

/// The exponential of a real 2x2 matrix whose eigenvalues have non-positive real parts
/// (closed form, see the module docs).
pub fn expm2(m: &Matrix2<f64>) -> Matrix2<f64> {
    let mu = 0.5 * (m[(0, 0)] + m[(1, 1)]);
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let d2 = mu * mu - det;
    // (c0, c1) = exp(mu) * (cosh delta, sinh(delta)/delta), or cos/sin for delta^2 < 0
    let (c0, c1) = if d2 > 0.0 {
        let delta = d2.sqrt();
        if delta < 1e-4 {
            let e = mu.exp();
            (e * (1.0 + 0.5 * d2), e * (1.0 + d2 / 6.0))
        } else {
            let ep = (mu + delta).exp();
            let em = (mu - delta).exp();
            (0.5 * (ep + em), 0.5 * (ep - em) / delta)
        }
    } else {
        let om = (-d2).sqrt();
        let e = mu.exp();
        let sinc = if om < 1e-4 {
            1.0 - om * om / 6.0
        } else {
            om.sin() / om
        };
        (e * om.cos(), e * sinc)
    };
    Matrix2::identity() * c0 + (m - Matrix2::identity() * mu) * c1
}

impl Hgo {
    /// An observer starting at the measurement with a given rate.
    pub fn start(y0: f64, r0: f64) -> Self {
        Hgo {
            a_hat: y0,
            r_hat: r0,
        }
    }

    /// One exact step of length `h` with the measurement moving linearly from `y0` to `y1`,
    /// the model term `w = f(x_hat) + g u` held, and `phi = transition(beta1, beta2, eps, h)`.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        phi: &Matrix2<f64>,
        beta1: f64,
        beta2: f64,
        eps: f64,
        h: f64,
        y0: f64,
        y1: f64,
        w: f64,
    ) {
        let v = (y1 - y0) / h;
        // Z = (a_hat - y, r_hat), Z* = -A^-1 c (module docs)
        let z0 = Vector2::new(self.a_hat - y0, self.r_hat);
        let zs = Vector2::new(w * eps * eps / beta2, v + beta1 * eps * w / beta2);
        let z1 = zs + phi * (z0 - zs);
        self.a_hat = y1 + z1[0];
        self.r_hat = z1[1];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_exponential_matches_pade() {
        for &(b1, b2, eps, h) in &[
            (1.0, 2.0, 0.1, 1e-3),
            (1.0, 2.0, 1e-3, 1e-3),
            (3.0, 1.0, 0.01, 1e-3), // real pair
            (2.0, 1.0, 0.01, 1e-3), // repeated
            (1.0, 2.0, 1.0, 0.5),
        ] {
            let a = transition(b1, b2, eps, h);
            let m = Matrix2::new(-b1 * h / eps, h, -b2 * h / (eps * eps), 0.0);
            let b = m.exp();
            let scale = b.abs().max().max(1e-300);
            assert!(
                (a - b).abs().max() <= 1e-9 * scale + 1e-14,
                "{b1} {b2} {eps} {h}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn transition_is_finite_and_contracting_for_tiny_eps() {
        for &eps in &[1e-3, 1e-5, 1e-8, 1e-12] {
            let phi = transition(1.0, 2.0, eps, 1e-3);
            assert!(phi.iter().all(|x| x.is_finite()), "eps={eps}: {phi}");
            let e = phi.complex_eigenvalues();
            assert!(e.iter().all(|z| z.norm() < 1.0), "eps={eps}");
        }
    }

    /// Exact model (`a'' = -a` with `w = -a` from the estimate): with eps = 1e-5 at the default
    /// internal step of 1 ms the observer stays bounded and tracks the true state. The rate
    /// error is the slope error of the interpolated samples, about h/2 |a''| <= 5e-4.
    #[test]
    fn bounded_and_converging_with_eps_1e_5() {
        let (b1, b2, eps, h) = (1.0, 2.0, 1e-5, 1e-3);
        let phi = transition(b1, b2, eps, h);
        let mut o = Hgo::start(0.3, 0.0); // wrong start: a = sin t, a(0) = 0, r(0) = 1
        let mut max_a: f64 = 0.0;
        let mut max_r: f64 = 0.0;
        let mut max_abs: f64 = 0.0;
        for k in 0..20_000 {
            let t0 = k as f64 * h;
            let t1 = t0 + h;
            let w = -o.a_hat;
            o.step(&phi, b1, b2, eps, h, t0.sin(), t1.sin(), w);
            max_abs = max_abs.max(o.a_hat.abs()).max(o.r_hat.abs());
            if t1 > 0.01 {
                max_a = max_a.max((o.a_hat - t1.sin()).abs());
                max_r = max_r.max((o.r_hat - t1.cos()).abs());
            }
        }
        assert!(max_abs < 2.0, "unbounded: {max_abs}");
        assert!(max_a < 1e-9, "position error {max_a}");
        assert!(max_r < 6e-4, "rate error {max_r}");
    }

    /// With the sample held constant over the step the rate estimate collapses (the reason
    /// for the first-order hold).
    #[test]
    fn holding_the_sample_collapses_the_rate_estimate() {
        let (b1, b2, eps, h) = (1.0, 2.0, 1e-5, 1e-3);
        let phi = transition(b1, b2, eps, h);
        let mut o = Hgo::start(0.0, 1.0);
        for k in 0..1000 {
            let t1 = (k + 1) as f64 * h;
            o.step(&phi, b1, b2, eps, h, t1.sin(), t1.sin(), -o.a_hat);
        }
        assert!((o.r_hat - 1.0f64.cos()).abs() > 0.5, "r_hat = {}", o.r_hat);
    }

    /// A slow observer (eps = 0.05) against a fine RK4 integration of the continuous observer
    /// driven by the same piecewise-linear measurement.
    #[test]
    fn matches_fine_integration_for_moderate_eps() {
        let (b1, b2, eps, h) = (1.0, 2.0, 0.05, 0.02);
        let phi = transition(b1, b2, eps, h);
        let mut o = Hgo::start(0.0, 0.0);
        let (mut a, mut r) = (0.0f64, 0.0f64);
        let w = 0.4;
        for k in 0..100 {
            let t0 = k as f64 * h;
            let (y0, y1) = ((2.0 * t0).sin(), (2.0 * (t0 + h)).sin());
            o.step(&phi, b1, b2, eps, h, y0, y1, w);
            let n = 2000;
            let dt = h / n as f64;
            let y = |s: f64| y0 + (y1 - y0) * s / h;
            let f = |a: f64, r: f64, s: f64| {
                (r + b1 / eps * (y(s) - a), w + b2 / (eps * eps) * (y(s) - a))
            };
            for i in 0..n {
                let s = i as f64 * dt;
                let k1 = f(a, r, s);
                let k2 = f(a + 0.5 * dt * k1.0, r + 0.5 * dt * k1.1, s + 0.5 * dt);
                let k3 = f(a + 0.5 * dt * k2.0, r + 0.5 * dt * k2.1, s + 0.5 * dt);
                let k4 = f(a + dt * k3.0, r + dt * k3.1, s + dt);
                a += dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
                r += dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            }
        }
        assert!(
            (o.a_hat - a).abs() < 1e-9 && (o.r_hat - r).abs() < 1e-8,
            "{o:?} vs {a} {r}"
        );
    }
}
