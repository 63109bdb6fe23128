//! The plant's state and step: [`Plant`] (inputs, outputs, RK4 over segments between the
//! disturbance jumps, validity checks, ground contact).

use fmi_cs::{Log, ModelError, Parameters, Values};
use serde::{Deserialize, Serialize};

use crate::disturbance::{time_tol, Profiles, Segment};
use crate::dynamics::{
    self, applied_speeds, mix, rk4_step, rk4_step_stages, substeps, Mixing, Params, State, RATES,
    STATE_NAMES,
};
use crate::rotor::{self, ClampWarner};
use crate::sensor::{DelayLine, Sensor};
use crate::variables::{vr, PlantParameters, VARIABLES};

/// A communication step needing more internal steps than this is refused.
pub const MAX_INTERNAL_STEPS: u64 = 10_000_000;
/// Divergence bound on |x|, |y|, |z| [m].
pub const POSITION_BOUND: f64 = 1e6;
/// Divergence bound on |vx|, |vy|, |vz| [m/s].
pub const VELOCITY_BOUND: f64 = 1e4;
/// Divergence bound on the Euler-angle rates [rad/s].
pub const RATE_BOUND: f64 = 1e4;

/// [`Plant::check_state`]'s bound on `|x_i|` in the paper's state order (the angles: any
/// finite value).
const STATE_BOUNDS: [f64; 12] = {
    use dynamics as d;
    let mut b = [f64::MAX; 12];
    let (mut k, pos, vel, rate) = (
        0,
        [d::X, d::Y, d::Z],
        [d::VX, d::VY, d::VZ],
        [d::PHI_DOT, d::THETA_DOT, d::PSI_DOT],
    );
    while k < 3 {
        b[pos[k]] = POSITION_BOUND;
        b[vel[k]] = VELOCITY_BOUND;
        b[rate[k]] = RATE_BOUND;
        k += 1;
    }
    b
};

fn name_of(r: u32) -> &'static str {
    VARIABLES[r as usize].name
}

/// The values of `refs`, and whether all of them are finite (one test for all: the readers'
/// path of every step; their loops name the first that is not).
#[inline]
fn reals<const N: usize>(v: &Values, refs: &[u32; N]) -> ([f64; N], bool) {
    // one bounds check for the span of the references (each table is consecutive)
    let span = v.span(refs[0], refs[N - 1]);
    let x: [f64; N] = std::array::from_fn(|i| span.real(refs[i]));
    // `0 x` is 0 for a finite x and NaN otherwise: the sum is 0 exactly when all are finite
    let finite = x.iter().fold(0.0, |s, &xi| s + 0.0 * xi) == 0.0;
    (x, finite)
}

/// The held inputs of a step: commanded rotor speeds and external disturbances.
pub(crate) fn read_inputs(v: &Values) -> Result<([f64; 4], [f64; 6]), ModelError> {
    if let ((w, true), (ext, true)) = (reals(v, &vr::OMEGAS), reals(v, &vr::D_EXTS)) {
        return Ok((w, ext));
    }
    let mut w = [0.0; 4];
    for (wi, &r) in w.iter_mut().zip(&vr::OMEGAS) {
        *wi = finite_input(v, r)?;
    }
    let mut ext = [0.0; 6];
    for (e, &r) in ext.iter_mut().zip(&vr::D_EXTS) {
        *e = finite_input(v, r)?;
    }
    Ok((w, ext))
}

/// What a step holds over its length: the mixing of the applied rotor speeds, the speeds
/// applied (the rotors' target with `motor_tau > 0`) and the wind.
struct Held {
    u: Mixing,
    w_applied: [f64; 4],
    wind: [f64; 3],
}

/// The wind velocity held over a step (docs/model.md "Wind").
pub(crate) fn read_wind(v: &Values) -> Result<[f64; 3], ModelError> {
    if let (wind, true) = reals(v, &vr::WINDS) {
        return Ok(wind);
    }
    let mut wind = [0.0; 3];
    for (w, &r) in wind.iter_mut().zip(&vr::WINDS) {
        *w = finite_input(v, r)?;
    }
    Ok(wind)
}

