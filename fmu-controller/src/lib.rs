//! QuadrotorController: the paper's command-filtered backstepping controller with a
//! disturbance observer and a high-gain observer, for all six channels, plus the ablations
//! (DO off, state feedback) and a cascaded PID baseline.
//!
//! The spec is `shared/design/model.md` ("Controller", "Coupling", "Gains", "Numerics");
//! each block of the paper is one module, and each equation carries a comment naming its
//! model.md step or paper equation.
//!
//! # Timing (sampled-data controller)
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
//! Channels are indexed `PHI THETA PSI X Y Z` (the paper's pairs `x1..x12`).

pub mod adaptive_eps;
pub mod backstepping;
pub mod coupling;
pub mod disturbance_observer;
pub mod dsc;
pub mod hgo;
pub mod levant;
pub mod mixing;
pub mod pid;
pub mod presets;
pub mod reference;
pub mod startup;
pub mod variables;

use fmi2_cs::{EnumType, Log, Model, ModelError, ModelInfo, Values, Var};
use serde::{Deserialize, Serialize};

use adaptive_eps::{NoiseEps, PhiCache};
use backstepping::LawInputs;
use coupling::{AttitudeCommand, CouplingLimits};
use disturbance_observer::Do;
use dsc::Dsc;
use hgo::Hgo;
use levant::Levant;
use mixing::{Inputs, SaturationWarner};
use pid::Pid;
pub use presets::preset;
use reference::ReferenceKind;
pub use variables::{vr, VARIABLES};

/// The closed loop's wiring (interface.md): the controller inputs fed by the plant outputs of
/// the same names, in the order measured position and attitude, then the true rates.
pub const FROM_PLANT: [&str; 12] = [
    "meas_x",
    "meas_y",
    "meas_z",
    "meas_phi",
    "meas_theta",
    "meas_psi",
    "vx",
    "vy",
    "vz",
    "phi_dot",
    "theta_dot",
    "psi_dot",
];
/// The controller outputs that feed the plant inputs of the same names.
pub const TO_PLANT: [&str; 4] = ["omega1", "omega2", "omega3", "omega4"];

/// Roll channel index.
pub const PHI: usize = 0;
/// Pitch channel index.
pub const THETA: usize = 1;
/// Yaw channel index.
pub const PSI: usize = 2;
/// x channel index.
pub const X: usize = 3;
/// y channel index.
pub const Y: usize = 4;
/// z channel index.
pub const Z: usize = 5;

/// A communication step needing more internal steps than this is refused.
pub const MAX_INTERNAL_STEPS: f64 = 1e7;

/// Channel suffixes, in channel order.
pub const CHANNELS: [&str; 6] = ["phi", "theta", "psi", "x", "y", "z"];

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

/// Which control law runs (`control_law` parameter).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControlLaw {
    #[default]
    Backstepping = 1,
    Pid = 2,
}

/// The parameters, read and validated at initialization (all are `fixed`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Params {
    pub use_disturbance_observer: bool,
    pub use_state_observer: bool,
    pub control_law: ControlLaw,
    pub reference: ReferenceKind,
    pub model_drag: bool,
    pub hgo_uses_d_hat: bool,
    pub psi_helix: f64,
    pub hover: [f64; 3],
    pub p: [f64; 6],
    pub k: [f64; 6],
    pub beta1: [f64; 6],
    pub beta2: [f64; 6],
    pub eps: [f64; 6],
    pub m1: [f64; 6],
    pub m2: [f64; 6],
    pub lambda: [f64; 6],
    pub tau: f64,
    pub mass: f64,
    pub arm_length: f64,
    pub thrust_coeff: f64,
    pub torque_coeff: f64,
    pub rotor_inertia: f64,
    pub ix: f64,
    pub iy: f64,
    pub iz: f64,
    /// Drag coefficients `Ax, Ay, Az`.
    pub drag: [f64; 3],
    pub g: f64,
    pub omega_min: f64,
    pub omega_max: f64,
    pub tilt_max: f64,
    pub accel_z_min: f64,
    pub accel_z_max: f64,
    pub max_internal_step: f64,
    pub kp: [f64; 6],
    pub ki: [f64; 6],
    pub kd: [f64; 6],
    /// Adaptive HGO (adaptive_eps.rs): gains of the position and attitude channels, filter
    /// time constant.
    pub hgo_c_pos: f64,
    pub hgo_c_att: f64,
    pub hgo_noise_tau: f64,
}

