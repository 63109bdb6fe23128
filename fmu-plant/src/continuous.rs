//! The plant as a Model Exchange model: the master's integrator moves the continuous states,
//! the plant answers derivatives, event indicators and outputs, and handles the events
//! (docs/model.md, section "Plant", as the Co-Simulation step of [`crate::plant`]).
//!
//! Decisions (shared with the variable table, [`crate::variables`]):
//!
//! - **States**: the 12 rigid-body states in the paper's order (`vr::STATE`: `phi, phi_dot,
//!   theta, theta_dot, psi, psi_dot, x, vx, y, vy, z, vz`), then the 4 rotor-lag states
//!   `omega1_rotor..omega4_rotor` (`vr::ROTORS`). Nominals: 0.1 for the 12
//!   ([`RIGID_BODY_NOMINAL`]), `omega_max` for the rotors. With `motor_tau = 0` the rotor states are unused by the dynamics: derivative 0,
//!   they keep their initial value (the clamped command of initialization).
//! - **Disturbance**: the discrete states (held random samples, the `d_y` step, the end of the
//!   `d_z` ramp) change only at events; between events the disturbance at `t` is that of the
//!   segment starting at the last event, `Plant::me_segment_start` (right-continuous
//!   profiles). Every jump of the built-in profiles is a time event.
//! - **Sensor**: an ideal sensor (both noise standard deviations 0 and no delay) is continuous,
//!   `meas_* = ` the true state, with no events. Otherwise it is sampled: sample `k` at
//!   `t0 + k sensor_period` (a product, never a running sum), a time event each, and `meas_*`
//!   held between samples. Sample 0 is initialization's (as in Co-Simulation); each sample
//!   draws new noise, measures the true state and goes through the delay line, so with
//!   `sensor_period` equal to the Co-Simulation step the noise is Co-Simulation's, sample for
//!   sample.
//! - **Ground**: event indicator `event_ground` is `z` in flight and, on the ground, the free
//!   vertical acceleration at rest (air-relative: exactly the `z_ddot` that [`resting`] tests
//!   in [`dynamics::derivatives_in_wind`]); touchdown is an inelastic landing as in
//!   Co-Simulation (a reset of the states), lift-off clears `on_ground`.
//! - **Pitch**: `event_pitch_up = max_pitch - theta`, `event_pitch_down = max_pitch + theta`;
//!   reaching the limit terminates the simulation (Co-Simulation discards the step).
//! - **Validity**: after every integrator step the bounds of Co-Simulation's check terminate
//!   the simulation, with the same message (as a warning).

use fmi_cs::{EventUpdate, Log, ModelError, StepEnd, Values};

use crate::disturbance::time_tol;
use crate::dynamics::{
    self, applied_speeds, derivatives_in_wind, free_vertical_accel_in_wind, mix, resting, RATES,
};
use crate::plant::{pitch_limit_message, read_gains, read_inputs, read_wind, Plant};
use crate::variables::vr;

/// The number of continuous states: 12 rigid-body states and 4 rotors.
pub const N_STATES: usize = 16;
/// The number of event indicators (`event_ground`, `event_pitch_up`, `event_pitch_down`).
pub const N_EVENT_INDICATORS: usize = 3;
/// How far above the ground [m] an event update still lands the vehicle: a root of
/// `event_ground = z` located by the integrator lies a hair on either side of 0.
pub const GROUND_TOL: f64 = 1e-9;
/// How close to `max_pitch` (relative to it) `|theta|` terminates the simulation at an event:
/// a root of `event_pitch_*` located by the integrator lies a hair on either side.
pub const PITCH_TOL: f64 = 1e-9;

/// The inputs of one evaluation, read (and checked finite) as the Co-Simulation step reads
/// them: rotor commands, external disturbances, profile gains, wind.
struct Inputs {
    w_cmd: [f64; 4],
    ext: [f64; 6],
    gains: [f64; 6],
    wind: [f64; 3],
}

