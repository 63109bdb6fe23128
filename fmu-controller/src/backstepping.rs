//! Command-filtered backstepping law of one channel (docs/model.md "Controller" steps 2, 4, 5).
//!
//! ```text
//! xi1 = a_hat - z1                       (step 2; paper xi_1 = x_1 - x_1^c)
//! nu  = -p xi1 + z2                      (step 2; paper nu_1 = -p_1 xi_1 + x_2^c)
//! xi2 = r_hat - s                        (step 4; the paper's x_2 - s - x_2^c counts x_2^c twice)
//! u   = ( -f - d_hat + (nu - s)/tau - k xi2 - xi1 ) / g     (step 5; paper prints (nu - s - 1)/tau)
//! ```
//!
//! giving `xi1' = -p xi1 + xi2 + (s - nu)` and `xi2' = -k xi2 - xi1 + (d - d_hat)`.

/// Tracking error `xi1 = a_hat - z1` (docs/model.md step 2).
#[inline]
pub fn xi1(a_hat: f64, z1: f64) -> f64 {
    a_hat - z1
}

/// Virtual control `nu = -p xi1 + z2` (docs/model.md step 2).
#[inline]
pub fn nu(p: f64, xi1: f64, z2: f64) -> f64 {
    -p * xi1 + z2
}

/// Second error `xi2 = r_hat - s` (docs/model.md step 4).
#[inline]
pub fn xi2(r_hat: f64, s: f64) -> f64 {
    r_hat - s
}

/// The inputs of the control law of one channel at one instant.
#[derive(Clone, Copy, Debug)]
pub struct LawInputs {
    pub xi1: f64,
    pub xi2: f64,
    /// `(nu - s) / tau`, the dynamic-surface filter's rate.
    pub s_dot: f64,
    /// Nominal drift `f(x_hat)`.
    pub f: f64,
    /// Input gain `g` (non-zero).
    pub g: f64,
    /// Disturbance estimate used (0 with the DO switched off).
    pub d_hat: f64,
    pub k: f64,
}

/// Control law `u = (1/g)(-f - d_hat + (nu - s)/tau - k xi2 - xi1)` (docs/model.md step 5).
#[inline]
pub fn control(i: &LawInputs) -> f64 {
    (-i.f - i.d_hat + i.s_dot - i.k * i.xi2 - i.xi1) / i.g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsc::Dsc;
    use crate::levant::Levant;

    /// State-feedback loop on a double integrator a'' = g u + d with the law above and the
    /// exact disturbance: the error dynamics are the linear ones of docs/model.md, so a constant
    /// reference is reached with no steady error.
    #[test]
    fn law_regulates_a_double_integrator() {
        let (p, k, tau, g, d) = (2.0, 2.0, 0.1, 3.0, 0.7);
        let (mut a, mut r) = (0.0f64, 0.0f64);
        let h = 1e-4;
        let mut cf = Levant::on_reference(1.0);
        let x1 = xi1(a, cf.z1);
        let mut s = Dsc::start(nu(p, x1, cf.z2));
        for _ in 0..200_000 {
            let x1 = xi1(a, cf.z1);
            let n = nu(p, x1, cf.z2);
            let u = control(&LawInputs {
                xi1: x1,
                xi2: xi2(r, s.s),
                s_dot: s.rate(n, tau),
                f: 0.0,
                g,
                d_hat: d,
                k,
            });
            // plant (semi-implicit Euler)
            r += h * (g * u + d);
            a += h * r;
            s.step(n, h, tau);
            cf.step(1.0, h, 1.5, 1.0);
        }
        assert!((a - 1.0).abs() < 1e-6, "a = {a}");
        assert!(r.abs() < 1e-6, "r = {r}");
    }
}
