//! The sampled-data loop: what `do_step` does (sample the inputs, run the blocks over
//! internal steps, compute the command, write the outputs).
//!
//! # Timing
//!
//! Outputs change only in `do_step` (no direct feedthrough). The inputs set before
//! `do_step(t, h)` are taken as the sample at the end of the step, `t + h` (in a
//! Gauss-Seidel master that runs the plant first this is exact; a Jacobi master hands the
//! sample at `t`, a one-step delay). Over the step the observers and filters take internal
//! steps of at most `max_internal_step`, with the measurement interpolated linearly between
//! the previous and the current sample and the rotor command held. After the step every
//! output describes `t + h`: the command for `[t + h, t + 2h)` computed from the state at
//! `t + h`.
//!
//! Each HGO runs over a communication step with the `eps` its noise estimate set at the step's
//! start (adaptive_eps.rs). The start happens on the first measurement received: at
//! initialization, or at the first `do_step` when initialization saw only the start values
//! (startup.rs).

use std::sync::Arc;

use fmi_cs::{Log, Model, ModelError, Values};
use serde::{Deserialize, Serialize};

use crate::adaptive_eps::{NoiseEps, PhiCache};
use crate::backstepping::{self, LawInputs};
use crate::channel::{Channel, PHI, PSI, THETA, X, Y, Z};
use crate::coupling::{self, AttitudeCommand};
use crate::disturbance_observer::Do;
use crate::dsc::Dsc;
use crate::hgo::Hgo;
use crate::levant::Levant;
use crate::mixing::{self, Inputs, SaturationWarner};
use crate::params::{ControlLaw, Params};
use crate::pid;
use crate::reference::{self, ReferenceKind};
use crate::startup;
use crate::variables::{vr, VARIABLES};

/// A communication step needing more internal steps than this is refused.
pub const MAX_INTERNAL_STEPS: f64 = 1e7;

const MEAS: [u32; 6] = [
    vr::meas_phi,
    vr::meas_theta,
    vr::meas_psi,
    vr::meas_x,
    vr::meas_y,
    vr::meas_z,
];
const RATE: [u32; 6] = [
    vr::phi_dot,
    vr::theta_dot,
    vr::psi_dot,
    vr::vx,
    vr::vy,
    vr::vz,
];
const HAT_A: [u32; 6] = [
    vr::phi_hat,
    vr::theta_hat,
    vr::psi_hat,
    vr::x_hat,
    vr::y_hat,
    vr::z_hat,
];
const HAT_R: [u32; 6] = [
    vr::phi_dot_hat,
    vr::theta_dot_hat,
    vr::psi_dot_hat,
    vr::vx_hat,
    vr::vy_hat,
    vr::vz_hat,
];
const EXT: [u32; 4] = [vr::x_ref, vr::y_ref, vr::z_ref, vr::psi_ref];

/// The controller model.
#[derive(Debug, Serialize, Deserialize)]
pub struct Controller {
    /// The parameters, fixed from initialization on: shared, so that the layer's backup
    /// before every step (`clone_from`) counts a reference instead of copying them.
    #[serde(with = "shared_params")]
    par: Option<Arc<Params>>,
    ch: [Channel; 6],
    /// Measurement sample of the last communication point (channel order).
    y_prev: [f64; 6],
    /// Rate inputs of the last communication point (channel order).
    rate_prev: [f64; 6],
    /// External reference inputs of the last communication point.
    ext_prev: [f64; 4],
    /// Rotor speeds commanded (applied by the plant over the coming step).
    omega: [f64; 4],
    /// The inputs those rotor speeds produce (what the observers use).
    applied: Inputs,
    /// `Omega_r = w1 - w2 + w3 - w4` of the command.
    omega_r: f64,
    /// References of the roll, pitch, yaw command filters (`phi_des, theta_des, psi_des`).
    att_ref: [f64; 3],
    /// The coupling's last output.
    cmd: AttitudeCommand,
    /// Raw reference at the output's time `[x, y, z, psi]`.
    ref_now: [f64; 4],
    saturated: bool,
    warner: SaturationWarner,
    /// No measurement came in initialization mode: start on the first `do_step`'s sample
    /// (startup.rs).
    pending_start: bool,
    /// `hgo::transition` of every channel for the `(hs, eps)` it was computed for (a cache:
    /// not part of the FMU state).
    #[serde(skip)]
    phi_cache: PhiCache,
    /// The DSC and DO decays of the internal step in use (a cache: not part of the FMU state).
    #[serde(skip)]
    decays: Decays,
    /// The helix, `tan(tilt_max)` and `sincos(psi_des)` of their last arguments (a cache: not
    /// part of the FMU state).
    #[serde(skip)]
    repeats: Repeats,
}

