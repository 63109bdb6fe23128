//! The plant's variable table: the single declaration of every FMU variable
//! (names, causality, units, start values, direct dependencies).
//!
//! Names are the contract of `/work/shared/design/interface.md`; `vr` equals the position
//! in [`VARIABLES`] (checked by a test).

use fmi2_cs::{Causality, Var, VarType, Variability};

/// Hover rotor speed `sqrt(m g / (4 b))` for the Table 1 defaults, in rad/s
/// (the start value of `omega1..4`; a test checks it against the formula).
pub const HOVER_OMEGA: f64 = 731.396797345863;

/// Value references, one per variable, in table order.
pub mod vr {
    // Inputs
    pub const OMEGA1: u32 = 0;
    pub const OMEGA2: u32 = 1;
    pub const OMEGA3: u32 = 2;
    pub const OMEGA4: u32 = 3;
    pub const D_EXT_X: u32 = 4;
    pub const D_EXT_Y: u32 = 5;
    pub const D_EXT_Z: u32 = 6;
    pub const D_EXT_PHI: u32 = 7;
    pub const D_EXT_THETA: u32 = 8;
    pub const D_EXT_PSI: u32 = 9;
    // Outputs: true state
    pub const X: u32 = 10;
    pub const Y: u32 = 11;
    pub const Z: u32 = 12;
    pub const VX: u32 = 13;
    pub const VY: u32 = 14;
    pub const VZ: u32 = 15;
    pub const PHI: u32 = 16;
    pub const THETA: u32 = 17;
    pub const PSI: u32 = 18;
    pub const PHI_DOT: u32 = 19;
    pub const THETA_DOT: u32 = 20;
    pub const PSI_DOT: u32 = 21;
    // Outputs: sensor
    pub const MEAS_X: u32 = 22;
    pub const MEAS_Y: u32 = 23;
    pub const MEAS_Z: u32 = 24;
    pub const MEAS_PHI: u32 = 25;
    pub const MEAS_THETA: u32 = 26;
    pub const MEAS_PSI: u32 = 27;
    // Outputs: total disturbance acting
    pub const D_X: u32 = 28;
    pub const D_Y: u32 = 29;
    pub const D_Z: u32 = 30;
    pub const D_PHI: u32 = 31;
    pub const D_THETA: u32 = 32;
    pub const D_PSI: u32 = 33;
    // Outputs: mixing
    pub const U_P: u32 = 34;
    pub const U_PHI: u32 = 35;
    pub const U_THETA: u32 = 36;
    pub const U_PSI: u32 = 37;
    pub const OMEGA_R: u32 = 38;
    pub const F1: u32 = 39;
    pub const F2: u32 = 40;
    pub const F3: u32 = 41;
    pub const F4: u32 = 42;
    pub const TAU1: u32 = 43;
    pub const TAU2: u32 = 44;
    pub const TAU3: u32 = 45;
    pub const TAU4: u32 = 46;
    // Parameters: Table 1
    pub const MASS: u32 = 47;
    pub const ARM_LENGTH: u32 = 48;
    pub const THRUST_COEFF: u32 = 49;
    pub const TORQUE_COEFF: u32 = 50;
    pub const ROTOR_INERTIA: u32 = 51;
    pub const IX: u32 = 52;
    pub const IY: u32 = 53;
    pub const IZ: u32 = 54;
    pub const AX: u32 = 55;
    pub const AY: u32 = 56;
    pub const AZ: u32 = 57;
    pub const G: u32 = 58;
    // Parameters: initial state
    pub const X0: u32 = 59;
    pub const Y0: u32 = 60;
    pub const Z0: u32 = 61;
    pub const PHI0: u32 = 62;
    pub const THETA0: u32 = 63;
    pub const PSI0: u32 = 64;
    pub const VX0: u32 = 65;
    pub const VY0: u32 = 66;
    pub const VZ0: u32 = 67;
    pub const PHI_DOT0: u32 = 68;
    pub const THETA_DOT0: u32 = 69;
    pub const PSI_DOT0: u32 = 70;
    // Parameters: disturbances
    pub const DISTURBANCES: u32 = 71;
    pub const DIST_GAIN_X: u32 = 72;
    pub const DIST_GAIN_Y: u32 = 73;
    pub const DIST_GAIN_Z: u32 = 74;
    pub const DIST_GAIN_PHI: u32 = 75;
    pub const DIST_GAIN_THETA: u32 = 76;
    pub const DIST_GAIN_PSI: u32 = 77;
    pub const DISTURBANCE_SEED: u32 = 78;
    // Parameters: sensor
    pub const NOISE_STD_POS: u32 = 79;
    pub const NOISE_STD_ATT: u32 = 80;
    pub const NOISE_SEED: u32 = 81;
    // Parameters: limits and numerics
    pub const OMEGA_MAX: u32 = 82;
    pub const GROUND_CONTACT: u32 = 83;
    pub const MAX_INTERNAL_STEP: u32 = 84;
    // Outputs added beyond interface.md
    pub const ON_GROUND: u32 = 85;
    pub const MAX_PITCH: u32 = 86;

