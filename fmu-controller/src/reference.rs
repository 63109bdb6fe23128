//! The reference trajectory (docs/model.md "Reference", paper section 4.1).
//!
//! ```text
//! x_r = 3 - 3 cos(t/15),   y_r = 2 + 3 sin(t/15),   z_r = 1 + t/10,   psi_r = psi_helix
//! ```
//!
//! (the author's code uses `z_r = 2 + t/10` and `psi = pi/6`; the paper's values are the
//! default). `external` reads the inputs `x_ref y_ref z_ref psi_ref` (interpolated linearly
//! between communication points like the measurements); `hover` holds
//! `(hover_x, hover_y, hover_z, psi_helix)`.

use serde::{Deserialize, Serialize};

/// Which reference the controller follows (`reference` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReferenceKind {
    PaperHelix = 1,
    External = 2,
    Hover = 3,
}

impl ReferenceKind {
    /// From the Enumeration value.
    pub fn from_i32(v: i32) -> Option<Self> {
        match v {
            1 => Some(ReferenceKind::PaperHelix),
            2 => Some(ReferenceKind::External),
            3 => Some(ReferenceKind::Hover),
            _ => None,
        }
    }
}

/// The paper's helix at time `t`: `[x_r, y_r, z_r, psi_r]`.
pub fn paper_helix(t: f64, psi: f64) -> [f64; 4] {
    // paper section 4.1, r(t)
    [
        3.0 - 3.0 * (t / 15.0).cos(),
        2.0 + 3.0 * (t / 15.0).sin(),
        1.0 + t / 10.0,
        psi,
    ]
}

/// The helix's velocity at time `t` (for tests).
pub fn paper_helix_rate(t: f64) -> [f64; 3] {
    [0.2 * (t / 15.0).sin(), 0.2 * (t / 15.0).cos(), 0.1]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn helix_matches_the_paper() {
        assert_eq!(paper_helix(0.0, 0.0), [0.0, 2.0, 1.0, 0.0]);
        let t = 15.0 * std::f64::consts::FRAC_PI_2;
        let r = paper_helix(t, 0.5);
        assert!((r[0] - 3.0).abs() < 1e-12 && (r[1] - 5.0).abs() < 1e-12);
        assert!((r[2] - (1.0 + t / 10.0)).abs() < 1e-12 && r[3] == 0.5);
        let h = 1e-6;
        let (a, b) = (paper_helix(10.0 + h, 0.0), paper_helix(10.0 - h, 0.0));
        let v = paper_helix_rate(10.0);
        for i in 0..3 {
            assert!(((a[i] - b[i]) / (2.0 * h) - v[i]).abs() < 1e-8);
        }
    }
}