fn read_all(v: &Values) -> Result<Inputs, ModelError> {
    let (w_cmd, ext) = read_inputs(v)?;
    Ok(Inputs {
        w_cmd,
        ext,
        gains: read_gains(v)?,
        wind: read_wind(v)?,
    })
}

/// The nominal value of every rigid-body state ([`Plant::me_nominals`]).
pub const RIGID_BODY_NOMINAL: f64 = 0.1;

impl Plant {
    /// The continuous states: `x` (paper order), then the rotors `w`.
    pub(crate) fn me_states(&self, x: &mut [f64]) {
        x[..12].copy_from_slice(&self.x);
        x[12..N_STATES].copy_from_slice(&self.w);
    }

    /// Set the continuous states (the order of [`Self::me_states`]).
    pub(crate) fn me_set_states(&mut self, x: &[f64]) {
        self.x.copy_from_slice(&x[..12]);
        self.w.copy_from_slice(&x[12..N_STATES]);
    }

    /// The states' nominal magnitudes (what an integrator scales its absolute tolerance by,
    /// `atol = rtol nominal` in fmpy and fmusim): 0.1 for every rigid-body state (0.1 m, 0.1
    /// m/s, 0.1 rad, 0.1 rad/s: the scale at which a flight is judged, millimetre tracking
    /// errors and attitudes of a tenth of a radian; with 1 an importer's CVode at rtol 1e-8
    /// drifts 5 um from the converged solution over the 10 s plant demo, with 0.1 0.2 um),
    /// `omega_max` for the rotors.
    pub(crate) fn me_nominals(&self, nominal: &mut [f64]) {
        nominal[..12].fill(RIGID_BODY_NOMINAL);
        nominal[12..N_STATES].fill(self.omega_max);
    }

    /// Whether the sensor is ideal (no noise, no delay): continuous in Model Exchange, no
    /// sample events.
    pub(crate) fn sensor_ideal(&self) -> bool {
        self.sensor.is_noiseless() && self.delay.samples() == 0
    }

    /// The time of the next sensor sample, `t0 + (k + 1) sensor_period` (a product: no
    /// rounding accumulates).
    pub(crate) fn next_sample_time(&self) -> f64 {
        self.t0 + (self.sensor_k + 1) as f64 * self.sensor_period
    }

    /// The disturbance acting at `t`: the segment of the last event, evaluated at `t`.
    fn me_disturbance(&mut self, t: f64, i: &Inputs) -> [f64; 6] {
        self.profiles
            .segment(self.me_segment_start, &i.gains, &i.ext)
            .at(t)
    }

    /// The free vertical acceleration at the state now, air-relative (the `z_ddot` that
    /// [`resting`] tests), with the disturbance `d_z` at `t`.
    fn me_free_vertical_accel(&mut self, t: f64, i: &Inputs) -> f64 {
        let u = mix(self.p.b, self.p.d, &self.applied_now(&i.w_cmd));
        let d = self.me_disturbance(t, i);
        // docs/model.md, Dynamics: z_ddot = (cos phi cos theta) U_p/m - g - (Az/m) (vz - wind_z) + d_z
        free_vertical_accel_in_wind(&self.p, &self.x, u.u_p, d[2], i.wind[2])
    }

    /// The state derivatives at `t`: eq. 1 for the rigid body, the rotor lag for the rotors.
    pub(crate) fn me_derivatives(
        &mut self,
        v: &Values,
        t: f64,
        dx: &mut [f64],
    ) -> Result<(), ModelError> {
        let i = read_all(v)?;
        // docs/model.md, Plant: rotor mixing of the applied speeds (the rotor states when
        // motor_tau > 0, else the commands clamped to [0, omega_max])
        let u = mix(self.p.b, self.p.d, &self.applied_now(&i.w_cmd));
        let dist = self.me_disturbance(t, &i);
        // docs/model.md, Dynamics (eq. 1): x' = f(x, u, d), drag on the air-relative velocity
        let f = derivatives_in_wind(&self.p, &self.x, &u, &dist, &i.wind);
        dx[..12].copy_from_slice(&f);
        let target = applied_speeds(i.w_cmd, self.omega_max);
        for k in 0..4 {
            dx[12 + k] = if self.motor_tau > 0.0 {
                // docs/model.md, Rotor dynamics: tau w' = clamp(omega_cmd) - w
                (target[k] - self.w[k]) / self.motor_tau
            } else {
                0.0
            };
        }
        Ok(())
    }