    /// The rotor-speed inputs.
    pub const OMEGAS: [u32; 4] = [OMEGA1, OMEGA2, OMEGA3, OMEGA4];
    /// The external-disturbance inputs, in the order x, y, z, phi, theta, psi.
    pub const D_EXTS: [u32; 6] = [D_EXT_X, D_EXT_Y, D_EXT_Z, D_EXT_PHI, D_EXT_THETA, D_EXT_PSI];
    /// The total-disturbance outputs, in the order x, y, z, phi, theta, psi.
    pub const DS: [u32; 6] = [D_X, D_Y, D_Z, D_PHI, D_THETA, D_PSI];
    /// The built-in profile gains, in the order x, y, z, phi, theta, psi.
    pub const DIST_GAINS: [u32; 6] = [
        DIST_GAIN_X,
        DIST_GAIN_Y,
        DIST_GAIN_Z,
        DIST_GAIN_PHI,
        DIST_GAIN_THETA,
        DIST_GAIN_PSI,
    ];
    /// The measured outputs, in the order x, y, z, phi, theta, psi.
    pub const MEAS: [u32; 6] = [MEAS_X, MEAS_Y, MEAS_Z, MEAS_PHI, MEAS_THETA, MEAS_PSI];
    /// Rotor thrusts `f1..f4`.
    pub const FS: [u32; 4] = [F1, F2, F3, F4];
    /// Rotor reaction torques `tau1..tau4`.
    pub const TAUS: [u32; 4] = [TAU1, TAU2, TAU3, TAU4];
    /// The true-state outputs in the paper's state order x1..x12
    /// (`phi, phi_dot, theta, theta_dot, psi, psi_dot, x, vx, y, vy, z, vz`).
    pub const STATE: [u32; 12] = [
        PHI, PHI_DOT, THETA, THETA_DOT, PSI, PSI_DOT, X, VX, Y, VY, Z, VZ,
    ];
    /// The initial-state parameters in the paper's state order.
    pub const STATE0: [u32; 12] = [
        PHI0, PHI_DOT0, THETA0, THETA_DOT0, PSI0, PSI_DOT0, X0, VX0, Y0, VY0, Z0, VZ0,
    ];
}

/// Every input the mixing outputs depend on.
const W: &[u32] = &vr::OMEGAS;

const fn input(
    vr: u32,
    name: &'static str,
    start: f64,
    unit: &'static str,
    d: &'static str,
) -> Var {
    Var::input(vr, name, start, unit, d)
}

const fn out(vr: u32, name: &'static str, unit: &'static str, d: &'static str) -> Var {
    Var::output(vr, name, unit, d)
}

const fn par(vr: u32, name: &'static str, start: f64, unit: &'static str, d: &'static str) -> Var {
    Var::param(vr, name, start, unit, d)
}

/// A dimensionless, tunable scale of one built-in disturbance profile.
const fn gain(vr: u32, name: &'static str, d: &'static str) -> Var {
    Var {
        name,
        vr,
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        start: Some(1.0),
        description: d,
        ..Var::REAL
    }
}