fn channel_gains(v: &Values, first: u32) -> [f64; 6] {
    std::array::from_fn(|i| v.real(first + i as u32))
}

impl Params {
    /// Read the parameters from the store and validate them; the error names the parameter.
    pub fn read(v: &Values) -> Result<Self, ModelError> {
        let control_law = match v.int(vr::control_law) {
            1 => ControlLaw::Backstepping,
            2 => ControlLaw::Pid,
            x => {
                return Err(ModelError::error(format!(
                    "control_law = {x} is not 1 (backstepping) or 2 (pid)"
                )))
            }
        };
        let reference = ReferenceKind::from_i32(v.int(vr::reference)).ok_or_else(|| {
            ModelError::error(format!(
                "reference = {} is not 1 (paper_helix), 2 (external) or 3 (hover)",
                v.int(vr::reference)
            ))
        })?;
        let p = Params {
            use_disturbance_observer: v.bool(vr::use_disturbance_observer),
            use_state_observer: v.bool(vr::use_state_observer),
            control_law,
            reference,
            model_drag: v.bool(vr::model_drag),
            hgo_uses_d_hat: v.bool(vr::hgo_uses_d_hat),
            psi_helix: v.real(vr::psi_helix),
            hover: [
                v.real(vr::hover_x),
                v.real(vr::hover_y),
                v.real(vr::hover_z),
            ],
            p: channel_gains(v, vr::p_phi),
            k: channel_gains(v, vr::k_phi),
            beta1: channel_gains(v, vr::beta1_phi),
            beta2: channel_gains(v, vr::beta2_phi),
            eps: channel_gains(v, vr::eps_phi),
            m1: channel_gains(v, vr::m1_phi),
            m2: channel_gains(v, vr::m2_phi),
            lambda: channel_gains(v, vr::lambda_phi),
            tau: v.real(vr::tau),
            mass: v.real(vr::mass),
            arm_length: v.real(vr::arm_length),
            thrust_coeff: v.real(vr::thrust_coeff),
            torque_coeff: v.real(vr::torque_coeff),
            rotor_inertia: v.real(vr::rotor_inertia),
            ix: v.real(vr::Ix),
            iy: v.real(vr::Iy),
            iz: v.real(vr::Iz),
            drag: [v.real(vr::Ax), v.real(vr::Ay), v.real(vr::Az)],
            g: v.real(vr::g),
            omega_min: v.real(vr::omega_min),
            omega_max: v.real(vr::omega_max),
            tilt_max: v.real(vr::tilt_max),
            accel_z_min: v.real(vr::accel_z_min),
            accel_z_max: v.real(vr::accel_z_max),
            max_internal_step: v.real(vr::max_internal_step),
            kp: channel_gains(v, vr::pid_kp_phi),
            ki: channel_gains(v, vr::pid_ki_phi),
            kd: channel_gains(v, vr::pid_kd_phi),
            hgo_c_pos: v.real(vr::hgo_c_pos),
            hgo_c_att: v.real(vr::hgo_c_att),
            hgo_noise_tau: v.real(vr::hgo_noise_tau),
        };
        p.validate(v)?;
        Ok(p)
    }