    /// The event indicators at `t`: ground (`z` in flight, the free vertical acceleration at
    /// rest on the ground), then the pitch limits.
    pub(crate) fn me_event_indicators(
        &mut self,
        v: &Values,
        t: f64,
        z: &mut [f64],
    ) -> Result<(), ModelError> {
        let i = read_all(v)?;
        z[0] = if self.on_ground {
            // lift-off when the free acceleration at rest turns positive
            self.me_free_vertical_accel(t, &i)
        } else {
            // touchdown when z reaches 0
            self.x[dynamics::Z]
        };
        let theta = self.x[dynamics::THETA];
        z[1] = self.max_pitch - theta;
        z[2] = self.max_pitch + theta;
        Ok(())
    }

    /// Every output at `t` from the states and the inputs now, without a sensor sample: the
    /// state outputs, `meas_*` when the sensor is ideal (a sampled sensor holds them),
    /// `on_ground`, the rotor locals, the mixing of the applied speeds and the disturbance.
    pub(crate) fn me_continuous_outputs(
        &mut self,
        v: &mut Values,
        t: f64,
    ) -> Result<(), ModelError> {
        let i = read_all(v)?;
        self.me_write_outputs(v, t, &i);
        Ok(())
    }

    fn me_write_outputs(&mut self, v: &mut Values, t: f64, i: &Inputs) {
        for (&r, &xi) in vr::STATE.iter().zip(&self.x) {
            v.set_real(r, xi);
        }
        if self.sensor_ideal() {
            // docs/interface.md: meas_* = true state (no noise, no delay)
            for (&r, m) in vr::MEAS.iter().zip(self.truth()) {
                v.set_real(r, m);
            }
        }
        v.set_bool(vr::ON_GROUND, self.on_ground);
        self.write_rotor_locals(v);
        let a = self.me_segment_start;
        self.write_input_outputs_of(v, a, t, &i.w_cmd, &i.ext, &i.gains);
    }

    /// The measured quantities' true values `[x, y, z, phi, theta, psi]`.
    fn truth(&self) -> [f64; 6] {
        use dynamics as d;
        let x = &self.x;
        [x[d::X], x[d::Y], x[d::Z], x[d::PHI], x[d::THETA], x[d::PSI]]
    }

    /// Take the sensor samples due at `t` (within the time tolerance), in order: new noise,
    /// the measurement of the true state now, through the delay line into `meas_*`.
    fn take_due_samples(&mut self, v: &mut Values, t: f64) {
        if self.sensor_ideal() {
            return;
        }
        loop {
            let tk = self.next_sample_time();
            if t < tk - time_tol(tk) {
                return;
            }
            self.sensor_k += 1;
            self.sensor.draw();
            let meas = self.sensor.measure(&self.truth());
            // docs/model.md, Sensor delay: the measurement of N samples earlier
            let meas = self.delay.push(meas);
            for (&r, m) in vr::MEAS.iter().zip(meas) {
                v.set_real(r, m);
            }
        }
    }

