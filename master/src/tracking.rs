//! Tracking metrics of a run: position errors against the controller's `ref_x ref_y ref_z` over
//! a window (RMSE, max |error|), as the fmpy master's metrics.

use crate::{Run, Scenario};

/// Position tracking against the controller's `ref_x ref_y ref_z`.
#[derive(Clone, Copy, Debug, Default)]
pub struct Tracking {
    /// Rows in the window.
    pub rows: usize,
    /// RMSE of x, y, z (NaN with no rows).
    pub rmse: [f64; 3],
    /// RMS of the 3-D position error.
    pub rmse_pos: f64,
    /// Max |error| of x, y, z.
    pub max_abs: [f64; 3],
}

impl Run {
    /// Tracking errors over the rows with `time >= t_from`.
    pub fn tracking(&self, t_from: f64) -> Tracking {
        let cols = ["x", "y", "z"].map(|a| {
            (
                self.column_index(&format!("plant.{a}")),
                self.column_index(&format!("controller.ref_{a}")),
            )
        });
        let mut sq = [0.0f64; 3];
        let mut max_abs = [0.0f64; 3];
        let mut rows = 0usize;
        for i in 0..self.nrows() {
            let r = self.row(i);
            if r[0] < t_from - 1e-9 {
                continue;
            }
            rows += 1;
            for (a, &(p, q)) in cols.iter().enumerate() {
                let e = match (p, q) {
                    (Some(p), Some(q)) => r[p] - r[q],
                    _ => f64::NAN,
                };
                sq[a] += e * e;
                max_abs[a] = if e.is_nan() {
                    f64::NAN
                } else {
                    max_abs[a].max(e.abs())
                };
            }
        }
        if rows == 0 {
            return Tracking {
                rows,
                rmse: [f64::NAN; 3],
                rmse_pos: f64::NAN,
                max_abs: [f64::NAN; 3],
            };
        }
        let n = rows as f64;
        Tracking {
            rows,
            rmse: sq.map(|s| (s / n).sqrt()),
            rmse_pos: ((sq[0] + sq[1] + sq[2]) / n).sqrt(),
            max_abs,
        }
    }
}

/// Settling time left out of the tracking figures of summary.json.
pub const TRACKING_FROM: f64 = 10.0;

/// Start of the tracking window: `start_time + 10 s`, or the whole flight when it is shorter
/// (as the fmpy master's metrics).
pub fn tracking_from(sc: &Scenario) -> f64 {
    if sc.duration > TRACKING_FROM {
        sc.start_time + TRACKING_FROM
    } else {
        sc.start_time
    }
}