impl Clone for Controller {
    fn clone(&self) -> Self {
        let mut c = Controller::uninitialized();
        c.clone_from(self);
        c
    }

    /// Field by field, in place (the layer's backup before every step): the parameters are
    /// shared, not copied, and with the same parameters the caches are left as they are (each
    /// is keyed by the step and `eps` it was computed for with these parameters, so either
    /// copy gives the same numbers; they are not part of the FMU state, see the serde
    /// attributes). Other parameters bring their own caches. The destructuring names every
    /// field: a new one does not compile until it is copied here.
    fn clone_from(&mut self, source: &Self) {
        let Controller {
            par,
            ch,
            y_prev,
            rate_prev,
            ext_prev,
            omega,
            applied,
            omega_r,
            att_ref,
            cmd,
            ref_now,
            saturated,
            warner,
            pending_start,
            phi_cache,
            decays,
            repeats,
        } = source;
        let same = match (&self.par, par) {
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            (None, None) => true,
            _ => false,
        };
        if !same {
            self.par.clone_from(par);
            self.phi_cache = *phi_cache;
            self.decays = *decays;
            self.repeats = *repeats;
        }
        self.ch = *ch;
        self.y_prev = *y_prev;
        self.rate_prev = *rate_prev;
        self.ext_prev = *ext_prev;
        self.omega = *omega;
        self.applied = *applied;
        self.omega_r = *omega_r;
        self.att_ref = *att_ref;
        self.cmd = *cmd;
        self.ref_now = *ref_now;
        self.saturated = *saturated;
        self.warner = *warner;
        self.pending_start = *pending_start;
    }
}

/// `exp(-hs / tau)` of the DSC filters and `exp(-lambda_i hs)` of the disturbance observers
/// for the `(hs, tau, lambda)` they were computed for: the same every step of a run, so
/// computed once (recomputed when the key changes, and after a state restore).
#[derive(Clone, Copy, Debug)]
struct Decays {
    key: (f64, f64, [f64; 6]),
    /// `exp(-hs / tau)` (docs/model.md step 3).
    dsc: f64,
    /// `exp(-lambda_i hs)` (docs/model.md step 6).
    dob: [f64; 6],
}

impl Default for Decays {
    fn default() -> Self {
        Decays {
            key: (f64::NAN, f64::NAN, [f64::NAN; 6]),
            dsc: f64::NAN,
            dob: [f64::NAN; 6],
        }
    }
}

impl Decays {
    /// The decays for the internal step `hs` and the parameters `tau`, `lambda`.
    #[inline]
    fn get(&mut self, hs: f64, tau: f64, lambda: &[f64; 6]) -> (f64, [f64; 6]) {
        if self.key != (hs, tau, *lambda) {
            self.dsc = Dsc::decay(hs, tau);
            self.dob = std::array::from_fn(|i| Do::decay(lambda[i], hs));
            self.key = (hs, tau, *lambda);
        }
        (self.dsc, self.dob)
    }
}

/// What a step computes twice of the same arguments, kept from the last time: the paper's
/// helix at `t` (the last internal step's `t1` is the output's `t + h`), and of the coupling
/// `tan(tilt_max)` (a parameter) and `sincos(psi_des)` (constant on the helix and in hover).
/// Keyed by the bits of the arguments (NaN keys at the start match nothing), so a value taken
/// from here is the one the function gives.
#[derive(Clone, Copy, Debug)]
struct Repeats {
    helix_key: (u64, u64),
    helix: [f64; 4],
    tan_key: u64,
    tan: f64,
    sincos_key: u64,
    sincos: (f64, f64),
}

impl Default for Repeats {
    fn default() -> Self {
        let nan = f64::NAN.to_bits();
        Repeats {
            helix_key: (nan, nan),
            helix: [f64::NAN; 4],
            tan_key: nan,
            tan: f64::NAN,
            sincos_key: nan,
            sincos: (f64::NAN, f64::NAN),
        }
    }
}