    /// The event at `t`: the profiles' new segment, the sensor samples due, touchdown and
    /// lift-off, the pitch limit, the clamp warning; the next time event; every output.
    pub(crate) fn me_event_update(
        &mut self,
        v: &mut Values,
        t: f64,
        log: &mut Log,
    ) -> Result<EventUpdate, ModelError> {
        use dynamics as d;
        let i = read_all(v)?;
        let mut out = EventUpdate::default();
        // right-continuous profiles: the segment from t advances the held samplers
        self.me_segment_start = t;
        self.take_due_samples(v, t);
        if self.p.ground_contact
            && !self.on_ground
            && self.x[d::Z] <= GROUND_TOL
            && self.x[d::VZ] <= 0.0
        {
            let (z, vz) = (self.x[d::Z], self.x[d::VZ]);
            // Inelastic landing (as Co-Simulation's ground contact): z = 0, every velocity
            // and angular rate 0.
            self.x[d::Z] = 0.0;
            for k in RATES {
                self.x[k] = 0.0;
            }
            self.on_ground = true;
            log.event(
                "logEvents",
                format_args!(
                    "touchdown at t = {t} s (z = {z} m, vz = {vz} m/s): z set to 0, velocities and rates to 0"
                ),
            );
            out.values_changed = true;
        }
        if self.on_ground {
            let az = self.me_free_vertical_accel(t, &i);
            // docs/model.md, ground contact: the ground holds the vehicle while resting
            if !resting(&self.p, &self.x, az) {
                self.on_ground = false;
                log.event(
                    "logEvents",
                    format_args!(
                        "lift-off at t = {t} s (z = {} m, vz = {} m/s)",
                        self.x[d::Z],
                        self.x[d::VZ]
                    ),
                );
            }
        }
        let theta = self.x[d::THETA];
        if self.max_pitch - theta.abs() <= PITCH_TOL * self.max_pitch {
            log.warning(format_args!(
                "{}",
                pitch_limit_message(theta, t, self.max_pitch)
            ));
            out.terminate_simulation = true;
        }
        self.clamp.record(t, &i.w_cmd, self.omega_max, log);
        let mut next = self.profiles.next_jump(t); // infinity with the profiles off
        if !self.sensor_ideal() {
            next = next.min(self.next_sample_time());
        }
        out.next_event_time = next.is_finite().then_some(next);
        self.me_write_outputs(v, t, &i);
        Ok(out)
    }

    /// After an integrator step accepted at `t`: Co-Simulation's validity bounds (non-finite
    /// state, position, velocity and rate bounds, `|theta| >= max_pitch`) terminate the
    /// simulation, their message logged as a warning.
    pub(crate) fn me_completed_integrator_step(&mut self, t: f64, log: &mut Log) -> StepEnd {
        match self.check_state(t) {
            Ok(()) => StepEnd::default(),
            Err(e) => {
                log.warning(format_args!("{}", e.message));
                StepEnd {
                    enter_event_mode: false,
                    terminate_simulation: true,
                }
            }
        }
    }
}

/// The true state a measured output reports (`meas_x` -> `x`, ...), in `vr::MEAS`'s order.
const MEASURED: [u32; 6] = [vr::X, vr::Y, vr::Z, vr::PHI, vr::THETA, vr::PSI];