fn finite_input(v: &Values, r: u32) -> Result<f64, ModelError> {
    let x = v.real(r);
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ModelError::error(format!(
            "input {} = {x} is not finite",
            name_of(r)
        )))
    }
}

/// The (tunable) scales of the built-in profiles. They are declared without bounds, so the
/// check of initialization (`fmi_cs::declare::check_parameter`) is finiteness only: done
/// here inline, at every step (a test keeps the gains unbounded).
pub(crate) fn read_gains(v: &Values) -> Result<[f64; 6], ModelError> {
    if let (g, true) = reals(v, &vr::DIST_GAINS) {
        return Ok(g);
    }
    let mut g = [0.0; 6];
    for (gi, &r) in g.iter_mut().zip(&vr::DIST_GAINS) {
        let x = v.real(r);
        if !x.is_finite() {
            return Err(ModelError::error(format!(
                "{} = {x} must be finite",
                name_of(r)
            )));
        }
        *gi = x;
    }
    Ok(g)
}

/// The plant's internal state (the FMU state together with the layer's value store).
/// Cloned (`clone_from`, which reuses the delay line's buffer) before every step and
/// serialized with serde.
///
/// The fields are visible to the crate: the Model Exchange side ([`crate::continuous`])
/// works on the same state.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub(crate) p: Params,
    pub(crate) omega_max: f64,
    pub(crate) max_internal_step: f64,
    /// Validity limit on |theta| [rad] (`max_pitch`).
    pub(crate) max_pitch: f64,
    /// Paper order x1..x12.
    pub(crate) x: State,
    /// In contact with the ground (ground_contact on, z <= 0, vz <= 0).
    pub(crate) on_ground: bool,
    pub(crate) profiles: Profiles,
    pub(crate) sensor: Sensor,
    /// Rotor time constant [s] (`motor_tau`; 0: the clamped command is applied at once).
    pub(crate) motor_tau: f64,
    /// The applied rotor speeds [rad/s]: the rotor state when `motor_tau > 0`, else the
    /// clamped command of the last step (Co-Simulation). In Model Exchange the four rotor
    /// states, integrated by the master (with `motor_tau = 0` they keep the clamped command
    /// of initialization and the dynamics do not use them).
    pub(crate) w: [f64; 4],
    /// Rate limiting of the clamp warning.
    pub(crate) clamp: ClampWarner,
    /// The sensor delay (`sensor_delay_samples`).
    pub(crate) delay: DelayLine,
    /// The start time `t0` of the instance [s] (Model Exchange: the sensor's samples are
    /// counted from it).
    pub(crate) t0: f64,
    /// Model Exchange: the time of the last event [s]. The discrete states (the held
    /// disturbance samples, the `d_y` step, the end of the `d_z` ramp) change only at
    /// events, so between events the disturbance is that of the segment starting here
    /// (right-continuous profiles). Co-Simulation sets it to every communication point, so
    /// that the derivatives read there are those of the step about to start.
    pub(crate) me_segment_start: f64,
    /// Model Exchange: sensor samples taken since `t0` (sample 0 is initialization's,
    /// sample `k` is taken at `t0 + k sensor_period`).
    pub(crate) sensor_k: u64,
    /// Model Exchange: the sensor's sample period [s] (`sensor_period`; Co-Simulation
    /// samples at every communication point and ignores it).
    pub(crate) sensor_period: f64,
}

impl Clone for Plant {
    fn clone(&self) -> Self {
        let mut p = Plant::uninitialized();
        p.clone_from(self);
        p
    }