/// The table, indexed by value reference.
pub const VARIABLES: &[Var] = &[
    // ---- inputs -------------------------------------------------------------------------
    input(vr::OMEGA1, "omega1", HOVER_OMEGA, "rad/s", "Rotor 1 speed command (+x arm; clamped to [0, omega_max])"),
    input(vr::OMEGA2, "omega2", HOVER_OMEGA, "rad/s", "Rotor 2 speed command (-y arm; clamped to [0, omega_max])"),
    input(vr::OMEGA3, "omega3", HOVER_OMEGA, "rad/s", "Rotor 3 speed command (-x arm; clamped to [0, omega_max])"),
    input(vr::OMEGA4, "omega4", HOVER_OMEGA, "rad/s", "Rotor 4 speed command (+y arm; clamped to [0, omega_max])"),
    input(vr::D_EXT_X, "d_ext_x", 0.0, "m/s2", "External x acceleration disturbance, added to the built-in profile"),
    input(vr::D_EXT_Y, "d_ext_y", 0.0, "m/s2", "External y acceleration disturbance, added to the built-in profile"),
    input(vr::D_EXT_Z, "d_ext_z", 0.0, "m/s2", "External z acceleration disturbance, added to the built-in profile"),
    input(vr::D_EXT_PHI, "d_ext_phi", 0.0, "rad/s2", "External roll angular-acceleration disturbance, added to the built-in profile"),
    input(vr::D_EXT_THETA, "d_ext_theta", 0.0, "rad/s2", "External pitch angular-acceleration disturbance, added to the built-in profile"),
    input(vr::D_EXT_PSI, "d_ext_psi", 0.0, "rad/s2", "External yaw angular-acceleration disturbance, added to the built-in profile"),
    // ---- outputs: true state ------------------------------------------------------------
    out(vr::X, "x", "m", "True position x (world frame)"),
    out(vr::Y, "y", "m", "True position y (world frame)"),
    out(vr::Z, "z", "m", "True position z (world frame, up; ground at z = 0)"),
    out(vr::VX, "vx", "m/s", "True velocity dx/dt"),
    out(vr::VY, "vy", "m/s", "True velocity dy/dt"),
    out(vr::VZ, "vz", "m/s", "True velocity dz/dt"),
    out(vr::PHI, "phi", "rad", "True roll angle (ZYX Euler)"),
    out(vr::THETA, "theta", "rad", "True pitch angle (ZYX Euler)"),
    out(vr::PSI, "psi", "rad", "True yaw angle (ZYX Euler)"),
    out(vr::PHI_DOT, "phi_dot", "rad/s", "True roll-angle rate dphi/dt (Euler-angle rate)"),
    out(vr::THETA_DOT, "theta_dot", "rad/s", "True pitch-angle rate dtheta/dt (Euler-angle rate)"),
    out(vr::PSI_DOT, "psi_dot", "rad/s", "True yaw-angle rate dpsi/dt (Euler-angle rate)"),
    // ---- outputs: sensor ----------------------------------------------------------------
    out(vr::MEAS_X, "meas_x", "m", "Measured x: true x + N(0, noise_std_pos) (seeded by noise_seed)"),
    out(vr::MEAS_Y, "meas_y", "m", "Measured y: true y + N(0, noise_std_pos) (seeded by noise_seed)"),
    out(vr::MEAS_Z, "meas_z", "m", "Measured z: true z + N(0, noise_std_pos) (seeded by noise_seed)"),
    out(vr::MEAS_PHI, "meas_phi", "rad", "Measured roll: true phi + N(0, noise_std_att) (seeded by noise_seed)"),
    out(vr::MEAS_THETA, "meas_theta", "rad", "Measured pitch: true theta + N(0, noise_std_att) (seeded by noise_seed)"),
    out(vr::MEAS_PSI, "meas_psi", "rad", "Measured yaw: true psi + N(0, noise_std_att) (seeded by noise_seed)"),
    // ---- outputs: total disturbance acting on [t, t + h) -------------------------------
    out(vr::D_X, "d_x", "m/s2", "Total x disturbance now acting: dist_gain_x sin(0.1 t) + d_ext_x").depends(&[vr::D_EXT_X]),
    out(vr::D_Y, "d_y", "m/s2", "Total y disturbance now acting: dist_gain_y (1 for t >= 50 s) + d_ext_y").depends(&[vr::D_EXT_Y]),
    out(vr::D_Z, "d_z", "m/s2", "Total z disturbance now acting: dist_gain_z (0.1 + 0.01 t for t < 100 s) + d_ext_z").depends(&[vr::D_EXT_Z]),
    out(vr::D_PHI, "d_phi", "rad/s2", "Total roll disturbance now acting: dist_gain_phi N(0.75, var 0.1) held 15 s + d_ext_phi").depends(&[vr::D_EXT_PHI]),
    out(vr::D_THETA, "d_theta", "rad/s2", "Total pitch disturbance now acting: dist_gain_theta U[-0.5, 0.5] held 15 s + d_ext_theta").depends(&[vr::D_EXT_THETA]),
    out(vr::D_PSI, "d_psi", "rad/s2", "Total yaw disturbance now acting: dist_gain_psi band-limited white noise (power 0.05, Ts 1 s) + d_ext_psi").depends(&[vr::D_EXT_PSI]),
    // ---- outputs: mixing of the applied rotor speeds ------------------------------------
    out(vr::U_P, "U_p", "N", "Total thrust U_p = b (w1^2 + w2^2 + w3^2 + w4^2)").depends(W),
    out(vr::U_PHI, "U_phi", "N", "Roll input U_phi = b (w4^2 - w2^2) (roll torque l U_phi)").depends(W),
    out(vr::U_THETA, "U_theta", "N", "Pitch input U_theta = b (w3^2 - w1^2) (pitch torque l U_theta)").depends(W),
    out(vr::U_PSI, "U_psi", "N.m", "Yaw torque U_psi = d (w1^2 - w2^2 + w3^2 - w4^2)").depends(W),
    out(vr::OMEGA_R, "Omega_r", "rad/s", "Residual rotor speed Omega_r = w1 - w2 + w3 - w4 (gyroscopic term)").depends(W),
    out(vr::F1, "f1", "N", "Rotor 1 thrust b w1^2").depends(W),
    out(vr::F2, "f2", "N", "Rotor 2 thrust b w2^2").depends(W),
    out(vr::F3, "f3", "N", "Rotor 3 thrust b w3^2").depends(W),
    out(vr::F4, "f4", "N", "Rotor 4 thrust b w4^2").depends(W),
    out(vr::TAU1, "tau1", "N.m", "Rotor 1 reaction torque d w1^2").depends(W),
    out(vr::TAU2, "tau2", "N.m", "Rotor 2 reaction torque d w2^2").depends(W),
    out(vr::TAU3, "tau3", "N.m", "Rotor 3 reaction torque d w3^2").depends(W),
    out(vr::TAU4, "tau4", "N.m", "Rotor 4 reaction torque d w4^2").depends(W),
    // ---- parameters: Table 1 ------------------------------------------------------------
    par(vr::MASS, "mass", 0.650, "kg", "Mass m (> 0)").min(0.0),
    par(vr::ARM_LENGTH, "arm_length", 0.235, "m", "Arm length l, centre of mass to rotor (> 0)").min(0.0),
    par(vr::THRUST_COEFF, "thrust_coeff", 2.980e-6, "N.s2", "Thrust coefficient b (> 0)").min(0.0),
    par(vr::TORQUE_COEFF, "torque_coeff", 7.5e-7, "N.m.s2", "Drag (reaction torque) coefficient d (> 0)").min(0.0),
    par(vr::ROTOR_INERTIA, "rotor_inertia", 3.357e-5, "kg.m2", "Rotor inertia Jr (>= 0)").min(0.0),
    par(vr::IX, "Ix", 7.5e-3, "kg.m2", "Airframe inertia about x, roll (> 0)").min(0.0),
    par(vr::IY, "Iy", 7.5e-3, "kg.m2", "Airframe inertia about y, pitch (> 0)").min(0.0),
    par(vr::IZ, "Iz", 1.3e-3, "kg.m2", "Airframe inertia about z, yaw (> 0)").min(0.0),
    par(vr::AX, "Ax", 0.25, "kg/s", "Linear drag coefficient along x (>= 0)").min(0.0),
    par(vr::AY, "Ay", 0.25, "kg/s", "Linear drag coefficient along y (>= 0)").min(0.0),
    par(vr::AZ, "Az", 0.25, "kg/s", "Linear drag coefficient along z (>= 0)").min(0.0),
    par(vr::G, "g", 9.81, "m/s2", "Gravitational acceleration, acting in -z (>= 0)").min(0.0),
    // ---- parameters: initial state ------------------------------------------------------
    par(vr::X0, "x0", 0.0, "m", "Initial x"),
    par(vr::Y0, "y0", 2.0, "m", "Initial y"),
    par(vr::Z0, "z0", 0.0, "m", "Initial z (0: on the ground; must be >= 0 with ground_contact)"),
    par(vr::PHI0, "phi0", 0.0, "rad", "Initial roll angle"),
    par(vr::THETA0, "theta0", 0.0, "rad", "Initial pitch angle"),
    par(vr::PSI0, "psi0", 0.0, "rad", "Initial yaw angle"),
    par(vr::VX0, "vx0", 0.0, "m/s", "Initial velocity dx/dt"),
    par(vr::VY0, "vy0", 0.0, "m/s", "Initial velocity dy/dt"),
    par(vr::VZ0, "vz0", 0.0, "m/s", "Initial velocity dz/dt"),
    par(vr::PHI_DOT0, "phi_dot0", 0.0, "rad/s", "Initial roll-angle rate"),
    par(vr::THETA_DOT0, "theta_dot0", 0.0, "rad/s", "Initial pitch-angle rate"),
    par(vr::PSI_DOT0, "psi_dot0", 0.0, "rad/s", "Initial yaw-angle rate"),
    // ---- parameters: disturbances -------------------------------------------------------
    Var::bool_param(vr::DISTURBANCES, "disturbances", true, "Built-in disturbance profiles on (true) or off (false); the d_ext_* inputs act either way"),
    gain(vr::DIST_GAIN_X, "dist_gain_x", "Scale of the built-in x profile sin(0.1 t)"),
    gain(vr::DIST_GAIN_Y, "dist_gain_y", "Scale of the built-in y profile (step of 1 at t = 50 s)"),
    gain(vr::DIST_GAIN_Z, "dist_gain_z", "Scale of the built-in z profile (ramp 0.1 + 0.01 t until t = 100 s)"),
    gain(vr::DIST_GAIN_PHI, "dist_gain_phi", "Scale of the built-in roll profile (Gaussian, mean 0.75, variance 0.1, held 15 s)"),
    gain(vr::DIST_GAIN_THETA, "dist_gain_theta", "Scale of the built-in pitch profile (uniform on [-0.5, 0.5], held 15 s)"),
    gain(vr::DIST_GAIN_PSI, "dist_gain_psi", "Scale of the built-in yaw profile (band-limited white noise, power 0.05, Ts 1 s)"),
    Var::int_param(vr::DISTURBANCE_SEED, "disturbance_seed", 1, "Seed of the random disturbance profiles (one ChaCha8 stream per channel)"),
    // ---- parameters: sensor -------------------------------------------------------------
    par(vr::NOISE_STD_POS, "noise_std_pos", 0.0, "m", "Standard deviation of the position measurement noise").min(0.0),
    par(vr::NOISE_STD_ATT, "noise_std_att", 0.0, "rad", "Standard deviation of the attitude measurement noise").min(0.0),
    Var::int_param(vr::NOISE_SEED, "noise_seed", 2, "Seed of the measurement noise (one ChaCha8 stream)"),
    // ---- parameters: limits and numerics ------------------------------------------------
    par(vr::OMEGA_MAX, "omega_max", 1500.0, "rad/s", "Largest rotor speed the plant applies (inputs are clamped to [0, omega_max]; > 0)").min(0.0),
    Var::bool_param(vr::GROUND_CONTACT, "ground_contact", true, "Ground at z = 0: the vehicle rests on it and lands inelastically"),
    par(vr::MAX_INTERNAL_STEP, "max_internal_step", 1e-3, "s", "Largest internal RK4 step (> 0); steps also end at every disturbance jump").min(0.0),
    // ---- outputs added beyond interface.md ----------------------------------------------
    Var {
        name: "on_ground",
        vr: vr::ON_GROUND,
        ty: VarType::Boolean,
        causality: Causality::Output,
        variability: Variability::Discrete,
        description: "True while the vehicle is in contact with the ground (ground_contact on, z <= 0, vz <= 0)",
        ..Var::REAL
    },
    par(vr::MAX_PITCH, "max_pitch", std::f64::consts::FRAC_PI_2, "rad", "Validity limit on |theta| (> 0): a step that reaches it is discarded (fmi2Discard); pi/2 is the gimbal lock of the Euler angles of eq. 1, a larger value lets the equations run past it").min(0.0),
];