impl Repeats {
    /// `reference::paper_helix(t, psi)`.
    #[inline]
    fn helix(&mut self, t: f64, psi: f64) -> [f64; 4] {
        let key = (t.to_bits(), psi.to_bits());
        if self.helix_key != key {
            self.helix = reference::paper_helix(t, psi);
            self.helix_key = key;
        }
        self.helix
    }

    /// `libm::sincos(psi)`.
    #[inline]
    fn sincos(&mut self, psi: f64) -> (f64, f64) {
        if self.sincos_key != psi.to_bits() {
            self.sincos = libm::sincos(psi);
            self.sincos_key = psi.to_bits();
        }
        self.sincos
    }

    /// `libm::tan(tilt_max)`.
    #[inline]
    fn tan(&mut self, tilt_max: f64) -> f64 {
        if self.tan_key != tilt_max.to_bits() {
            self.tan = libm::tan(tilt_max);
            self.tan_key = tilt_max.to_bits();
        }
        self.tan
    }
}

impl Controller {
    /// The controller before initialization (no parameters yet).
    pub(crate) fn uninitialized() -> Self {
        Controller {
            par: None,
            ch: [Channel::default(); 6],
            y_prev: [0.0; 6],
            rate_prev: [0.0; 6],
            ext_prev: [0.0; 4],
            omega: [0.0; 4],
            applied: Inputs::default(),
            omega_r: 0.0,
            att_ref: [0.0; 3],
            cmd: AttitudeCommand::default(),
            ref_now: [0.0; 4],
            saturated: false,
            warner: SaturationWarner::default(),
            pending_start: false,
            phi_cache: PhiCache::default(),
            decays: Decays::default(),
            repeats: Repeats::default(),
        }
    }

    /// Start at `t0` with parameters `p` (read and checked): the observers on the sampled
    /// measurement, the filters on the reference, and the first command and outputs.
    pub(crate) fn start(
        &mut self,
        p: Params,
        v: &mut Values,
        t0: f64,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        self.par = Some(Arc::new(p));
        let y: [f64; 6] = std::array::from_fn(|i| v.real(MEAS[i]));
        let rate: [f64; 6] = std::array::from_fn(|i| v.real(RATE[i]));
        self.start_observers(&y, &rate);
        self.ext_prev = std::array::from_fn(|i| v.real(EXT[i]));
        // hover command as the "last applied" input before the first computation
        let hover_sq = p.mass * p.g / (4.0 * p.thrust_coeff);
        let w0 = hover_sq.sqrt().clamp(p.omega_min, p.omega_max);
        let (applied, omega_r) = mixing::forward(&[w0; 4], p.thrust_coeff, p.torque_coeff);
        self.applied = applied;
        self.omega_r = omega_r;
        let start: [f64; 6] =
            std::array::from_fn(|i| VARIABLES[MEAS[i] as usize].start.unwrap_or(0.0));
        if startup::received(&y, &start) {
            return self.compute(&p, v, t0, 0.0, true, log);
        }
        // no sample yet (startup.rs): outputs from the start values, quietly, and hover
        self.pending_start = true;
        self.compute(
            &p,
            v,
            t0,
            0.0,
            true,
            &mut Log::silent(<Self as Model>::INFO.log_categories),
        )?;
        self.warner = SaturationWarner::default();
        self.omega = [w0; 4];
        self.applied = applied;
        self.omega_r = omega_r;
        self.saturated = false;
        self.write_outputs(v);
        Ok(())
    }

    /// Start the observers on the measurement `y` and the rate inputs `rate` (channel order).
    fn start_observers(&mut self, y: &[f64; 6], rate: &[f64; 6]) {
        let p = self.shared_par();
        for i in 0..6 {
            // The HGO starts on the measurement at rest; state feedback reads the rate input.
            let r = if p.use_state_observer { 0.0 } else { rate[i] };
            let c = &mut self.ch[i];
            c.a = y[i];
            c.r = r;
            c.hgo = Hgo::start(y[i], r);
            // the noise estimate starts on the sample, eps at its start value (adaptive_eps.rs)
            c.noise = NoiseEps::start(y[i], p.hgo_c(i), p.eps[i]);
            // d_hat(0) = 0
            c.dob = Do::start(0.0, p.lambda[i], r);
        }
        self.y_prev = *y;
        self.rate_prev = *rate;
    }

