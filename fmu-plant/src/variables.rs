//! The plant's variables, each declared once (name, causality, variability, type, unit,
//! start, bounds, description, direct dependencies) with [`fmi_cs::variables!`]: the value
//! references [`vr`] (numbered in declaration order), the table [`VARIABLES`], and from it the
//! XML, the documentation, the set checks and the parameter checks at initialization. How to
//! add a variable: [`fmi_cs::declare`].
//!
//! Names are the contract of `docs/interface.md`. The defaults are Table 1 of the paper.

use fmi_cs::{Causality, Initial, Var, Variability};

use crate::dynamics::{Params, State};

/// Hover rotor speed `sqrt(m g / (4 b))` for the Table 1 defaults, in rad/s
/// (the start value of `omega1..4`; a test checks it against the formula).
pub const HOVER_OMEGA: f64 = 731.396797345863;

/// The largest `sensor_delay_samples` (the delay line holds this many past measurements
/// plus the current one).
pub const MAX_SENSOR_DELAY_SAMPLES: i32 = 1000;

/// A dimensionless, tunable scale of one built-in disturbance profile.
const fn gain(description: &'static str) -> Var {
    Var {
        causality: Causality::Parameter,
        variability: Variability::Tunable,
        start: Some(1.0),
        description,
        ..Var::REAL
    }
}

/// A rotor-lag state `w_i` (docs/model.md "Rotor dynamics"): a continuous local Real, rad/s,
/// calculated. Co-Simulation writes the plant's applied speeds into it at every
/// communication point and at initialization; in Model Exchange it is a continuous state
/// (the `of` of `der(omegaI_rotor)`).
const fn rotor_state(description: &'static str) -> Var {
    Var {
        initial: Some(Initial::Calculated),
        unit: Some("rad/s"),
        description,
        ..Var::REAL
    }
}

/// The inputs and states every rotor-driven derivative and mixing output may depend on: the
/// four commands (applied, clamped, when `motor_tau = 0`) and the four rotor states (applied
/// when `motor_tau > 0`). Both regimes are listed: the structure is the union.
const W_ALL: &[u32] = &[
    vr::OMEGA1,
    vr::OMEGA2,
    vr::OMEGA3,
    vr::OMEGA4,
    vr::OMEGA1_ROTOR,
    vr::OMEGA2_ROTOR,
    vr::OMEGA3_ROTOR,
    vr::OMEGA4_ROTOR,
];