    /// Field by field, so that the delay line reuses its buffer (no allocation in the
    /// layer's backup before every step). The destructuring names every field: a new one
    /// does not compile until it is copied here.
    fn clone_from(&mut self, source: &Self) {
        let Plant {
            p,
            omega_max,
            max_internal_step,
            max_pitch,
            x,
            on_ground,
            profiles,
            sensor,
            motor_tau,
            w,
            clamp,
            delay,
            t0,
            me_segment_start,
            sensor_k,
            sensor_period,
        } = source;
        self.p = *p;
        self.omega_max = *omega_max;
        self.max_internal_step = *max_internal_step;
        self.max_pitch = *max_pitch;
        self.x = *x;
        self.on_ground = *on_ground;
        self.profiles.clone_from(profiles);
        self.sensor.clone_from(sensor);
        self.motor_tau = *motor_tau;
        self.w = *w;
        self.clamp = *clamp;
        self.delay.clone_from(delay);
        self.t0 = *t0;
        self.me_segment_start = *me_segment_start;
        self.sensor_k = *sensor_k;
        self.sensor_period = *sensor_period;
    }
}

impl Plant {
    /// The plant before initialization: the declared defaults, at rest at the origin.
    pub(crate) fn uninitialized() -> Plant {
        Plant::with_parameters(&PlantParameters::start(), [0.0; 12], false, 0.0)
    }

    /// The plant with parameters `s`, in state `x` at time `t0`.
    fn with_parameters(s: &PlantParameters, x: State, on_ground: bool, t0: f64) -> Plant {
        Plant {
            p: s.p,
            omega_max: s.omega_max,
            max_internal_step: s.max_internal_step,
            max_pitch: s.max_pitch,
            x,
            on_ground,
            // seeds the three random channels and draws their k = 0 samples
            profiles: Profiles::new(s.disturbances, s.disturbance_seed, t0),
            // seeds the sensor and draws the noise of the first communication point
            sensor: Sensor::new(s.noise_seed, s.noise_std_pos, s.noise_std_att),
            motor_tau: s.motor_tau,
            w: [0.0; 4],
            clamp: ClampWarner::default(),
            // the parameter check bounds it to 0..=MAX_SENSOR_DELAY_SAMPLES
            delay: DelayLine::new(usize::try_from(s.sensor_delay_samples).unwrap_or(0)),
            t0,
            me_segment_start: t0,
            sensor_k: 0,
            sensor_period: s.sensor_period,
        }
    }

    /// The state in the paper's order `phi, phi_dot, theta, theta_dot, psi, psi_dot, x, vx,
    /// y, vy, z, vz`.
    pub fn state(&self) -> &State {
        &self.x
    }

    /// Whether the vehicle is in contact with the ground.
    pub fn on_ground(&self) -> bool {
        self.on_ground
    }

    /// The applied rotor speeds [rad/s] (the rotor state when `motor_tau > 0`).
    pub fn rotor_speeds(&self) -> &[f64; 4] {
        &self.w
    }

    /// The built-in disturbance profiles (random channels included).
    pub fn profiles(&self) -> &Profiles {
        &self.profiles
    }

    /// The state outputs at a new communication point: also takes the measurement of this
    /// point into the delay line (call once per communication point).
    fn write_state_outputs(&mut self, v: &mut Values) {
        let x = &self.x;
        use dynamics as d;
        let meas =
            self.sensor
                .measure(&[x[d::X], x[d::Y], x[d::Z], x[d::PHI], x[d::THETA], x[d::PSI]]);
        // docs/model.md, Sensor delay: the measurement of N communication points earlier
        let meas = self.delay.push(meas);
        // the state, the measurement and on_ground lie in X..=ON_GROUND: one bounds check
        let mut w = v.window(vr::X, vr::ON_GROUND);
        for (&r, &xi) in vr::STATE.iter().zip(&self.x) {
            w.set_real(r, xi);
        }
        for (&r, m) in vr::MEAS.iter().zip(meas) {
            w.set_real(r, m);
        }
        w.set_bool(vr::ON_GROUND, self.on_ground);
        self.write_rotor_locals(v);
    }