    /// One communication step from `t` to `t + h`: take the inputs as the sample at `t + h`,
    /// run the observers and filters over internal steps with the sample interpolated, then
    /// compute the command and write every output for `t + h`.
    pub(crate) fn step(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        let p = self.shared_par();
        if h <= 0.0 || h.is_nan() {
            return Err(ModelError::error(format!(
                "communication step {h} must be positive"
            )));
        }
        let n = ceil_at_least_one((h / p.max_internal_step) * (1.0 - 1e-12));
        if n > MAX_INTERNAL_STEPS {
            return Err(ModelError::error(format!(
                "communication step {h} s needs {n:.0} internal steps of max_internal_step = {} s \
                 (limit {MAX_INTERNAL_STEPS:.0}): take smaller communication steps or raise max_internal_step",
                p.max_internal_step
            )));
        }
        let hs = h / n;
        let n = n as usize;
        // every input lies in meas_x..=psi_ref: one bounds check for them all
        let inputs = v.span(vr::meas_x, vr::psi_ref);
        let y_cur: [f64; 6] = std::array::from_fn(|i| inputs.real(MEAS[i]));
        let rate_cur: [f64; 6] = std::array::from_fn(|i| inputs.real(RATE[i]));
        let ext_cur: [f64; 4] = std::array::from_fn(|i| inputs.real(EXT[i]));
        let mut missed = None;
        if self.pending_start {
            // the first sample (startup.rs): start as initialization does, with what the
            // plant was given (hover) as the applied input
            self.pending_start = false;
            let (applied, omega_r) = (self.applied, self.omega_r);
            self.start_observers(&y_cur, &rate_cur);
            self.ext_prev = ext_cur;
            self.compute(&p, v, t, 0.0, true, log)?;
            missed = Some(startup::difference(&self.applied, &applied));
            self.applied = applied;
            self.omega_r = omega_r;
        }
        // exp(A hs) of every channel's HGO at the eps in use (adaptive_eps.rs)
        for i in 0..6 {
            let eps = self.ch[i].noise.eps;
            self.phi_cache.update(i, p.beta1[i], p.beta2[i], eps, hs);
        }
        let phi_m = self.phi_cache.phi();
        // exp(-hs/tau) of the DSC filters, exp(-lambda hs) of the DOs
        let (e_dsc, e_dob) = self.decays.get(hs, p.tau, &p.lambda);
        for j in 0..n {
            let (s0, s1) = (j as f64 / n as f64, (j + 1) as f64 / n as f64);
            let sm = 0.5 * (s0 + s1);
            let t1 = t + (j + 1) as f64 * hs;
            // model terms at the start of the internal step, measured angles at its middle
            let ang = [
                lerp(self.y_prev[PHI], y_cur[PHI], sm),
                lerp(self.y_prev[THETA], y_cur[THETA], sm),
                lerp(self.y_prev[PSI], y_cur[PSI], sm),
            ];
            let forcing = self.forcing(&ang);
            let nu: [f64; 6] = std::array::from_fn(|i| {
                let c = &self.ch[i];
                backstepping::nu(p.p[i], backstepping::xi1(c.a, c.cf.z1), c.cf.z2)
            });
            for (i, c) in self.ch.iter_mut().enumerate() {
                let r_old = c.r;
                let (y0, y1) = (
                    lerp(self.y_prev[i], y_cur[i], s0),
                    lerp(self.y_prev[i], y_cur[i], s1),
                );
                if p.use_state_observer {
                    // HGO, exact step with first-order hold of y (docs/model.md step 7, hgo.rs)
                    let w = forcing[i]
                        + if p.hgo_uses_d_hat {
                            c.dob.d_hat(p.lambda[i], r_old)
                        } else {
                            0.0
                        };
                    c.noise.accumulate(w);
                    c.hgo.step(
                        &phi_m[i],
                        p.beta1[i],
                        p.beta2[i],
                        c.noise.eps,
                        hs,
                        y0,
                        y1,
                        w,
                    );
                    c.a = c.hgo.a_hat;
                    c.r = c.hgo.r_hat;
                } else {
                    // state feedback: measured position/angle and the rate input
                    c.a = y1;
                    c.r = lerp(self.rate_prev[i], rate_cur[i], s1);
                }
                // DO, exact step (docs/model.md step 6, disturbance_observer.rs)
                c.dob
                    .step_decayed(p.lambda[i], hs, e_dob[i], r_old, c.r, forcing[i]);
                // DSC filter, exact ZOH step (docs/model.md step 3)
                c.dsc.step_decayed(nu[i], e_dsc);
            }
            // command filters (docs/model.md step 1): positions and yaw on the raw reference at
            // t1, roll and pitch on the coupling's last phi_des, theta_des (held)
            let ext: [f64; 4] = std::array::from_fn(|i| lerp(self.ext_prev[i], ext_cur[i], s1));
            let rf = Self::reference_at(&p, t1, &ext, &mut self.repeats);
            let refs = [self.att_ref[0], self.att_ref[1], rf[3], rf[0], rf[1], rf[2]];
            for (i, c) in self.ch.iter_mut().enumerate() {
                c.cf.step(refs[i], hs, p.m1[i], p.m2[i]);
            }
        }
        // noise estimate and eps of the next step (adaptive_eps.rs)
        for (i, c) in self.ch.iter_mut().enumerate() {
            c.noise
                .sample(y_cur[i], h, p.hgo_noise_tau, p.hgo_c(i), p.eps[i]);
        }
        self.y_prev = y_cur;
        self.rate_prev = rate_cur;
        self.ext_prev = ext_cur;
        self.compute(&p, v, t + h, h, false, log)?;
        if let Some(d) = missed {
            // deliver the first step's missed command one step late (startup.rs)
            let p = self.par();
            let want = startup::sum(&self.applied, &d);
            let w_sq = mixing::invert(&want, p.thrust_coeff, p.torque_coeff);
            let (omega, saturated) = mixing::rotor_speeds(&w_sq, p.omega_min, p.omega_max);
            let (applied, omega_r) = mixing::forward(&omega, p.thrust_coeff, p.torque_coeff);
            self.omega = omega;
            self.applied = applied;
            self.omega_r = omega_r;
            self.saturated = saturated;
            self.write_outputs(v);
        }
        Ok(())
    }