impl Plant {
    /// `d unknown / d known` for Model Exchange's Jacobian (docs/model-exchange.md "The
    /// Jacobian"): `unknown` a derivative `der(...)` or a Real output, `known` a continuous
    /// state or a Real input, at the states, inputs and time now. Exact: eq. 1 differentiated
    /// ([`dynamics::derivatives_jvp`]), the rotor lag and the mixing differentiated; 0 where
    /// the unknown does not depend on the known (and for every derivative while resting on
    /// the ground). The clamp's slope is 1 inside `(0, omega_max)` and 0 where it clamps.
    pub(crate) fn me_partial(
        &mut self,
        v: &Values,
        t: f64,
        unknown: u32,
        known: u32,
    ) -> Result<f64, ModelError> {
        let i = read_all(v)?;
        let lagged = self.motor_tau > 0.0;
        let slope = |j: usize| {
            let w = i.w_cmd[j];
            if w > 0.0 && w < self.omega_max {
                1.0
            } else {
                0.0
            }
        };
        // the direction `known` moves: state, applied speeds, disturbance, wind, rotor target
        let mut dt = dynamics::Tangent::default();
        let mut dwa = [0.0; 4]; // d applied speed
        let mut dtarget = [0.0; 4]; // d clamp(command)
        let mut drotor = [0.0; 4]; // d rotor state
        if let Some(k) = vr::STATE.iter().position(|&r| r == known) {
            dt.x[k] = 1.0;
        } else if let Some(j) = vr::ROTORS.iter().position(|&r| r == known) {
            drotor[j] = 1.0;
            if lagged {
                dwa[j] = 1.0;
            }
        } else if let Some(j) = vr::OMEGAS.iter().position(|&r| r == known) {
            dtarget[j] = slope(j);
            if !lagged {
                dwa[j] = slope(j);
            }
        } else if let Some(k) = vr::D_EXTS.iter().position(|&r| r == known) {
            dt.dist[k] = 1.0;
        } else if let Some(k) = vr::WINDS.iter().position(|&r| r == known) {
            dt.wind[k] = 1.0;
        } else {
            return Err(ModelError::error(format!(
                "{} is neither a continuous state nor an input of the plant",
                crate::variables::VARIABLES[known as usize].name
            )));
        }
        let wa = self.applied_now(&i.w_cmd);
        // docs/model.md, Plant: rotor mixing, differentiated (d w^2 = 2 w dw)
        dt.u = dynamics::mix_tangent(self.p.b, self.p.d, &wa, &dwa);
        if let Some(k) = vr::DERS.iter().position(|&r| r == unknown) {
            if k >= 12 {
                let j = k - 12;
                // docs/model.md, Rotor dynamics: tau w' = clamp(omega_cmd) - w
                return Ok(if lagged {
                    (dtarget[j] - drotor[j]) / self.motor_tau
                } else {
                    0.0
                });
            }
            let u = mix(self.p.b, self.p.d, &wa);
            let dist = self.me_disturbance(t, &i);
            // docs/model.md, Dynamics (eq. 1), differentiated along the direction
            return Ok(dynamics::derivatives_jvp(&self.p, &self.x, &u, &dist, &i.wind, &dt)[k]);
        }
        // outputs: the true state, the measurement, the disturbance, the mixing
        if let Some(k) = vr::STATE.iter().position(|&r| r == unknown) {
            return Ok(dt.x[k]);
        }
        if let Some(k) = vr::MEAS.iter().position(|&r| r == unknown) {
            // an ideal sensor is the true state, continuously; a sampled one holds its sample
            let s = vr::STATE
                .iter()
                .position(|&r| r == MEASURED[k])
                .unwrap_or(0);
            return Ok(if self.sensor_ideal() { dt.x[s] } else { 0.0 });
        }
        if let Some(k) = vr::DS.iter().position(|&r| r == unknown) {
            return Ok(dt.dist[k]); // d_i = gain_i profile_i(t) + d_ext_i
        }
        let (b, d) = (self.p.b, self.p.d);
        let own = |outs: &[u32; 4], f: &dyn Fn(usize) -> f64| {
            outs.iter().position(|&r| r == unknown).map(f)
        };
        if let Some(x) = own(&vr::FS, &|j| 2.0 * b * wa[j] * dwa[j]) {
            return Ok(x);
        }
        if let Some(x) = own(&vr::TAUS, &|j| 2.0 * d * wa[j] * dwa[j]) {
            return Ok(x);
        }
        if let Some(x) = own(&vr::OMEGAS_APPLIED, &|j| dwa[j]) {
            return Ok(x);
        }
        Ok(match unknown {
            vr::U_P => dt.u[0],
            vr::U_PHI => dt.u[1],
            vr::U_THETA => dt.u[2],
            vr::U_PSI => dt.u[3],
            vr::OMEGA_R => dt.u[4],
            _ => 0.0,
        })
    }
}