    /// The rotor-lag locals `omega1_rotor..omega4_rotor`: the rotor states `w`.
    pub(crate) fn write_rotor_locals(&self, v: &mut Values) {
        for (&r, &wi) in vr::ROTORS.iter().zip(&self.w) {
            v.set_real(r, wi);
        }
    }

    /// The outputs that depend directly on inputs: mixing of the applied speeds and the
    /// total disturbance acting on `[t, t + h)`.
    pub(crate) fn write_input_outputs(&mut self, v: &mut Values, t: f64) -> Result<(), ModelError> {
        let (w_cmd, ext) = read_inputs(v)?;
        let gains = read_gains(v)?;
        self.write_input_outputs_of(v, t, t, &w_cmd, &ext, &gains);
        Ok(())
    }

    /// [`Self::write_input_outputs`] with the inputs already read (`read_inputs`, `read_gains`),
    /// the disturbance at `t` being that of the segment starting at `a` (Co-Simulation:
    /// `a = t`, the step about to start; Model Exchange: the last event).
    pub(crate) fn write_input_outputs_of(
        &mut self,
        v: &mut Values,
        a: f64,
        t: f64,
        w_cmd: &[f64; 4],
        ext: &[f64; 6],
        gains: &[f64; 6],
    ) {
        let w = self.applied_now(w_cmd);
        // docs/model.md, Plant: rotor mixing of the applied speeds
        let u = mix(self.p.b, self.p.d, &w);
        self.write_input_outputs_mixed(v, a, t, &w, &u, ext, gains);
    }

    /// [`Self::write_input_outputs_of`] with the applied speeds `w = applied_now(w_cmd)` and
    /// their mixing `u` given (the step has them: the same function of the same inputs).
    #[allow(clippy::too_many_arguments)]
    fn write_input_outputs_mixed(
        &mut self,
        v: &mut Values,
        a: f64,
        t: f64,
        w: &[f64; 4],
        u: &Mixing,
        ext: &[f64; 6],
        gains: &[f64; 6],
    ) {
        let d = self.profiles.segment(a, gains, ext).at(t);
        // these outputs lie in D_X..=OMEGA4_APPLIED: one bounds check for them all
        let mut v = v.window(vr::D_X, vr::OMEGA4_APPLIED);
        for (&r, &wi) in vr::OMEGAS_APPLIED.iter().zip(w) {
            v.set_real(r, wi);
        }
        v.set_real(vr::U_P, u.u_p);
        v.set_real(vr::U_PHI, u.u_phi);
        v.set_real(vr::U_THETA, u.u_theta);
        v.set_real(vr::U_PSI, u.u_psi);
        v.set_real(vr::OMEGA_R, u.omega_r);
        for i in 0..4 {
            v.set_real(vr::FS[i], u.f[i]);
            v.set_real(vr::TAUS[i], u.tau[i]);
        }
        for (&r, di) in vr::DS.iter().zip(d) {
            v.set_real(r, di);
        }
    }

    /// The `order`-th time derivative of the state output `r` at the current point `t`, exact:
    /// eq. 1's right-hand side at the state, the rotor speeds applied now and the disturbance
    /// on `[t, t + h)` (the `d_*` outputs, which the layer has brought up to date). Position and
    /// attitude (`x y z phi theta psi`) have orders 1 and 2 (their rate, then `eq. 1`'s second
    /// derivative), the rates (`vx vy vz phi_dot theta_dot psi_dot`) order 1; on the ground
    /// (resting) every derivative is 0. Any other output or order is an error naming it.
    pub(crate) fn output_derivative(
        &self,
        v: &Values,
        t: f64,
        r: u32,
        order: u32,
    ) -> Result<f64, ModelError> {
        let _ = t; // the disturbance at t is read from its outputs
        let Some(i) = vr::STATE.iter().position(|&s| s == r) else {
            return Err(ModelError::error(format!(
                "{} has no time derivatives: only the state outputs (x y z phi theta psi: orders 1                  and 2; vx vy vz phi_dot theta_dot psi_dot: order 1) do",
                name_of(r)
            )));
        };
        // paper order: even indices are positions and angles, odd ones their rates
        let k = match (i % 2, order) {
            (0, 1) | (1, 1) => i,
            (0, 2) => i + 1,
            _ => {
                return Err(ModelError::error(format!(
                    "{} has derivatives of order 1 only (its order {order} would need the jerk)",
                    name_of(r)
                )))
            }
        };
        let (w_cmd, _) = read_inputs(v)?;
        let u = mix(self.p.b, self.p.d, &self.applied_now(&w_cmd));
        let dist: [f64; 6] = std::array::from_fn(|j| v.real(vr::DS[j]));
        let wind = read_wind(v)?;
        // docs/model.md, Dynamics (eq. 1): x' = f(x, u, d), with the drag on the air-relative velocity
        Ok(dynamics::derivatives_in_wind(&self.p, &self.x, &u, &dist, &wind)[k])
    }