    fn par(&self) -> &Params {
        self.par.as_ref().expect("initialized")
    }

    /// The parameters, held apart from `self` (a reference counted, not a copy).
    fn shared_par(&self) -> Arc<Params> {
        Arc::clone(self.par.as_ref().expect("initialized"))
    }

    /// The channel states (for tests and diagnostics).
    pub fn channels(&self) -> &[Channel; 6] {
        &self.ch
    }

    /// Raw reference `[x, y, z, psi]` at time `t`, with `ext` the external inputs there.
    fn reference_at(par: &Params, t: f64, ext: &[f64; 4], repeats: &mut Repeats) -> [f64; 4] {
        match par.reference {
            ReferenceKind::PaperHelix => repeats.helix(t, par.psi_helix),
            ReferenceKind::External => *ext,
            ReferenceKind::Hover => [par.hover[0], par.hover[1], par.hover[2], par.psi_helix],
        }
    }

    /// The observers' model term `F = f(x_hat) + g u` of every channel, with the measured
    /// angles `ang` (for the thrust direction) and the applied command.
    fn forcing(&self, ang: &[f64; 3]) -> [f64; 6] {
        let p = self.par();
        let f = self.drift();
        let ga = p.g_att();
        // position: f_4(x_hat, U_p) = thrust acceleration at the measured attitude (docs/model.md,
        // the paper's sin x1 sin x5 reading) plus the nominal drag -A/m v_hat
        let acc =
            coupling::thrust_acceleration(ang[0], ang[1], ang[2], self.applied.u_p, p.mass, p.g);
        [
            f[PHI] + ga[0] * self.applied.u_phi,
            f[THETA] + ga[1] * self.applied.u_theta,
            f[PSI] + ga[2] * self.applied.u_psi,
            f[X] + acc[0],
            f[Y] + acc[1],
            f[Z] + acc[2],
        ]
    }