fmi_cs::variables! {
    /// Value references, one per variable, in table order (numbered by [`fmi_cs::variables!`]).
    pub mod vr {
        /// The rotor-speed inputs.
        pub const OMEGAS: [u32; 4] = [OMEGA1, OMEGA2, OMEGA3, OMEGA4];
        /// The external-disturbance inputs, in the order x, y, z, phi, theta, psi.
        pub const D_EXTS: [u32; 6] = [D_EXT_X, D_EXT_Y, D_EXT_Z, D_EXT_PHI, D_EXT_THETA, D_EXT_PSI];
        /// The wind-velocity inputs (x, y, z of the inertial frame).
        pub const WINDS: [u32; 3] = [WIND_X, WIND_Y, WIND_Z];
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
        /// The applied rotor speeds `omega1_applied..omega4_applied`.
        pub const OMEGAS_APPLIED: [u32; 4] = [OMEGA1_APPLIED, OMEGA2_APPLIED, OMEGA3_APPLIED, OMEGA4_APPLIED];
        /// Rotor reaction torques `tau1..tau4`.
        pub const TAUS: [u32; 4] = [TAU1, TAU2, TAU3, TAU4];
        /// The true-state outputs in the paper's state order x1..x12
        /// (`phi, phi_dot, theta, theta_dot, psi, psi_dot, x, vx, y, vy, z, vz`).
        pub const STATE: [u32; 12] = [
            PHI, PHI_DOT, THETA, THETA_DOT, PSI, PSI_DOT, X, VX, Y, VY, Z, VZ,
        ];
        /// The rotor-lag states `omega1_rotor..omega4_rotor` (Model Exchange states 13..16).
        pub const ROTORS: [u32; 4] = [OMEGA1_ROTOR, OMEGA2_ROTOR, OMEGA3_ROTOR, OMEGA4_ROTOR];
        /// The derivative variables, in state order (`vr::STATE`, then `vr::ROTORS`).
        pub const DERS: [u32; 16] = [
            DER_PHI, DER_PHI_DOT, DER_THETA, DER_THETA_DOT, DER_PSI, DER_PSI_DOT, DER_X, DER_VX,
            DER_Y, DER_VY, DER_Z, DER_VZ, DER_OMEGA1_ROTOR, DER_OMEGA2_ROTOR, DER_OMEGA3_ROTOR,
            DER_OMEGA4_ROTOR,
        ];
        /// The event indicators, in table order.
        pub const EVENT_INDICATORS: [u32; 3] = [EVENT_GROUND, EVENT_PITCH_UP, EVENT_PITCH_DOWN];
        /// The initial-state parameters in the paper's state order.
        pub const STATE0: [u32; 12] = [
            PHI0, PHI_DOT0, THETA0, THETA_DOT0, PSI0, PSI_DOT0, X0, VX0, Y0, VY0, Z0, VZ0,
        ];
    }

    /// The table, indexed by value reference.
    pub const VARIABLES = [
        // ---- inputs -------------------------------------------------------------------------
        OMEGA1 "omega1": input(HOVER_OMEGA, "rad/s", "Rotor 1 speed command (+x arm; clamped to [0, omega_max])"),
        OMEGA2 "omega2": input(HOVER_OMEGA, "rad/s", "Rotor 2 speed command (-y arm; clamped to [0, omega_max])"),
        OMEGA3 "omega3": input(HOVER_OMEGA, "rad/s", "Rotor 3 speed command (-x arm; clamped to [0, omega_max])"),
        OMEGA4 "omega4": input(HOVER_OMEGA, "rad/s", "Rotor 4 speed command (+y arm; clamped to [0, omega_max])"),
        D_EXT_X "d_ext_x": input(0.0, "m/s2", "External x acceleration disturbance, added to the built-in profile"),
        D_EXT_Y "d_ext_y": input(0.0, "m/s2", "External y acceleration disturbance, added to the built-in profile"),
        D_EXT_Z "d_ext_z": input(0.0, "m/s2", "External z acceleration disturbance, added to the built-in profile"),
        D_EXT_PHI "d_ext_phi": input(0.0, "rad/s2", "External roll angular-acceleration disturbance, added to the built-in profile"),
        D_EXT_THETA "d_ext_theta": input(0.0, "rad/s2", "External pitch angular-acceleration disturbance, added to the built-in profile"),
        D_EXT_PSI "d_ext_psi": input(0.0, "rad/s2", "External yaw angular-acceleration disturbance, added to the built-in profile"),
        // ---- outputs: true state ------------------------------------------------------------
        X "x": output("m", "True position x (world frame)"),
        Y "y": output("m", "True position y (world frame)"),
        Z "z": output("m", "True position z (world frame, up; ground at z = 0)"),
        VX "vx": output("m/s", "True velocity dx/dt"),
        VY "vy": output("m/s", "True velocity dy/dt"),
        VZ "vz": output("m/s", "True velocity dz/dt"),
        PHI "phi": output("rad", "True roll angle (ZYX Euler)"),
        THETA "theta": output("rad", "True pitch angle (ZYX Euler)"),
        PSI "psi": output("rad", "True yaw angle (ZYX Euler)"),
        PHI_DOT "phi_dot": output("rad/s", "True roll-angle rate dphi/dt (Euler-angle rate)"),
        THETA_DOT "theta_dot": output("rad/s", "True pitch-angle rate dtheta/dt (Euler-angle rate)"),
        PSI_DOT "psi_dot": output("rad/s", "True yaw-angle rate dpsi/dt (Euler-angle rate)"),
        // ---- outputs: sensor ----------------------------------------------------------------
        MEAS_X "meas_x": output("m", "Measured x: true x + N(0, noise_std_pos) (seeded by noise_seed)").depends(&[vr::X]),
        MEAS_Y "meas_y": output("m", "Measured y: true y + N(0, noise_std_pos) (seeded by noise_seed)").depends(&[vr::Y]),
        MEAS_Z "meas_z": output("m", "Measured z: true z + N(0, noise_std_pos) (seeded by noise_seed)").depends(&[vr::Z]),
        MEAS_PHI "meas_phi": output("rad", "Measured roll: true phi + N(0, noise_std_att) (seeded by noise_seed)").depends(&[vr::PHI]),
        MEAS_THETA "meas_theta": output("rad", "Measured pitch: true theta + N(0, noise_std_att) (seeded by noise_seed)").depends(&[vr::THETA]),
        MEAS_PSI "meas_psi": output("rad", "Measured yaw: true psi + N(0, noise_std_att) (seeded by noise_seed)").depends(&[vr::PSI]),
        // ---- outputs: total disturbance acting on [t, t + h) -------------------------------
        D_X "d_x": output("m/s2", "Total x disturbance now acting: dist_gain_x sin(0.1 t) + d_ext_x").depends(&[vr::D_EXT_X]),
        D_Y "d_y": output("m/s2", "Total y disturbance now acting: dist_gain_y (1 for t >= 50 s) + d_ext_y").depends(&[vr::D_EXT_Y]),
        D_Z "d_z": output("m/s2", "Total z disturbance now acting: dist_gain_z (0.1 + 0.01 t for t < 100 s) + d_ext_z").depends(&[vr::D_EXT_Z]),
        D_PHI "d_phi": output("rad/s2", "Total roll disturbance now acting: dist_gain_phi N(0.75, var 0.1) held 15 s + d_ext_phi").depends(&[vr::D_EXT_PHI]),
        D_THETA "d_theta": output("rad/s2", "Total pitch disturbance now acting: dist_gain_theta U[-0.5, 0.5] held 15 s + d_ext_theta").depends(&[vr::D_EXT_THETA]),
        D_PSI "d_psi": output("rad/s2", "Total yaw disturbance now acting: dist_gain_psi band-limited white noise (power 0.05, Ts 1 s) + d_ext_psi").depends(&[vr::D_EXT_PSI]),
        // ---- outputs: mixing of the applied rotor speeds ------------------------------------
        U_P "U_p": output("N", "Total thrust U_p = b (w1^2 + w2^2 + w3^2 + w4^2)").depends(W_ALL),
        U_PHI "U_phi": output("N", "Roll input U_phi = b (w4^2 - w2^2) (roll torque l U_phi)").depends(&[vr::OMEGA2, vr::OMEGA4, vr::OMEGA2_ROTOR, vr::OMEGA4_ROTOR]),
        U_THETA "U_theta": output("N", "Pitch input U_theta = b (w3^2 - w1^2) (pitch torque l U_theta)").depends(&[vr::OMEGA1, vr::OMEGA3, vr::OMEGA1_ROTOR, vr::OMEGA3_ROTOR]),
        U_PSI "U_psi": output("N.m", "Yaw torque U_psi = d (w1^2 - w2^2 + w3^2 - w4^2)").depends(W_ALL),
        OMEGA_R "Omega_r": output("rad/s", "Residual rotor speed Omega_r = w1 - w2 + w3 - w4 (gyroscopic term)").depends(W_ALL),
        F1 "f1": output("N", "Rotor 1 thrust b w1^2").depends(&[vr::OMEGA1, vr::OMEGA1_ROTOR]),
        F2 "f2": output("N", "Rotor 2 thrust b w2^2").depends(&[vr::OMEGA2, vr::OMEGA2_ROTOR]),
        F3 "f3": output("N", "Rotor 3 thrust b w3^2").depends(&[vr::OMEGA3, vr::OMEGA3_ROTOR]),
        F4 "f4": output("N", "Rotor 4 thrust b w4^2").depends(&[vr::OMEGA4, vr::OMEGA4_ROTOR]),
        TAU1 "tau1": output("N.m", "Rotor 1 reaction torque d w1^2").depends(&[vr::OMEGA1, vr::OMEGA1_ROTOR]),
        TAU2 "tau2": output("N.m", "Rotor 2 reaction torque d w2^2").depends(&[vr::OMEGA2, vr::OMEGA2_ROTOR]),
        TAU3 "tau3": output("N.m", "Rotor 3 reaction torque d w3^2").depends(&[vr::OMEGA3, vr::OMEGA3_ROTOR]),
        TAU4 "tau4": output("N.m", "Rotor 4 reaction torque d w4^2").depends(&[vr::OMEGA4, vr::OMEGA4_ROTOR]),
        // ---- parameters: Table 1 ------------------------------------------------------------
        MASS "mass": param(0.650, "kg", "Mass m (> 0)").gt(0.0),
        ARM_LENGTH "arm_length": param(0.235, "m", "Arm length l, centre of mass to rotor (> 0)").gt(0.0),
        THRUST_COEFF "thrust_coeff": param(2.980e-6, "N.s2", "Thrust coefficient b (> 0)").gt(0.0),
        TORQUE_COEFF "torque_coeff": param(7.5e-7, "N.m.s2", "Drag (reaction torque) coefficient d (> 0)").gt(0.0),
        ROTOR_INERTIA "rotor_inertia": param(3.357e-5, "kg.m2", "Rotor inertia Jr (>= 0)").ge(0.0),
        IX "Ix": param(7.5e-3, "kg.m2", "Airframe inertia about x, roll (> 0)").gt(0.0),
        IY "Iy": param(7.5e-3, "kg.m2", "Airframe inertia about y, pitch (> 0)").gt(0.0),
        IZ "Iz": param(1.3e-3, "kg.m2", "Airframe inertia about z, yaw (> 0)").gt(0.0),
        AX "Ax": param(0.25, "kg/s", "Linear drag coefficient along x (>= 0)").ge(0.0),
        AY "Ay": param(0.25, "kg/s", "Linear drag coefficient along y (>= 0)").ge(0.0),
        AZ "Az": param(0.25, "kg/s", "Linear drag coefficient along z (>= 0)").ge(0.0),
        G "g": param(9.81, "m/s2", "Gravitational acceleration, acting in -z (>= 0)").ge(0.0),
        // ---- parameters: initial state ------------------------------------------------------
        X0 "x0": param(0.0, "m", "Initial x"),
        Y0 "y0": param(2.0, "m", "Initial y"),
        Z0 "z0": param(0.0, "m", "Initial z (0: on the ground; must be >= 0 with ground_contact)"),
        PHI0 "phi0": param(0.0, "rad", "Initial roll angle"),
        THETA0 "theta0": param(0.0, "rad", "Initial pitch angle"),
        PSI0 "psi0": param(0.0, "rad", "Initial yaw angle"),
        VX0 "vx0": param(0.0, "m/s", "Initial velocity dx/dt"),
        VY0 "vy0": param(0.0, "m/s", "Initial velocity dy/dt"),
        VZ0 "vz0": param(0.0, "m/s", "Initial velocity dz/dt"),
        PHI_DOT0 "phi_dot0": param(0.0, "rad/s", "Initial roll-angle rate"),
        THETA_DOT0 "theta_dot0": param(0.0, "rad/s", "Initial pitch-angle rate"),
        PSI_DOT0 "psi_dot0": param(0.0, "rad/s", "Initial yaw-angle rate"),
        // ---- parameters: disturbances -------------------------------------------------------
        DISTURBANCES "disturbances": bool_param(true, "Built-in disturbance profiles on (true) or off (false); the d_ext_* inputs act either way"),
        DIST_GAIN_X "dist_gain_x": gain("Scale of the built-in x profile sin(0.1 t)"),
        DIST_GAIN_Y "dist_gain_y": gain("Scale of the built-in y profile (step of 1 at t = 50 s)"),
        DIST_GAIN_Z "dist_gain_z": gain("Scale of the built-in z profile (ramp 0.1 + 0.01 t until t = 100 s)"),
        DIST_GAIN_PHI "dist_gain_phi": gain("Scale of the built-in roll profile (Gaussian, mean 0.75, variance 0.1, held 15 s)"),
        DIST_GAIN_THETA "dist_gain_theta": gain("Scale of the built-in pitch profile (uniform on [-0.5, 0.5], held 15 s)"),
        DIST_GAIN_PSI "dist_gain_psi": gain("Scale of the built-in yaw profile (band-limited white noise, power 0.05, Ts 1 s)"),
        DISTURBANCE_SEED "disturbance_seed": int_param(1, "Seed of the random disturbance profiles (one ChaCha8 stream per channel)"),
        // ---- parameters: sensor -------------------------------------------------------------
        NOISE_STD_POS "noise_std_pos": param(0.0, "m", "Standard deviation of the position measurement noise").ge(0.0),
        NOISE_STD_ATT "noise_std_att": param(0.0, "rad", "Standard deviation of the attitude measurement noise").ge(0.0),
        NOISE_SEED "noise_seed": int_param(2, "Seed of the measurement noise (one ChaCha8 stream)"),
        // ---- parameters: limits and numerics ------------------------------------------------
        OMEGA_MAX "omega_max": param(1500.0, "rad/s", "Largest rotor speed the plant applies (inputs are clamped to [0, omega_max]; > 0)").gt(0.0),
        GROUND_CONTACT "ground_contact": bool_param(true, "Ground at z = 0: the vehicle rests on it and lands inelastically"),
        MAX_INTERNAL_STEP "max_internal_step": param(1e-3, "s", "Largest internal RK4 step (> 0); steps also end at every disturbance jump").gt(0.0),
        // ---- outputs added beyond docs/interface.md ----------------------------------------------
        ON_GROUND "on_ground": bool_output("True while the vehicle is in contact with the ground (ground_contact on, z <= 0, vz <= 0)"),
        MAX_PITCH "max_pitch": param(std::f64::consts::FRAC_PI_2, "rad", "Validity limit on |theta| (> 0): a step that reaches it is discarded (fmi2Discard); pi/2 is the gimbal lock of the Euler angles of eq. 1, a larger value lets the equations run past it").gt(0.0),
        // ---- actuators and sensor (issue 13): appended, so no earlier reference moves -------
        OMEGA1_APPLIED "omega1_applied": output("rad/s", "Rotor 1 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau > 0)").depends(&[vr::OMEGA1, vr::OMEGA1_ROTOR]),
        OMEGA2_APPLIED "omega2_applied": output("rad/s", "Rotor 2 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau > 0)").depends(&[vr::OMEGA2, vr::OMEGA2_ROTOR]),
        OMEGA3_APPLIED "omega3_applied": output("rad/s", "Rotor 3 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau > 0)").depends(&[vr::OMEGA3, vr::OMEGA3_ROTOR]),
        OMEGA4_APPLIED "omega4_applied": output("rad/s", "Rotor 4 speed applied now: the clamped command (motor_tau = 0) or the lagged rotor state (motor_tau > 0)").depends(&[vr::OMEGA4, vr::OMEGA4_ROTOR]),
        MOTOR_TAU "motor_tau": param(0.0, "s", "Rotor time constant tau (>= 0): tau w' = clamp(omega_cmd) - w; 0 applies the clamped command at once; rotors start at the clamped command of initialization").ge(0.0),
        SENSOR_DELAY_SAMPLES "sensor_delay_samples": int_param(0, "Sensor delay in communication points (0..1000): meas_* at point k is the measurement taken at point k - N; the first measurement is repeated until N points exist").range(0.0, MAX_SENSOR_DELAY_SAMPLES as f64),
        // ---- wind (issue 23): appended, so no earlier reference moves -----------------------
        WIND_X "wind_x": input(0.0, "m/s", "Wind velocity, x (inertial frame): the linear drag acts on vx - wind_x (0: still air, the paper's model)"),
        WIND_Y "wind_y": input(0.0, "m/s", "Wind velocity, y (inertial frame): the linear drag acts on vy - wind_y"),
        WIND_Z "wind_z": input(0.0, "m/s", "Wind velocity, z (inertial frame, up): the linear drag acts on vz - wind_z"),
        // ---- Model Exchange: appended, so no earlier reference moves ----------------------
        // The rotor-lag states. Co-Simulation writes the applied speeds into them at every
        // communication point and at initialization.
        OMEGA1_ROTOR "omega1_rotor": rotor_state("Rotor 1 speed state w1 of the lag tau w' = clamp(omega1) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)"),
        OMEGA2_ROTOR "omega2_rotor": rotor_state("Rotor 2 speed state w2 of the lag tau w' = clamp(omega2) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)"),
        OMEGA3_ROTOR "omega3_rotor": rotor_state("Rotor 3 speed state w3 of the lag tau w' = clamp(omega3) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)"),
        OMEGA4_ROTOR "omega4_rotor": rotor_state("Rotor 4 speed state w4 of the lag tau w' = clamp(omega4) - w (docs/model.md, Rotor dynamics); Model Exchange: a continuous state; with motor_tau = 0 unused by the dynamics (derivative 0: it keeps its initial value, the clamped command of initialization)"),
        // The state derivatives, in state order: the 12 rigid-body states in the paper's order
        // (vr::STATE), then the 4 rotors. `.depends`: the inputs and states each one depends on
        // structurally in flight, the union of both rotor regimes (commands when motor_tau = 0,
        // rotor states when > 0), sorted by value reference; resting on the ground zeroes all
        // of them (a piecewise-constant switch, not listed).
        DER_PHI "der(phi)": derivative(vr::PHI, "rad/s", "Roll-angle rate dphi/dt = phi_dot (eq. 1: x1' = x2); 0 while resting on the ground").depends(&[vr::PHI_DOT]),
        DER_PHI_DOT "der(phi_dot)": derivative(vr::PHI_DOT, "rad/s2", "Roll angular acceleration (eq. 1: phi_ddot = theta_dot psi_dot (Iy - Iz)/Ix + theta_dot Omega_r Jr/Ix + (l/Ix) U_phi + d_phi); 0 while resting on the ground").depends(&[vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4, vr::D_EXT_PHI, vr::THETA_DOT, vr::PSI_DOT, vr::OMEGA1_ROTOR, vr::OMEGA2_ROTOR, vr::OMEGA3_ROTOR, vr::OMEGA4_ROTOR]),
        DER_THETA "der(theta)": derivative(vr::THETA, "rad/s", "Pitch-angle rate dtheta/dt = theta_dot (eq. 1: x3' = x4); 0 while resting on the ground").depends(&[vr::THETA_DOT]),
        DER_THETA_DOT "der(theta_dot)": derivative(vr::THETA_DOT, "rad/s2", "Pitch angular acceleration (eq. 1: theta_ddot = phi_dot psi_dot (Iz - Ix)/Iy - phi_dot Omega_r Jr/Iy + (l/Iy) U_theta + d_theta); 0 while resting on the ground").depends(&[vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4, vr::D_EXT_THETA, vr::PHI_DOT, vr::PSI_DOT, vr::OMEGA1_ROTOR, vr::OMEGA2_ROTOR, vr::OMEGA3_ROTOR, vr::OMEGA4_ROTOR]),
        DER_PSI "der(psi)": derivative(vr::PSI, "rad/s", "Yaw-angle rate dpsi/dt = psi_dot (eq. 1: x5' = x6); 0 while resting on the ground").depends(&[vr::PSI_DOT]),
        DER_PSI_DOT "der(psi_dot)": derivative(vr::PSI_DOT, "rad/s2", "Yaw angular acceleration (eq. 1: psi_ddot = phi_dot theta_dot (Ix - Iy)/Iz + U_psi/Iz + d_psi); 0 while resting on the ground").depends(&[vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4, vr::D_EXT_PSI, vr::PHI_DOT, vr::THETA_DOT, vr::OMEGA1_ROTOR, vr::OMEGA2_ROTOR, vr::OMEGA3_ROTOR, vr::OMEGA4_ROTOR]),
        DER_X "der(x)": derivative(vr::X, "m/s", "Velocity dx/dt = vx (eq. 1: x7' = x8); 0 while resting on the ground").depends(&[vr::VX]),
        DER_VX "der(vx)": derivative(vr::VX, "m/s2", "Acceleration x (eq. 1: x_ddot = (cos phi sin theta cos psi + sin phi sin psi) U_p/m - (Ax/m) (vx - wind_x) + d_x); 0 while resting on the ground").depends(&[vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4, vr::D_EXT_X, vr::VX, vr::PHI, vr::THETA, vr::PSI, vr::WIND_X, vr::OMEGA1_ROTOR, vr::OMEGA2_ROTOR, vr::OMEGA3_ROTOR, vr::OMEGA4_ROTOR]),
        DER_Y "der(y)": derivative(vr::Y, "m/s", "Velocity dy/dt = vy (eq. 1: x9' = x10); 0 while resting on the ground").depends(&[vr::VY]),
        DER_VY "der(vy)": derivative(vr::VY, "m/s2", "Acceleration y (eq. 1: y_ddot = (cos phi sin theta sin psi - sin phi cos psi) U_p/m - (Ay/m) (vy - wind_y) + d_y); 0 while resting on the ground").depends(&[vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4, vr::D_EXT_Y, vr::VY, vr::PHI, vr::THETA, vr::PSI, vr::WIND_Y, vr::OMEGA1_ROTOR, vr::OMEGA2_ROTOR, vr::OMEGA3_ROTOR, vr::OMEGA4_ROTOR]),
        DER_Z "der(z)": derivative(vr::Z, "m/s", "Velocity dz/dt = vz (eq. 1: x11' = x12); 0 while resting on the ground").depends(&[vr::VZ]),
        DER_VZ "der(vz)": derivative(vr::VZ, "m/s2", "Acceleration z (eq. 1: z_ddot = (cos phi cos theta) U_p/m - g - (Az/m) (vz - wind_z) + d_z); 0 while resting on the ground").depends(&[vr::OMEGA1, vr::OMEGA2, vr::OMEGA3, vr::OMEGA4, vr::D_EXT_Z, vr::VZ, vr::PHI, vr::THETA, vr::WIND_Z, vr::OMEGA1_ROTOR, vr::OMEGA2_ROTOR, vr::OMEGA3_ROTOR, vr::OMEGA4_ROTOR]),
        DER_OMEGA1_ROTOR "der(omega1_rotor)": derivative(vr::OMEGA1_ROTOR, "rad/s2", "Rotor 1 acceleration (docs/model.md, Rotor dynamics: tau w1' = clamp(omega1) - w1; 0 when motor_tau = 0)").depends(&[vr::OMEGA1, vr::OMEGA1_ROTOR]),
        DER_OMEGA2_ROTOR "der(omega2_rotor)": derivative(vr::OMEGA2_ROTOR, "rad/s2", "Rotor 2 acceleration (docs/model.md, Rotor dynamics: tau w2' = clamp(omega2) - w2; 0 when motor_tau = 0)").depends(&[vr::OMEGA2, vr::OMEGA2_ROTOR]),
        DER_OMEGA3_ROTOR "der(omega3_rotor)": derivative(vr::OMEGA3_ROTOR, "rad/s2", "Rotor 3 acceleration (docs/model.md, Rotor dynamics: tau w3' = clamp(omega3) - w3; 0 when motor_tau = 0)").depends(&[vr::OMEGA3, vr::OMEGA3_ROTOR]),
        DER_OMEGA4_ROTOR "der(omega4_rotor)": derivative(vr::OMEGA4_ROTOR, "rad/s2", "Rotor 4 acceleration (docs/model.md, Rotor dynamics: tau w4' = clamp(omega4) - w4; 0 when motor_tau = 0)").depends(&[vr::OMEGA4, vr::OMEGA4_ROTOR]),
        // The event indicators (Model Exchange state events).
        EVENT_GROUND "event_ground": event_indicator("Ground contact: in flight z (touchdown when it reaches 0); on the ground the free vertical acceleration at rest, air-relative (lift-off when it becomes positive)"),
        EVENT_PITCH_UP "event_pitch_up": event_indicator("Pitch validity: max_pitch - theta (the simulation terminates when it reaches 0)").unit("rad"),
        EVENT_PITCH_DOWN "event_pitch_down": event_indicator("Pitch validity: max_pitch + theta (the simulation terminates when it reaches 0)").unit("rad"),
        SENSOR_PERIOD "sensor_period": param(1e-3, "s", "Model Exchange only: the sensor's sample period (> 0): with noise or a delay, meas_* are sampled at t0 + k sensor_period and held between samples (sensor_delay_samples counts samples); an ideal sensor is continuous. Co-Simulation samples at every communication point and ignores it").gt(0.0),
    ];
}