    /// `d unknown / d known` of a Real output with respect to a Real input, exact, at the values
    /// set now (docs/interface.md "Jacobian"): the mixing outputs by their rotor speed's
    /// `d (w^2) / d w = 2 w` (the clamp's slope 1 inside `(0, omega_max)`, 0 where it clamps;
    /// with `motor_tau > 0` the applied speeds are the rotors' states: 0), the `d_*` outputs by
    /// their external input (`d_i = gain_i profile_i + d_ext_i`: 1), every other output 0 (the
    /// state and the sensor move only in a step).
    pub(crate) fn partial_derivative(
        &self,
        v: &Values,
        unknown: u32,
        known: u32,
    ) -> Result<f64, ModelError> {
        if vr::WINDS.contains(&known) {
            return Ok(0.0); // the wind acts through the drag, in a step
        }
        if let Some(j) = vr::D_EXTS.iter().position(|&r| r == known) {
            // docs/model.md, disturbances: d_i = gain_i profile_i(t) + d_ext_i
            return Ok(if vr::DS[j] == unknown { 1.0 } else { 0.0 });
        }
        let Some(j) = vr::OMEGAS.iter().position(|&r| r == known) else {
            return Err(ModelError::error(format!(
                "{} is not an input of the plant",
                name_of(known)
            )));
        };
        if self.motor_tau > 0.0 {
            return Ok(0.0); // the rotors' own speeds are applied, not the command
        }
        let (w_cmd, _) = read_inputs(v)?;
        let w = w_cmd[j];
        // d clamp(w, 0, omega_max) / dw
        let slope = if w > 0.0 && w < self.omega_max {
            1.0
        } else {
            0.0
        };
        let wa = applied_speeds(w_cmd, self.omega_max)[j];
        // d (wa_j^2) / d w_j
        let dw2 = 2.0 * wa * slope;
        let (b, d) = (self.p.b, self.p.d);
        let own = |outs: &[u32; 4], k: f64| if outs[j] == unknown { k } else { 0.0 };
        // docs/model.md, Plant: rotor mixing (dynamics::mix), differentiated by w_j
        Ok(match unknown {
            vr::U_P => b * dw2,
            vr::U_PHI => b * dw2 * [0.0, -1.0, 0.0, 1.0][j],
            vr::U_THETA => b * dw2 * [-1.0, 0.0, 1.0, 0.0][j],
            vr::U_PSI => d * dw2 * [1.0, -1.0, 1.0, -1.0][j],
            vr::OMEGA_R => slope * [1.0, -1.0, 1.0, -1.0][j],
            r if vr::FS.contains(&r) => own(&vr::FS, b * dw2),
            r if vr::TAUS.contains(&r) => own(&vr::TAUS, d * dw2),
            r if vr::OMEGAS_APPLIED.contains(&r) => own(&vr::OMEGAS_APPLIED, slope),
            _ => 0.0,
        })
    }