    fn validate(&self, v: &Values) -> Result<(), ModelError> {
        let positive: [u32; 12] = [
            vr::mass,
            vr::arm_length,
            vr::thrust_coeff,
            vr::torque_coeff,
            vr::Ix,
            vr::Iy,
            vr::Iz,
            vr::g,
            vr::tau,
            vr::tilt_max,
            vr::accel_z_min,
            vr::max_internal_step,
        ];
        let firsts = [
            vr::p_phi,
            vr::k_phi,
            vr::beta1_phi,
            vr::beta2_phi,
            vr::eps_phi,
            vr::m1_phi,
            vr::m2_phi,
            vr::lambda_phi,
        ];
        let per_channel = firsts.iter().flat_map(|&f| (0..6).map(move |i| f + i));
        for r in positive.into_iter().chain(per_channel) {
            let x = v.real(r);
            if !(x > 0.0 && x.is_finite()) {
                return Err(ModelError::error(format!(
                    "{} = {x} must be positive",
                    VARIABLES[r as usize].name
                )));
            }
        }
        for r in [
            vr::rotor_inertia,
            vr::Ax,
            vr::Ay,
            vr::Az,
            vr::omega_min,
            vr::psi_helix,
        ] {
            let x = v.real(r);
            if !(x.is_finite() && (r == vr::psi_helix || x >= 0.0)) {
                return Err(ModelError::error(format!(
                    "{} = {x} must be non-negative",
                    VARIABLES[r as usize].name
                )));
            }
        }
        for r in (0..6).flat_map(|i| [vr::pid_kp_phi + i, vr::pid_ki_phi + i, vr::pid_kd_phi + i]) {
            let x = v.real(r);
            if !(x.is_finite() && x >= 0.0) {
                return Err(ModelError::error(format!(
                    "{} = {x} must be non-negative",
                    VARIABLES[r as usize].name
                )));
            }
        }
        adaptive_eps::validate(self.hgo_c_pos, self.hgo_c_att, self.hgo_noise_tau)
            .map_err(ModelError::error)?;
        if self.omega_max <= self.omega_min {
            return Err(ModelError::error(format!(
                "omega_max = {} must exceed omega_min = {}",
                self.omega_max, self.omega_min
            )));
        }
        if self.tilt_max >= std::f64::consts::FRAC_PI_2 {
            return Err(ModelError::error(format!(
                "tilt_max = {} must be below pi/2",
                self.tilt_max
            )));
        }
        if self.accel_z_max <= self.accel_z_min {
            return Err(ModelError::error(format!(
                "accel_z_max = {} must exceed accel_z_min = {}",
                self.accel_z_max, self.accel_z_min
            )));
        }
        Ok(())
    }

    /// Input gains `g` of the attitude channels (model.md "Controller"): `l/Ix, l/Iy, 1/Iz`.
    fn g_att(&self) -> [f64; 3] {
        [
            self.arm_length / self.ix,
            self.arm_length / self.iy,
            1.0 / self.iz,
        ]
    }

    /// The adaptive HGO's gain of channel `i` (adaptive_eps.rs).
    fn hgo_c(&self, i: usize) -> f64 {
        if i >= X {
            self.hgo_c_pos
        } else {
            self.hgo_c_att
        }
    }

    fn coupling_limits(&self) -> CouplingLimits {
        CouplingLimits {
            accel_z_min: self.accel_z_min,
            accel_z_max: self.accel_z_max,
            tilt_max: self.tilt_max,
        }
    }
}

/// The state of one channel.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Channel {
    /// Command filter of the channel's reference.
    pub cf: Levant,
    /// Dynamic-surface filter `s` of the virtual control.
    pub dsc: Dsc,
    /// High-gain observer.
    pub hgo: Hgo,
    /// Its noise estimate and eps (adaptive_eps.rs).
    pub noise: NoiseEps,
    /// Disturbance observer.
    pub dob: Do,
    /// PID baseline state.
    pub pid: Pid,
    /// State used by the law: position-like `a` (estimate or measurement).
    pub a: f64,
    /// State used by the law: rate-like `r` (estimate or rate input).
    pub r: f64,
}

/// The controller model.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Controller {
    par: Option<Params>,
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
}

impl Controller {
    fn par(&self) -> &Params {
        self.par.as_ref().expect("initialized")
    }

