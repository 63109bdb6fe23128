//! Command filter: Levant's robust exact differentiator (docs/model.md "Controller" step 1, paper
//! eq. `eq_comm_fill_roll` / `eq_comm_fill_pos_x`), discretized by implicit Euler solved in
//! closed form.
//!
//! Continuous time, with `e = z1 - r`:
//!
//! ```text
//! z1' = -m1 |e|^(1/2) sign(e) + z2
//! z2' = -m2 sign(e)
//! ```
//!
//! `z1` is the filtered reference `x^c`, `z2` its rate `x^c'`.
//!
//! # Implicit Euler step, solved in closed form
//!
//! Explicit Euler evaluates `sign(e)` at the start of the step; on the sliding set `e = 0` it
//! flips every step and `z2` chatters with amplitude `h m2`. Implicit Euler evaluates the right
//! side at the end of the step, with `sign` read as the set-valued map (`sign(0) = [-1, 1]`):
//!
//! ```text
//! z1+ = z1 + h ( -m1 |e+|^(1/2) s + z2+ )
//! z2+ = z2 - h m2 s,            s in sign(e+),   e+ = z1+ - r+,   r+ = r(t + h)
//! ```
//!
//! Substituting `z2+` into the first line and subtracting `r+`:
//!
//! ```text
//! e+ + (h m1 |e+|^(1/2) + h^2 m2) s = w,        w := z1 - r+ + h z2
//! ```
//!
//! * If `|w| <= h^2 m2`: `e+ = 0` with `s = w / (h^2 m2)` in `[-1, 1]` solves it. The step lands
//!   on the sliding set: `z1+ = r+`, `z2+ = z2 - h m2 s = z2 - w / h`.
//! * Otherwise `e+ != 0`, and the equation forces `sign(e+) = sign(w) =: s`. With
//!   `q = |e+|^(1/2) >= 0`: `q^2 + h m1 q - (|w| - h^2 m2) = 0`, whose non-negative root is
//!   `q = 2 c / (h m1 + sqrt(h^2 m1^2 + 4 c))`, `c = |w| - h^2 m2 > 0` (the cancellation-free
//!   form of `(-h m1 + sqrt(h^2 m1^2 + 4c)) / 2`). Then `e+ = s q^2`, `z1+ = r+ + e+`,
//!   `z2+ = z2 - h m2 s`.
//!
//! The solution is unique (the left side is strictly increasing in `e+`), so the step never
//! chatters: once on the sliding set it stays there as long as `|r''| h^2 < h^2 m2`, i.e.
//! `m2 > max |r''|`. For `h -> 0` with `e != 0`, `q^2 -> |w| -> |e|` and the step tends to the
//! explicit Euler step.

use serde::{Deserialize, Serialize};

/// State of one command filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Levant {
    /// Filtered reference `x^c` (`z1`).
    pub z1: f64,
    /// Its rate `x^c'` (`z2`).
    pub z2: f64,
}

impl Levant {
    /// A filter resting on `r0`: `z1(0) = r(0)`, `z2(0) = 0` (docs/model.md "Reference": no
    /// take-off overshoot).
    pub fn on_reference(r0: f64) -> Self {
        Levant { z1: r0, z2: 0.0 }
    }

    /// One implicit-Euler step of length `h` to the reference value `r_next = r(t + h)`.
    pub fn step(&mut self, r_next: f64, h: f64, m1: f64, m2: f64) {
        // w = z1 - r+ + h z2 (derivation above)
        let w = self.z1 - r_next + h * self.z2;
        let h2m2 = h * h * m2;
        if w.abs() <= h2m2 {
            // Sliding set: e+ = 0, s = w / (h^2 m2).
            self.z1 = r_next;
            self.z2 -= w / h;
        } else {
            let s = w.signum();
            let c = w.abs() - h2m2;
            let hm1 = h * m1;
            // q = |e+|^(1/2), non-negative root of q^2 + h m1 q - c = 0
            let q = 2.0 * c / (hm1 + (hm1 * hm1 + 4.0 * c).sqrt());
            self.z1 = r_next + s * q * q;
            self.z2 -= h * m2 * s;
        }
    }

    /// One explicit-Euler step (for comparison in tests only).
    pub fn step_explicit(&mut self, r: f64, h: f64, m1: f64, m2: f64) {
        let e = self.z1 - r;
        let s = sign(e);
        let z1 = self.z1 + h * (-m1 * e.abs().sqrt() * s + self.z2);
        self.z2 += -h * m2 * s;
        self.z1 = z1;
    }
}