    /// The rotor speeds applied now: the clamped command (`motor_tau = 0`) or the rotor state.
    pub(crate) fn applied_now(&self, w_cmd: &[f64; 4]) -> [f64; 4] {
        if self.motor_tau > 0.0 {
            self.w
        } else {
            // docs/model.md, Plant: rotor speeds applied = inputs clamped to [0, omega_max]
            applied_speeds(*w_cmd, self.omega_max)
        }
    }

    fn mixing(&self, w_cmd: &[f64; 4]) -> Mixing {
        // docs/model.md, Plant: rotor speeds applied = inputs clamped to [0, omega_max]
        mix(self.p.b, self.p.d, &applied_speeds(*w_cmd, self.omega_max))
    }

    /// Validity check after an internal step ending at `t`: a non-finite state, a state
    /// beyond its divergence bound, or |theta| at `max_pitch` discards the step (the layer
    /// rolls back to the last communication point, so the instance stays consistent).
    pub(crate) fn check_state(&self, t: f64) -> Result<(), ModelError> {
        use dynamics as d;
        // the path of every good step: one comparison per state, `|x_i| <= bound_i` (false for
        // NaN, and for an infinity: the bounds are finite, f64::MAX for the angles), and the
        // pitch; the loop below names what failed
        let within = self
            .x
            .iter()
            .zip(&STATE_BOUNDS)
            .fold(true, |ok, (&xi, &b)| ok & (xi.abs() <= b));
        if within && self.x[d::THETA].abs() < self.max_pitch {
            return Ok(());
        }
        for (i, &xi) in self.x.iter().enumerate() {
            let (bound, unit) = match i {
                d::X | d::Y | d::Z => (POSITION_BOUND, "m"),
                d::VX | d::VY | d::VZ => (VELOCITY_BOUND, "m/s"),
                d::PHI_DOT | d::THETA_DOT | d::PSI_DOT => (RATE_BOUND, "rad/s"),
                _ => (f64::INFINITY, "rad"),
            };
            if !xi.is_finite() {
                return Err(ModelError::discard(format!(
                    "state {} = {xi} at t = {t} s: the flight diverged",
                    STATE_NAMES[i]
                )));
            }
            if xi.abs() > bound {
                // huge values in exponent form (plain `{}` writes every digit of 1e300)
                let shown = if xi.abs() < 1e15 {
                    format!("{xi}")
                } else {
                    format!("{xi:e}")
                };
                return Err(ModelError::discard(format!(
                    "state {} = {shown} at t = {t} s exceeds the bound |{}| <= {bound} {unit}: the flight diverged",
                    STATE_NAMES[i], STATE_NAMES[i]
                )));
            }
        }
        let theta = self.x[d::THETA];
        if theta.abs() >= self.max_pitch {
            return Err(ModelError::discard(pitch_limit_message(
                theta,
                t,
                self.max_pitch,
            )));
        }
        Ok(())
    }

    /// Ground contact after an internal step ending at `t`: an inelastic landing when the
    /// vehicle is at or below the ground and not rising; lift-off when it leaves it.
    fn ground_contact(&mut self, t: f64, log: &mut Log) {
        use dynamics as d;
        if !self.p.ground_contact {
            return;
        }
        let x = &mut self.x;
        if x[d::Z] < 0.0 || (x[d::Z] <= 0.0 && x[d::VZ] <= 0.0) {
            let (z, vz) = (x[d::Z], x[d::VZ]);
            // Inelastic landing (or resting): z = 0, every velocity and angular rate 0.
            x[d::Z] = 0.0;
            for i in RATES {
                x[i] = 0.0;
            }
            if !self.on_ground {
                self.on_ground = true;
                log.event(
                    "logEvents",
                    format_args!(
                        "touchdown at t = {t} s (z = {z} m, vz = {vz} m/s): z set to 0, velocities and rates to 0"
                    ),
                );
            }
        } else if self.on_ground {
            self.on_ground = false;
            log.event(
                "logEvents",
                format_args!(
                    "lift-off at t = {t} s (z = {} m, vz = {} m/s)",
                    x[d::Z],
                    x[d::VZ]
                ),
            );
        }
    }