    /// Start the observers on the measurement `y` and the rate inputs `rate` (channel order).
    fn start_observers(&mut self, y: &[f64; 6], rate: &[f64; 6]) {
        let p = *self.par();
        for i in 0..6 {
            // The HGO starts on the measurement at rest; state feedback reads the rate input.
            let r = if p.use_state_observer { 0.0 } else { rate[i] };
            let c = &mut self.ch[i];
            c.a = y[i];
            c.r = r;
            c.hgo = Hgo::start(y[i], r);
            c.noise = NoiseEps::start(y[i], p.hgo_c(i), p.eps[i]);
            // d_hat(0) = 0
            c.dob = Do::start(0.0, p.lambda[i], r);
        }
        self.y_prev = *y;
        self.rate_prev = *rate;
    }

    /// The channel states (for tests and diagnostics).
    pub fn channels(&self) -> &[Channel; 6] {
        &self.ch
    }

    /// Raw reference `[x, y, z, psi]` at time `t`, with `ext` the external inputs there.
    fn reference_at(par: &Params, t: f64, ext: &[f64; 4]) -> [f64; 4] {
        match par.reference {
            ReferenceKind::PaperHelix => reference::paper_helix(t, par.psi_helix),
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
        // position: f_4(x_hat, U_p) = thrust acceleration at the measured attitude (model.md,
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

    /// The nominal drift `f(x_hat)` of every channel (model.md "Controller"): the attitude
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
            // roll:  f = ((Iy - Iz) theta_dot psi_dot + Jr Omega_r theta_dot) / Ix   (model.md)
            ((p.iy - p.iz) * td * sd + jr_or * td) / p.ix,
            // pitch: f = ((Iz - Ix) phi_dot psi_dot - Jr Omega_r phi_dot) / Iy      (model.md)
            ((p.iz - p.ix) * pd * sd - jr_or * pd) / p.iy,
            // yaw:   f = (Ix - Iy) phi_dot theta_dot / Iz                            (model.md)
            (p.ix - p.iy) * pd * td / p.iz,
            drag(0),
            drag(1),
            drag(2),
        ]
    }