fmi_cs::parameters! {
    table: VARIABLES, vr: vr, wording: Relations;

    /// The parameters the plant reads at initialization ([`fmi_cs::Parameters::read`]
    /// checks every parameter of the table first). The tunable `dist_gain_*` are read at every
    /// step instead.
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct PlantParameters {
        /// The physical parameters (Table 1) and the ground switch.
        pub p: Params = _,
        pub omega_max: f64 = OMEGA_MAX,
        pub max_internal_step: f64 = MAX_INTERNAL_STEP,
        pub max_pitch: f64 = MAX_PITCH,
        /// The initial state, in the paper's order (as [`vr::STATE0`]).
        pub x0: State = [PHI0, PHI_DOT0, THETA0, THETA_DOT0, PSI0, PSI_DOT0, X0, VX0, Y0, VY0, Z0, VZ0],
        pub disturbances: bool = DISTURBANCES,
        pub disturbance_seed: i32 = DISTURBANCE_SEED,
        pub noise_seed: i32 = NOISE_SEED,
        pub noise_std_pos: f64 = NOISE_STD_POS,
        pub noise_std_att: f64 = NOISE_STD_ATT,
        /// Rotor time constant [s] (0: no lag).
        pub motor_tau: f64 = MOTOR_TAU,
        /// Sensor delay in communication points (0..=[`MAX_SENSOR_DELAY_SAMPLES`]).
        pub sensor_delay_samples: i32 = SENSOR_DELAY_SAMPLES,
        /// Model Exchange: the sensor's sample period [s] (Co-Simulation ignores it).
        pub sensor_period: f64 = SENSOR_PERIOD,
    }
}