/// `sign` with `sign(0) = 0`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Run the filter on `r(t) = A sin(w t)` and return (max rate error after settling,
    /// number of sign changes of the rate error after settling).
    fn run_sine(h: f64, m1: f64, m2: f64, amp: f64, om: f64, implicit: bool) -> (f64, usize, f64) {
        let mut f = Levant::on_reference(0.0);
        let n = (20.0 / h).round() as usize;
        let mut max_err: f64 = 0.0;
        let mut max_pos: f64 = 0.0;
        let mut sign_changes = 0;
        let mut last = 0.0f64;
        for k in 0..n {
            let t = k as f64 * h;
            let t1 = t + h;
            if implicit {
                f.step(amp * (om * t1).sin(), h, m1, m2);
            } else {
                f.step_explicit(amp * (om * t).sin(), h, m1, m2);
            }
            if t1 >= 10.0 {
                let err = f.z2 - amp * om * (om * t1).cos();
                max_err = max_err.max(err.abs());
                max_pos = max_pos.max((f.z1 - amp * (om * t1).sin()).abs());
                if err != 0.0 && last != 0.0 && err.signum() != last.signum() {
                    sign_changes += 1;
                }
                if err != 0.0 {
                    last = err;
                }
            }
        }
        (max_err, sign_changes, max_pos)
    }

    #[test]
    fn recovers_sine_rate_without_chattering() {
        // r = sin(t): |r''| <= 1 < m2 = 10, so the filter slides: z1 = r exactly at every
        // step, and z2 = (r(t+h) - r(t)) / h + O(h) (the implicit step on the sliding set
        // makes z2 the backward difference of r), so |z2 - r'| <= h max|r''| / 2 + ... .
        let (h, m1, m2) = (1e-3, 5.0, 10.0);
        let (err, changes, pos) = run_sine(h, m1, m2, 1.0, 1.0, true);
        assert!(err < 1e-3, "rate error {err}");
        assert!(pos < 1e-12, "position error {pos}");
        // The rate error of the backward difference is h/2 r'' = -h/2 sin t: it changes sign
        // only where sin t does (twice per period, ~3 times over the 10 s window).
        assert!(changes <= 4, "{changes} sign changes");

        // Explicit Euler at the same step chatters: its rate error changes sign almost every
        // step.
        let (err_e, changes_e, _) = run_sine(h, m1, m2, 1.0, 1.0, false);
        assert!(changes_e > 1000, "explicit: {changes_e} sign changes");
        assert!(err_e > h * m2 * 0.5, "explicit error {err_e}");
    }

    #[test]
    fn recovers_rate_of_fast_sine_at_coarse_step() {
        // r = 0.5 sin(2 t): |r''| <= 2 < m2 = 10 at a 10 ms step.
        let (err, changes, _) = run_sine(1e-2, 5.0, 10.0, 0.5, 2.0, true);
        assert!(err < 2e-2, "rate error {err}");
        assert!(changes <= 10, "{changes} sign changes");
    }

    #[test]
    fn converges_to_explicit_euler_for_tiny_steps() {
        // Away from the sliding set, one step from the same state: the difference between
        // the implicit and explicit step is O(h^2) (relative to the O(h) increment).
        for &h in &[1e-4, 1e-6, 1e-8] {
            let mut a = Levant { z1: 1.0, z2: 0.3 };
            let mut b = a;
            a.step(0.0, h, 1.5, 1.0);
            b.step_explicit(0.0, h, 1.5, 1.0);
            let inc = (b.z1 - 1.0).abs();
            assert!((a.z1 - b.z1).abs() <= 10.0 * h * h + 1e-15, "h={h}");
            assert!((a.z2 - b.z2).abs() <= 1e-15, "h={h}");
            assert!(inc > 0.5 * h);
        }
    }

    #[test]
    fn finite_time_convergence_from_an_offset() {
        // From z1 = 1 to r = 0: Levant's differentiator converges in finite time.
        let mut f = Levant { z1: 1.0, z2: 0.0 };
        let h = 1e-3;
        for _ in 0..10_000 {
            f.step(0.0, h, 1.5, 1.0);
        }
        assert_eq!(f.z1, 0.0);
        assert!(f.z2.abs() < 1e-12);
    }

    #[test]
    fn closed_form_step_solves_the_implicit_equations() {
        let (h, m1, m2) = (1e-2, 1.5, 1.0);
        for &(z1, z2, r) in &[
            (1.0, 0.0, 0.0),
            (-0.3, 2.0, 0.1),
            (0.0, 0.0, 1e-6),
            (5.0, -3.0, 4.9),
        ] {
            let mut f = Levant { z1, z2 };
            f.step(r, h, m1, m2);
            let e = f.z1 - r;
            if e != 0.0 {
                let s = e.signum();
                let r1 = f.z1 - (z1 + h * (-m1 * e.abs().sqrt() * s + f.z2));
                let r2 = f.z2 - (z2 - h * m2 * s);
                assert!(r1.abs() < 1e-12 && r2.abs() < 1e-12, "{r1} {r2}");
            } else {
                let s = (z2 - f.z2) / (h * m2);
                assert!(s.abs() <= 1.0 + 1e-12);
                assert!((f.z1 - (z1 + h * f.z2)).abs() < 1e-12);
            }
        }
    }
}