    /// The control of channel `i` (input gain `g`), for the law in use; `h` the communication
    /// step (PID integral), `first` at initialization (filters start on the reference).
    fn channel_law(
        &mut self,
        i: usize,
        reference: f64,
        f: f64,
        g: f64,
        h: f64,
        first: bool,
    ) -> f64 {
        let p = *self.par();
        let c = &mut self.ch[i];
        if first {
            // model.md "Reference": z1(0) = r(0), z2(0) = 0
            c.cf = Levant::on_reference(reference);
        }
        // xi1 = a_hat - z1, nu = -p xi1 + z2            (model.md step 2)
        let xi1 = backstepping::xi1(c.a, c.cf.z1);
        let nu = backstepping::nu(p.p[i], xi1, c.cf.z2);
        if first {
            // s(0) = nu(0)                                 (model.md step 3)
            c.dsc = Dsc::start(nu);
        }
        match p.control_law {
            ControlLaw::Backstepping => {
                let d_hat = if p.use_disturbance_observer {
                    c.dob.d_hat(p.lambda[i], c.r)
                } else {
                    0.0
                };
                // u = (1/g)(-f - d_hat + (nu - s)/tau - k xi2 - xi1)   (model.md step 5)
                backstepping::control(&LawInputs {
                    xi1,
                    // xi2 = r_hat - s                       (model.md step 4)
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

    /// The control at time `t` from the current state, and the outputs.
    fn compute(
        &mut self,
        v: &mut Values,
        t: f64,
        h: f64,
        first: bool,
        log: &mut Log,
    ) -> Result<(), ModelError> {
        let p = *self.par();
        let ext: [f64; 4] = std::array::from_fn(|i| v.real(EXT[i]));
        let rf = Self::reference_at(&p, t, &ext);
        let f = self.drift();
        // position channels: virtual accelerations U_x, U_y, U_z (g = 1)
        let u_x = self.channel_law(X, rf[0], f[X], 1.0, h, first);
        let u_y = self.channel_law(Y, rf[1], f[Y], 1.0, h, first);
        let u_z = self.channel_law(Z, rf[2], f[Z], 1.0, h, first);
        // coupling (paper eq:Pos_U1) with the yaw reference as psi_des
        let cmd = coupling::couple(u_x, u_y, u_z, rf[3], p.mass, p.g, &p.coupling_limits());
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
        // what the plant will apply: the observers use it (model.md "Numerics")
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

/// Linear interpolation between the previous and the current sample.
#[inline]
fn lerp(a: f64, b: f64, s: f64) -> f64 {
    a + (b - a) * s
}

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_name: "QuadrotorController",
        model_identifier: "QuadrotorController",
        description:
            "Command-filtered backstepping quadrotor controller with a disturbance observer and a \
                      high-gain observer (Mustafa 2025), sampled-data, with a cascaded PID baseline",
        author: "fmu-controller",
        version: env!("CARGO_PKG_VERSION"),
        enum_types: ENUM_TYPES,
        log_categories: &[],
        default_start_time: 0.0,
        default_stop_time: 120.0,
        default_step_size: 1e-3,
        documentation_html: DOCUMENTATION_HTML,
    };
    const VARIABLES: &'static [Var] = VARIABLES;

    fn guid_cell() -> &'static std::sync::OnceLock<[u8; fmi2_cs::xml::GUID_LEN]> {
        fmi2_cs::guid_cell!()
    }

    fn new() -> Self {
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
        }
    }

    fn initialize(&mut self, v: &mut Values, t0: f64, log: &mut Log) -> Result<(), ModelError> {
        *self = Self::new();
        let p = Params::read(v)?;
        self.par = Some(p);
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
            return self.compute(v, t0, 0.0, true, log);
        }
        // no sample yet (startup.rs): outputs from the start values, quietly, and hover
        self.pending_start = true;
        self.compute(
            v,
            t0,
            0.0,
            true,
            &mut Log::silent(Self::INFO.log_categories),
        )?;
        self.warner = SaturationWarner::default();
        self.omega = [w0; 4];
        self.applied = applied;
        self.omega_r = omega_r;
        self.saturated = false;
        self.write_outputs(v);
        Ok(())
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &mut Log) -> Result<(), ModelError> {
        let p = *self.par();
        if h <= 0.0 || h.is_nan() {
            return Err(ModelError::error(format!(
                "communication step {h} must be positive"
            )));
        }
        let n = ((h / p.max_internal_step) * (1.0 - 1e-12)).ceil().max(1.0);
        if n > MAX_INTERNAL_STEPS {
            return Err(ModelError::error(format!(
                "communication step {h} s needs {n:.0} internal steps of max_internal_step = {} s \
                 (limit {MAX_INTERNAL_STEPS:.0}): take smaller communication steps or raise max_internal_step",
                p.max_internal_step
            )));
        }
        let hs = h / n;
        let n = n as usize;
        let y_cur: [f64; 6] = std::array::from_fn(|i| v.real(MEAS[i]));
        let rate_cur: [f64; 6] = std::array::from_fn(|i| v.real(RATE[i]));
        let ext_cur: [f64; 4] = std::array::from_fn(|i| v.real(EXT[i]));
        let mut missed = None;
        if self.pending_start {
            // the first sample (startup.rs): start as initialization does, with what the
            // plant was given (hover) as the applied input
            self.pending_start = false;
            let (applied, omega_r) = (self.applied, self.omega_r);
            self.start_observers(&y_cur, &rate_cur);
            self.ext_prev = ext_cur;
            self.compute(v, t, 0.0, true, log)?;
            missed = Some(startup::difference(&self.applied, &applied));
            self.applied = applied;
            self.omega_r = omega_r;
        }
        let phi_m: [nalgebra::Matrix2<f64>; 6] = std::array::from_fn(|i| {
            let eps = self.ch[i].noise.eps;
            self.phi_cache.get(i, p.beta1[i], p.beta2[i], eps, hs)
        });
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
                    // HGO, exact step with first-order hold of y (model.md step 7, hgo.rs)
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
                // DO, exact step (model.md step 6, disturbance_observer.rs)
                c.dob.step(p.lambda[i], hs, r_old, c.r, forcing[i]);
                // DSC filter, exact ZOH step (model.md step 3)
                c.dsc.step(nu[i], hs, p.tau);
            }
            // command filters (model.md step 1): positions and yaw on the raw reference at
            // t1, roll and pitch on the coupling's last phi_des, theta_des (held)
            let ext: [f64; 4] = std::array::from_fn(|i| lerp(self.ext_prev[i], ext_cur[i], s1));
            let rf = Self::reference_at(&p, t1, &ext);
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
        self.compute(v, t + h, h, false, log)?;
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
}

/// The enumeration types: `ControlLaw` (index 0) and `Reference` (index 1).
pub const ENUM_TYPES: &[EnumType] = &[
    EnumType {
        name: "ControlLaw",
        description: "Which control law runs",
        items: &[
            (
                "backstepping",
                1,
                "Command-filtered backstepping with DO and HGO (the paper)",
            ),
            ("pid", 2, "Cascaded PID baseline"),
        ],
    },
    EnumType {
        name: "Reference",
        description: "Which reference the controller follows",
        items: &[
            (
                "paper_helix",
                1,
                "x = 3 - 3 cos(t/15), y = 2 + 3 sin(t/15), z = 1 + t/10, psi = psi_helix",
            ),
            ("external", 2, "The inputs x_ref, y_ref, z_ref, psi_ref"),
            ("hover", 3, "Hold (hover_x, hover_y, hover_z, psi_helix)"),
        ],
    },
];

/// `documentation/index.html` fragment: the equations as implemented.
pub const DOCUMENTATION_HTML: &str = include_str!("documentation.html");

// The FMI 2.0 C entry points (only in the packaged shared library, see Cargo.toml).
#[cfg(feature = "export")]
fmi2_cs::export_fmi2!(Controller);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_consistent() {
        assert_eq!(VARIABLES.len(), vr::NAMES.len());
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(v.name, vr::NAMES[i]);
            if v.causality == fmi2_cs::Causality::Output {
                assert!(v.depends_on.is_empty(), "{} has direct feedthrough", v.name);
            }
        }
        for first in [
            "p", "k", "beta1", "beta2", "eps", "m1", "m2", "lambda", "d_hat", "z1", "z2", "pid_kp",
            "pid_ki", "pid_kd",
        ] {
            let base = fmi2_cs::find_var(VARIABLES, &format!("{first}_phi"))
                .unwrap()
                .vr;
            for (i, c) in CHANNELS.iter().enumerate() {
                assert_eq!(VARIABLES[base as usize + i].name, format!("{first}_{c}"));
            }
        }
        for i in 0..4 {
            assert_eq!(
                VARIABLES[vr::omega1 as usize + i].name,
                format!("omega{}", i + 1)
            );
        }
    }

