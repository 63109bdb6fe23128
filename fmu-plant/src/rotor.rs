//! The rotors as actuators (docs/model.md "Rotor dynamics"): the first-order lag of the
//! applied speeds, and the rate-limited warning about commands beyond `[0, omega_max]`.

use fmi_cs::Log;
use serde::{Deserialize, Serialize};

/// Simulated time between two clamp warnings [s] (the first clamp warns at once).
pub const CLAMP_WARN_INTERVAL: f64 = 1.0;

/// The exact solution of `tau w' = w_cmd - w` with `w_cmd` held, after `decay = exp(-dt/tau)`:
/// `w(t + dt) = w_cmd + (w(t) - w_cmd) exp(-dt/tau)` (docs/model.md "Rotor dynamics").
#[inline]
pub fn lag(w: &[f64; 4], w_cmd: &[f64; 4], decay: f64) -> [f64; 4] {
    let mut out = *w_cmd;
    for (o, wi) in out.iter_mut().zip(w) {
        // docs/model.md, Rotor dynamics: w(t + dt) = w_cmd + (w(t) - w_cmd) exp(-dt/tau)
        *o += (wi - *o) * decay;
    }
    out
}

/// `exp(-dt/tau)` with the portable `libm::exp` (the same bits on every platform).
#[inline]
pub fn decay(dt: f64, tau: f64) -> f64 {
    libm::exp(-dt / tau)
}

/// Whether a command lies outside what the plant applies, `[0, omega_max]`.
#[inline]
pub fn clamped(w_cmd: &[f64; 4], omega_max: f64) -> bool {
    w_cmd.iter().any(|&w| w < 0.0 || w > omega_max)
}

/// Rate limiting of the clamp warning, as the controller's `SaturationWarner`: the first
/// clamped step warns, then at most one warning per [`CLAMP_WARN_INTERVAL`] of simulated
/// time, with the count of clamped steps since the last warning. Part of the FMU state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClampWarner {
    /// Time of the last warning (`None` before the first).
    pub last: Option<f64>,
    /// Clamped steps since the last warning (this one included when it warns).
    pub pending: u64,
    /// Clamped steps in total.
    pub total: u64,
}

impl ClampWarner {
    /// Record the step from `t` with the held command `w_cmd`; warn when due.
    #[inline]
    pub fn record(&mut self, t: f64, w_cmd: &[f64; 4], omega_max: f64, log: &mut Log) {
        if clamped(w_cmd, omega_max) {
            self.record_clamped(t, w_cmd, omega_max, log);
        }
    }

    /// [`Self::record`] of a clamped command (out of line: most steps clamp nothing).
    #[cold]
    #[inline(never)]
    fn record_clamped(&mut self, t: f64, w_cmd: &[f64; 4], omega_max: f64, log: &mut Log) {
        self.pending += 1;
        self.total += 1;
        let due = match self.last {
            None => true,
            Some(t0) => t - t0 >= CLAMP_WARN_INTERVAL,
        };
        if due {
            log.warning(format_args!(
                "t = {t:.6} s: rotor speed command omega1..4 = [{}, {}, {}, {}] rad/s outside \
                 [0, omega_max = {omega_max}] rad/s, clamped; {} clamped step(s) since the last \
                 warning ({} in total)",
                w_cmd[0], w_cmd[1], w_cmd[2], w_cmd[3], self.pending, self.total
            ));
            self.last = Some(t);
            self.pending = 0;
        }
    }
}

#[cfg(test)]
#[allow(clippy::disallowed_methods)] // std's exp as an independent reference
mod tests {
    use super::*;

    #[test]
    fn lag_is_the_exponential_solution() {
        let (tau, dt) = (0.05, 1e-3);
        let w0 = [0.0, 100.0, 800.0, 1500.0];
        let wc = [700.0; 4];
        let mut w = w0;
        let d = decay(dt, tau);
        for k in 1..=200 {
            w = lag(&w, &wc, d);
            let e = (-(k as f64) * dt / tau).exp();
            for i in 0..4 {
                let want = wc[i] * (1.0 - e) + w0[i] * e;
                assert!((w[i] - want).abs() < 1e-12 * 1500.0, "{k} {i}");
            }
        }
    }

    #[test]
    fn warner_rate_limits() {
        let mut log = Log::capture(&[]);
        let mut warn = ClampWarner::default();
        for k in 0..3000 {
            warn.record(k as f64 * 1e-3, &[2000.0, 0.0, 0.0, 0.0], 1500.0, &mut log);
            warn.record(k as f64 * 1e-3, &[10.0, 0.0, 0.0, 0.0], 1500.0, &mut log);
        }
        assert_eq!(log.captured().len(), 3);
        assert_eq!(warn.total, 3000);
        assert!(log.captured()[1].2.contains("1000 clamped step(s)"));
    }
}
