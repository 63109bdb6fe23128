//! Co-Simulation built from a model's Model Exchange side: the fixed-step RK4 the layer runs
//! over [`Model::derivatives`], with the events of [`Model::event_update`] (time events split
//! the step, a state event ends the substep in which an indicator changes sign) and the
//! validity checks of [`Model::completed_integrator_step`]. A continuous model that declares
//! `model_exchange` gets its [`Model::do_step`] from here by calling [`rk4_step`] (the plant
//! keeps its own step: its rotor lag is integrated exactly at the RK4 stage times, bit for bit
//! the published flights, docs/model.md "Integration").
//!
//! The rules, the plant's Co-Simulation rules written once for any continuous model:
//!
//! - the step `[t, t + h]` is split at every time event inside it (the model's
//!   `next_event_time`, within [`TIME_EVENT_RTOL`] of the step's end counted as the end);
//! - each segment into `n = ceil(length / max_step)` equal substeps (an exact multiple that
//!   rounding puts a hair above an integer gets no extra step);
//! - the inputs are held over the step (zero-order hold), RK4 stages at `t`, `t + dt/2`,
//!   `t + dt`;
//! - after each substep the event indicators are compared with the substep's start: a sign
//!   change is a state event at the substep's end (located to the substep), handled by an event
//!   update there; so is a time event at a segment's end;
//! - the events due at the step's start and at its end are handled there (outputs at `t + h`
//!   are right limits);
//! - a completed substep or an event that the model says ends the simulation
//!   (`terminate_simulation`) discards the communication step (the layer rolls back to its
//!   start).

use crate::log::Log;
use crate::model::{Model, ModelError};
use crate::values::Values;

/// A time event within this relative distance of the step's end is the step's end.
pub const TIME_EVENT_RTOL: f64 = 1e-12;

/// Room for the states and indicators of a model on the stack (no allocation per step).
const MAX: usize = 64;

/// Number of equal substeps of at most `max_step` covering `len` (>= 1; an exact multiple
/// that floating point puts a hair above an integer does not get an extra step).
pub fn substeps(len: f64, max_step: f64) -> u64 {
    let r = len / max_step;
    // ceil with a relative slack of 1e-9: len = 7e-3, max_step = 1e-3 gives r = 7.000000000000001
    let y = r - 1e-9 * r.max(1.0);
    if y > 0.0 && y < TWO_53 {
        // the ceiling by the integer below (exact there; no call of ceil)
        let k = y as u64;
        return if (k as f64) < y { k + 1 } else { k.max(1) };
    }
    let n = y.ceil();
    if n >= 1.0 {
        n as u64
    } else {
        1
    }
}

/// `2^53`: below it a conversion to an integer and back is exact.
const TWO_53: f64 = 9_007_199_254_740_992.0;

/// Whether the sign of an event indicator changed between two points (FMI: `z > 0` against
/// `z <= 0`).
fn crossed(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).any(|(x, y)| (*x > 0.0) != (*y > 0.0))
}

/// One communication step `[t, t + h]` of a continuous model by fixed-step RK4 over its Model
/// Exchange methods (see the module's rules), substeps of at most `max_step`. `n_states` and
/// `n_indicators` are the model's counts (at most 64 each). Leaves every output at `t + h`.
#[allow(clippy::too_many_arguments)]
pub fn rk4_step<M: Model>(
    m: &mut M,
    v: &mut Values,
    t: f64,
    h: f64,
    max_step: f64,
    n_states: usize,
    n_indicators: usize,
    log: &mut Log,
) -> Result<(), ModelError> {
    if n_states > MAX || n_indicators > MAX {
        return Err(ModelError::error(format!(
            "rk4_step handles at most {MAX} states and {MAX} event indicators"
        )));
    }
    if !(max_step.is_finite() && max_step > 0.0) {
        return Err(ModelError::error(format!(
            "the internal step {max_step} must be finite and > 0"
        )));
    }
    let (mut x, mut k1, mut k2, mut k3, mut k4, mut y) = (
        [0.0; MAX], [0.0; MAX], [0.0; MAX], [0.0; MAX], [0.0; MAX], [0.0; MAX],
    );
    let (mut z0, mut z1) = ([0.0; MAX], [0.0; MAX]);
    let n = n_states;
    let t_end = t + h;
    // the time events due at the step's start (a jump at t belongs to the coming step)
    let mut next = m.event_update(v, t, log)?.next_event_time;
    let mut a = t;
    while a < t_end {
        let b = match next {
            Some(te) if te > a && te < t_end - TIME_EVENT_RTOL * t_end.abs().max(1.0) => te,
            _ => t_end,
        };
        let len = b - a;
        let steps = substeps(len, max_step);
        let dt = len / steps as f64;
        m.event_indicators(v, a, &mut z0[..n_indicators])?;
        for i in 0..steps {
            let ti = a + i as f64 * dt;
            let to = if i + 1 == steps {
                b
            } else {
                a + (i + 1) as f64 * dt
            };
            m.continuous_states(&mut x[..n]);
            // RK4: x(t + dt) = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)
            m.derivatives(v, ti, &mut k1[..n])?;
            for j in 0..n {
                y[j] = x[j] + 0.5 * dt * k1[j];
            }
            m.set_continuous_states(&y[..n]);
            m.derivatives(v, ti + 0.5 * dt, &mut k2[..n])?;
            for j in 0..n {
                y[j] = x[j] + 0.5 * dt * k2[j];
            }
            m.set_continuous_states(&y[..n]);
            m.derivatives(v, ti + 0.5 * dt, &mut k3[..n])?;
            for j in 0..n {
                y[j] = x[j] + dt * k3[j];
            }
            m.set_continuous_states(&y[..n]);
            m.derivatives(v, ti + dt, &mut k4[..n])?;
            for j in 0..n {
                y[j] = x[j] + dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
            m.set_continuous_states(&y[..n]);
            m.continuous_outputs(v, to)?;
            let end = m.completed_integrator_step(v, to, log)?;
            if end.terminate_simulation {
                return Err(ModelError::discard(format!(
                    "the model ends the simulation at t = {to} s"
                )));
            }
            m.event_indicators(v, to, &mut z1[..n_indicators])?;
            if crossed(&z0[..n_indicators], &z1[..n_indicators]) || end.enter_event_mode {
                // a state event, located to this substep
                let u = m.event_update(v, to, log)?;
                if u.terminate_simulation {
                    return Err(ModelError::discard(format!(
                        "the model ends the simulation at t = {to} s (an event)"
                    )));
                }
                next = u.next_event_time;
                m.event_indicators(v, to, &mut z1[..n_indicators])?;
            }
            z0[..n_indicators].copy_from_slice(&z1[..n_indicators]);
        }
        if b < t_end {
            // the time event at the segment's end
            let u = m.event_update(v, b, log)?;
            if u.terminate_simulation {
                return Err(ModelError::discard(format!(
                    "the model ends the simulation at t = {b} s (a time event)"
                )));
            }
            next = u.next_event_time;
        }
        a = b;
    }
    // the events due at the step's end (right-continuous outputs at t + h)
    let u = m.event_update(v, t_end, log)?;
    if u.terminate_simulation {
        return Err(ModelError::discard(format!(
            "the model ends the simulation at t = {t_end} s (an event)"
        )));
    }
    m.continuous_outputs(v, t_end)
}