    /// Integrate one segment `[a, b]` (no profile jump inside) with RK4 substeps, the inputs
    /// held as `held` says.
    fn integrate_segment(
        &mut self,
        a: f64,
        b: f64,
        held: &Held,
        seg: &Segment,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        let Held { u, w_applied, wind } = held;
        let n = substeps(b - a, self.max_internal_step);
        let dt = (b - a) / n as f64;
        let lagged = self.motor_tau > 0.0;
        // docs/model.md, Rotor dynamics: exp(-dt/tau) and exp(-dt/(2 tau)), equal substeps
        let (e_half, e_full) = if lagged {
            (
                rotor::decay(0.5 * dt, self.motor_tau),
                rotor::decay(dt, self.motor_tau),
            )
        } else {
            (0.0, 0.0)
        };
        let mut u_start = if lagged {
            mix(self.p.b, self.p.d, &self.w)
        } else {
            *u
        };
        // the last sin(0.1 t) of d_x a stage computed: the next segment's start (the step's end)
        let noted = std::cell::Cell::new(None);
        for i in 0..n {
            let ti = a + i as f64 * dt;
            // Continuous profiles at each RK4 stage time, held ones constant on the segment.
            if lagged {
                // The rotor speeds at the stage times, exact (docs/model.md, Rotor dynamics).
                let w_mid = rotor::lag(&self.w, w_applied, e_half);
                let w_end = rotor::lag(&self.w, w_applied, e_full);
                let u_mid = mix(self.p.b, self.p.d, &w_mid);
                let u_end = mix(self.p.b, self.p.d, &w_end);
                self.x = rk4_step_stages(
                    &self.p,
                    [&u_start, &u_mid, &u_end],
                    &self.x,
                    ti,
                    dt,
                    wind,
                    |s| seg.at_noting(s, |t, sin| noted.set(Some((t, sin)))),
                );
                self.w = w_end;
                u_start = u_end;
            } else {
                self.x = rk4_step(&self.p, u, &self.x, ti, dt, wind, |s| {
                    seg.at_noting(s, |t, sin| noted.set(Some((t, sin))))
                });
            }
            let t_after = if i + 1 == n {
                b
            } else {
                a + (i + 1) as f64 * dt
            };
            self.check_state(t_after)?;
            self.ground_contact(t_after, log);
        }
        if let Some(note) = noted.get() {
            self.profiles.note_sin(note);
        }
        Ok(())
    }

    /// Check the parameters and start values, set the state at `t0` and write every output
    /// (initialization, shared by Co-Simulation and Model Exchange: it also sets the Model
    /// Exchange bookkeeping, `me_segment_start = t0` and `sensor_k = 0` (sample 0 is taken
    /// here), and writes the rotor locals).
    pub(crate) fn start(
        &mut self,
        v: &mut Values,
        t0: f64,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        if !t0.is_finite() {
            return Err(ModelError::error(format!(
                "start time t0 = {t0} must be finite"
            )));
        }
        let s = PlantParameters::read(v)?;
        let x = s.x0;
        let max_pitch = s.max_pitch;
        if x[dynamics::THETA].abs() >= max_pitch {
            return Err(ModelError::error(format!(
                "theta0 = {} rad must satisfy |theta0| < max_pitch = {max_pitch} rad",
                x[dynamics::THETA]
            )));
        }
        if s.p.ground_contact && x[dynamics::Z] < 0.0 {
            return Err(ModelError::error(format!(
                "z0 = {} must be >= 0 when ground_contact is true (the ground is at z = 0)",
                x[dynamics::Z]
            )));
        }
        let on_ground = s.p.ground_contact && x[dynamics::Z] <= 0.0 && x[dynamics::VZ] <= 0.0;
        let (w_cmd, _) = read_inputs(v)?;
        *self = Plant::with_parameters(&s, x, on_ground, t0);
        // docs/model.md, Rotor dynamics: the rotors start at the clamped command of initialization
        self.w = applied_speeds(w_cmd, self.omega_max);
        hover_check(&s, log);
        self.write_state_outputs(v);
        self.write_input_outputs(v, t0)
    }