    /// The nominal drift `f(x_hat)` of every channel (docs/model.md "Controller"): the attitude
    /// drifts, and for x, y, z the nominal drag `-A/m v_hat` (with `model_drag`; the position
    /// laws' input is the virtual acceleration, the observers add the thrust's, see
    /// [`Self::forcing`]).
    fn drift(&self) -> [f64; 6] {
        let p = self.par();
        let c = &self.ch;
        let (pd, td, sd) = (c[PHI].r, c[THETA].r, c[PSI].r);
        let jr_or = p.rotor_inertia * self.omega_r;
        let drag = |i: usize| {
            if p.model_drag {
                -p.drag[i] / p.mass * c[X + i].r
            } else {
                0.0
            }
        };
        [
            // roll:  f = ((Iy - Iz) theta_dot psi_dot + Jr Omega_r theta_dot) / Ix   (docs/model.md)
            ((p.iy - p.iz) * td * sd + jr_or * td) / p.ix,
            // pitch: f = ((Iz - Ix) phi_dot psi_dot - Jr Omega_r phi_dot) / Iy      (docs/model.md)
            ((p.iz - p.ix) * pd * sd - jr_or * pd) / p.iy,
            // yaw:   f = (Ix - Iy) phi_dot theta_dot / Iz                            (docs/model.md)
            (p.ix - p.iy) * pd * td / p.iz,
            drag(0),
            drag(1),
            drag(2),
        ]
    }

    /// The control of channel `i` (input gain `g`), for the law in use; `h` the communication
    /// step (PID integral), `first` at initialization (filters start on the reference).
    #[inline(always)]
    fn channel_law(
        &mut self,
        i: usize,
        reference: f64,
        f: f64,
        g: f64,
        h: f64,
        first: bool,
    ) -> f64 {
        let Controller { par, ch, .. } = self;
        let p = par.as_ref().expect("initialized");
        let c = &mut ch[i];
        if first {
            // docs/model.md "Reference": z1(0) = r(0), z2(0) = 0
            c.cf = Levant::on_reference(reference);
        }
        // xi1 = a_hat - z1, nu = -p xi1 + z2            (docs/model.md step 2)
        let xi1 = backstepping::xi1(c.a, c.cf.z1);
        let nu = backstepping::nu(p.p[i], xi1, c.cf.z2);
        if first {
            // s(0) = nu(0)                                 (docs/model.md step 3)
            c.dsc = Dsc::start(nu);
        }
        match p.control_law {
            ControlLaw::Backstepping => {
                let d_hat = if p.use_disturbance_observer {
                    c.dob.d_hat(p.lambda[i], c.r)
                } else {
                    0.0
                };
                // u = (1/g)(-f - d_hat + (nu - s)/tau - k xi2 - xi1)   (docs/model.md step 5)
                backstepping::control(&LawInputs {
                    xi1,
                    // xi2 = r_hat - s                       (docs/model.md step 4)
                    xi2: backstepping::xi2(c.r, c.dsc.s),
                    s_dot: c.dsc.rate(nu, p.tau),
                    f,
                    g,
                    d_hat,
                    k: p.k[i],
                })
            }
            ControlLaw::Pid => {
                let e = c.cf.z1 - c.a;
                let limit = if i >= X {
                    pid::I_LIMIT_POSITION
                } else {
                    pid::I_LIMIT_ATTITUDE
                };
                if !first {
                    c.pid.integrate(p.ki[i], e, h, limit);
                }
                c.pid.output(p.kp[i], p.ki[i], p.kd[i], e, c.cf.z2 - c.r) / g
            }
        }
    }