    #[test]
    fn interface_names_exist() {
        let names = "meas_x meas_y meas_z meas_phi meas_theta meas_psi vx vy vz phi_dot theta_dot psi_dot \
            x_ref y_ref z_ref psi_ref omega1 omega2 omega3 omega4 U_p U_phi U_theta U_psi U_x U_y U_z \
            phi_des theta_des psi_des ref_x ref_y ref_z x_hat vx_hat y_hat vy_hat z_hat vz_hat phi_hat \
            phi_dot_hat theta_hat theta_dot_hat psi_hat psi_dot_hat d_hat_x d_hat_y d_hat_z d_hat_phi \
            d_hat_theta d_hat_psi tau mass arm_length thrust_coeff torque_coeff rotor_inertia Ix Iy Iz \
            Ax Ay Az g omega_min omega_max use_disturbance_observer use_state_observer control_law \
            reference model_drag psi_helix max_internal_step tilt_max";
        for n in names.split_whitespace() {
            assert!(fmi2_cs::find_var(VARIABLES, n).is_some(), "missing {n}");
        }
        for g in ["p", "k", "beta1", "beta2", "eps", "m1", "m2", "lambda"] {
            for c in CHANNELS {
                assert!(fmi2_cs::find_var(VARIABLES, &format!("{g}_{c}")).is_some());
            }
        }
    }
}