    /// One communication step from `t` to `t + h` with the inputs held, leaving every output
    /// at `t + h`.
    pub(crate) fn step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        if !(t.is_finite() && h.is_finite() && h >= 0.0) {
            return Err(ModelError::error(format!(
                "step from t = {t} s of size h = {h} s: t must be finite and h finite and >= 0"
            )));
        }
        let (w_cmd, ext) = read_inputs(v)?;
        let gains = read_gains(v)?;
        let wind = read_wind(v)?;
        let needed = h / self.max_internal_step;
        if needed > MAX_INTERNAL_STEPS as f64 {
            return Err(ModelError::error(format!(
                "communication step h = {h} s needs {needed:.0} internal steps of \
                 max_internal_step = {} s, more than the limit of {MAX_INTERNAL_STEPS}: \
                 increase max_internal_step or take smaller communication steps",
                self.max_internal_step
            )));
        }
        // Inputs held over the step (zero-order hold).
        self.clamp.record(t, &w_cmd, self.omega_max, log);
        let u = self.mixing(&w_cmd);
        let w_applied = applied_speeds(w_cmd, self.omega_max);
        let t_end = t + h;
        let mut a = t;
        // Split the step at every profile jump inside it.
        while a < t_end {
            // (the segment first: next_jump of its start is then the one it found)
            let seg = self.profiles.segment(a, &gains, &ext);
            let nj = self.profiles.next_jump(a);
            let b = if nj >= t_end - time_tol(t_end) || nj <= a {
                t_end
            } else {
                nj
            };
            let held = Held { u, w_applied, wind };
            self.integrate_segment(a, b, &held, &seg, log)?;
            a = b;
        }
        if self.motor_tau == 0.0 {
            self.w = w_applied;
        }
        // A new communication point: new sensor noise, outputs at t + h.
        self.sensor.draw();
        self.write_state_outputs(v);
        // the inputs are those read at the start: the step writes outputs only, of the speeds
        // applied now (applied_now: the rotor state with a lag, else the clamped command the
        // step held, whose mixing it has)
        let (w_now, u_now) = if self.motor_tau > 0.0 {
            (self.w, mix(self.p.b, self.p.d, &self.w))
        } else {
            (w_applied, u)
        };
        self.write_input_outputs_mixed(v, t_end, t_end, &w_now, &u_now, &ext, &gains);
        // the next step's segment starts here (the derivatives read at this point)
        self.me_segment_start = t_end;
        Ok(())
    }
}

/// The message of a pitch at the validity limit `max_pitch` (Co-Simulation's discard, Model
/// Exchange's termination).
pub(crate) fn pitch_limit_message(theta: f64, t: f64, max_pitch: f64) -> String {
    format!(
        "state theta = {theta} rad at t = {t} s reached |theta| >= max_pitch = {max_pitch} rad: \
         beyond the validity of the Euler-angle model (gimbal lock at pi/2)"
    )
}

/// The warning of initialization when `omega_max` cannot lift the vehicle:
/// `4 b omega_max^2 < m g` (docs/model.md "Rotor dynamics").
fn hover_check(s: &PlantParameters, log: &mut Log) {
    let p = &s.p;
    let (thrust, weight) = (4.0 * p.b * s.omega_max * s.omega_max, p.m * p.g);
    if thrust < weight {
        log.warning(format_args!(
            "omega_max = {} rad/s cannot produce hover thrust: hover needs sqrt(m g / (4 b)) = {} rad/s \
             (mass = {} kg, g = {} m/s2, thrust_coeff = {} N.s2; 4 b omega_max^2 = {thrust} N < m g = {weight} N)",
            s.omega_max,
            (weight / (4.0 * p.b)).sqrt(),
            p.m,
            p.g,
            p.b
        ));
    }
}