    /// The control at time `t` from the current state, and the outputs (`p`: the instance's
    /// parameters, `self.par`).
    fn compute(
        &mut self,
        p: &Params,
        v: &mut Values,
        t: f64,
        h: f64,
        first: bool,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        let inputs = v.span(vr::x_ref, vr::psi_ref);
        let ext: [f64; 4] = std::array::from_fn(|i| inputs.real(EXT[i]));
        let rf = Self::reference_at(p, t, &ext, &mut self.repeats);
        let f = self.drift();
        // position channels: virtual accelerations U_x, U_y, U_z (g = 1)
        let u_x = self.channel_law(X, rf[0], f[X], 1.0, h, first);
        let u_y = self.channel_law(Y, rf[1], f[Y], 1.0, h, first);
        let u_z = self.channel_law(Z, rf[2], f[Z], 1.0, h, first);
        // coupling (paper eq:Pos_U1) with the yaw reference as psi_des
        let tan_tilt_max = self.repeats.tan(p.tilt_max);
        let sincos_psi = self.repeats.sincos(rf[3]);
        let cmd = coupling::couple_tan(
            u_x,
            u_y,
            u_z,
            sincos_psi,
            p.mass,
            p.g,
            &p.coupling_limits(),
            tan_tilt_max,
        );
        self.att_ref = [cmd.phi_des, cmd.theta_des, rf[3]];
        let ga = p.g_att();
        let u_phi = self.channel_law(PHI, self.att_ref[0], f[PHI], ga[0], h, first);
        let u_theta = self.channel_law(THETA, self.att_ref[1], f[THETA], ga[1], h, first);
        let u_psi = self.channel_law(PSI, self.att_ref[2], f[PSI], ga[2], h, first);
        // mixing inversion and rotor limits (mixing.rs)
        let want = Inputs {
            u_p: cmd.u_p,
            u_phi,
            u_theta,
            u_psi,
        };
        let w_sq = mixing::invert(&want, p.thrust_coeff, p.torque_coeff);
        let (omega, saturated) = mixing::rotor_speeds(&w_sq, p.omega_min, p.omega_max);
        if !omega.iter().all(|w| w.is_finite()) {
            return Err(ModelError::discard(format!(
                "t = {t}: non-finite rotor command {omega:?}"
            )));
        }
        self.warner
            .record(t, saturated, &w_sq, p.omega_min, p.omega_max, log);
        // what the plant will apply: the observers use it (docs/model.md "Numerics")
        let (applied, omega_r) = mixing::forward(&omega, p.thrust_coeff, p.torque_coeff);
        self.omega = omega;
        self.applied = applied;
        self.omega_r = omega_r;
        self.saturated = saturated;
        self.cmd = cmd;
        self.ref_now = rf;
        self.write_outputs(v);
        Ok(())
    }

    fn write_outputs(&self, v: &mut Values) {
        let p = self.par();
        // every output lies in omega1..=sigma_hat_z: one bounds check for them all
        let mut v = v.window(vr::omega1, vr::sigma_hat_z);
        for (i, w) in self.omega.iter().enumerate() {
            v.set_real(vr::omega1 + i as u32, *w);
        }
        v.set_real(vr::U_p, self.applied.u_p);
        v.set_real(vr::U_phi, self.applied.u_phi);
        v.set_real(vr::U_theta, self.applied.u_theta);
        v.set_real(vr::U_psi, self.applied.u_psi);
        v.set_real(vr::U_x, self.cmd.u_x);
        v.set_real(vr::U_y, self.cmd.u_y);
        v.set_real(vr::U_z, self.cmd.u_z);
        v.set_real(vr::phi_des, self.att_ref[0]);
        v.set_real(vr::theta_des, self.att_ref[1]);
        v.set_real(vr::psi_des, self.att_ref[2]);
        v.set_real(vr::ref_x, self.ref_now[0]);
        v.set_real(vr::ref_y, self.ref_now[1]);
        v.set_real(vr::ref_z, self.ref_now[2]);
        for (i, c) in self.ch.iter().enumerate() {
            v.set_real(HAT_A[i], c.a);
            v.set_real(HAT_R[i], c.r);
            v.set_real(vr::d_hat_phi + i as u32, c.dob.d_hat(p.lambda[i], c.r));
            v.set_real(vr::z1_phi + i as u32, c.cf.z1);
            v.set_real(vr::z2_phi + i as u32, c.cf.z2);
            v.set_real(vr::eps_hat_phi + i as u32, c.noise.eps);
            v.set_real(vr::sigma_hat_phi + i as u32, c.noise.sigma());
        }
        v.set_bool(vr::rotor_saturated, self.saturated);
    }
}

/// `x.ceil().max(1.0)` (a step count), below `2^53` by the integer below (exact there; no
/// call of ceil).
#[inline]
fn ceil_at_least_one(x: f64) -> f64 {
    if x > 0.0 && x < 9_007_199_254_740_992.0 {
        let k = x as u64 as f64;
        (if k < x { k + 1.0 } else { k }).max(1.0)
    } else {
        x.ceil().max(1.0)
    }
}

/// Linear interpolation between the previous and the current sample.
#[inline]
fn lerp(a: f64, b: f64, s: f64) -> f64 {
    a + (b - a) * s
}

/// serde for the shared parameters: serialized as the parameters themselves (the FMU state's
/// bytes do not change), deserialized into a new `Arc`.
mod shared_params {
    use std::sync::Arc;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::params::Params;

    pub fn serialize<S: Serializer>(p: &Option<Arc<Params>>, s: S) -> Result<S::Ok, S::Error> {
        p.as_deref().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Arc<Params>>, D::Error> {
        Ok(Option::<Params>::deserialize(d)?.map(Arc::new))
    }
}
