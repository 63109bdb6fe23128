//! Every column name the figures of merit and the verdict read, in one table: the contract's
//! roles (the true position, the reference the controller used, its estimates, ...) and the
//! CSV column that holds each (`<component>.<variable>`, docs/scenario-format.md "Output").
//!
//! The components are the plant and the controller of `systems/quadrotor.json`, named once
//! below ([`PLANT`], [`CONTROLLER`] and the two macros that prefix a variable with them): a
//! system whose components have other names maps the roles here, and nothing else in the
//! metrics (`crate::metrics`), the verdict (`crate::verdict`) or their Python face
//! (`quadsim_native.metrics`, `quadsim.metrics`) changes.

/// `plant.<variable>`: a column of the component that is the vehicle.
macro_rules! plant {
    ($v:literal) => {
        concat!("plant.", $v)
    };
}

/// `controller.<variable>`: a column of the component that is the controller.
macro_rules! controller {
    ($v:literal) => {
        concat!("controller.", $v)
    };
}

/// The vehicle's component name (as in [`plant!`]).
pub const PLANT: &str = "plant";
/// The controller's component name (as in [`controller!`]); its start values give the rotor
/// speed bounds of [`OMEGA_BOUNDS`].
pub const CONTROLLER: &str = "controller";

/// The first column of every run: the communication point.
pub const TIME: &str = "time";

/// The axes and the angles, as the summary's keys name them.
pub const AXES: [&str; 3] = ["x", "y", "z"];
pub const ANGLES: [&str; 3] = ["phi", "theta", "psi"];

/// The true position, per axis.
pub const POSITION: [&str; 3] = [plant!("x"), plant!("y"), plant!("z")];
/// The reference the controller used, per axis.
pub const REFERENCE: [&str; 3] = [
    controller!("ref_x"),
    controller!("ref_y"),
    controller!("ref_z"),
];
/// The controller's estimate of the position, per axis.
pub const POSITION_ESTIMATE: [&str; 3] = [
    controller!("x_hat"),
    controller!("y_hat"),
    controller!("z_hat"),
];
/// The true attitude, per angle (roll, pitch, yaw).
pub const ATTITUDE: [&str; 3] = [plant!("phi"), plant!("theta"), plant!("psi")];
/// The attitude the position loop asks for, per angle.
pub const ATTITUDE_DESIRED: [&str; 3] = [
    controller!("phi_des"),
    controller!("theta_des"),
    controller!("psi_des"),
];
/// The controller's estimate of the attitude, per angle.
pub const ATTITUDE_ESTIMATE: [&str; 3] = [
    controller!("phi_hat"),
    controller!("theta_hat"),
    controller!("psi_hat"),
];
/// Roll and pitch (the tilt).
pub const ROLL: &str = ATTITUDE[0];
pub const PITCH: &str = ATTITUDE[1];

/// One state estimate: the summary's key, the true state's name, the estimate's column and
/// the true state's column.
macro_rules! estimate {
    ($k:literal, $v:literal) => {
        ($k, $v, controller!($k), plant!($v))
    };
}

/// The controller's state estimates (HGO, or the sensors under state feedback) against the
/// plant's true states: (key, true state, estimate column, true column).
pub const ESTIMATES: [(&str, &str, &str, &str); 12] = [
    estimate!("x_hat", "x"),
    estimate!("vx_hat", "vx"),
    estimate!("y_hat", "y"),
    estimate!("vy_hat", "vy"),
    estimate!("z_hat", "z"),
    estimate!("vz_hat", "vz"),
    estimate!("phi_hat", "phi"),
    estimate!("phi_dot_hat", "phi_dot"),
    estimate!("theta_hat", "theta"),
    estimate!("theta_dot_hat", "theta_dot"),
    estimate!("psi_hat", "psi"),
    estimate!("psi_dot_hat", "psi_dot"),
];

/// The disturbance observer of each channel: (channel, estimate column, the plant's true
/// disturbance column).
pub const DISTURBANCES: [(&str, &str, &str); 6] = [
    ("x", controller!("d_hat_x"), plant!("d_x")),
    ("y", controller!("d_hat_y"), plant!("d_y")),
    ("z", controller!("d_hat_z"), plant!("d_z")),
    ("phi", controller!("d_hat_phi"), plant!("d_phi")),
    ("theta", controller!("d_hat_theta"), plant!("d_theta")),
    ("psi", controller!("d_hat_psi"), plant!("d_psi")),
];

/// The control inputs: (name, column); the first is the thrust whose square the control
/// effort integrates.
pub const CONTROL_INPUTS: [(&str, &str); 4] = [
    ("U_p", controller!("U_p")),
    ("U_phi", controller!("U_phi")),
    ("U_theta", controller!("U_theta")),
    ("U_psi", controller!("U_psi")),
];

/// 1 in a row where a rotor speed is at its bound.
pub const ROTOR_SATURATED: &str = controller!("rotor_saturated");
/// The rotor speed commands (what the saturation is read from without [`ROTOR_SATURATED`]).
pub const ROTOR_SPEEDS: [&str; 4] = [
    controller!("omega1"),
    controller!("omega2"),
    controller!("omega3"),
    controller!("omega4"),
];
/// The controller's parameters that bound the rotor speeds, with their defaults (rad/s).
pub const OMEGA_BOUNDS: [(&str, f64); 2] = [("omega_min", 0.0), ("omega_max", 1500.0)];

/// The columns the tracking limits need: the true position and the reference the controller
/// used ([`ROTOR_SATURATED`] is read when there).
pub const TRACKING_COLUMNS: [&str; 6] = [
    POSITION[0],
    POSITION[1],
    POSITION[2],
    REFERENCE[0],
    REFERENCE[1],
    REFERENCE[2],
];

/// The columns of the verdict (a flight that records them gets one: `quadsim.master`'s
/// `flight_summary`).
pub const VERDICT_COLUMNS: [&str; 8] = [
    TIME,
    POSITION[0],
    POSITION[1],
    POSITION[2],
    REFERENCE[0],
    REFERENCE[1],
    REFERENCE[2],
    ROTOR_SATURATED,
];

/// The columns a campaign flight records, what its table row needs (docs/campaigns.md).
pub const FLIGHT_COLUMNS: [&str; 9] = [
    POSITION[0],
    POSITION[1],
    POSITION[2],
    ROLL,
    PITCH,
    REFERENCE[0],
    REFERENCE[1],
    REFERENCE[2],
    ROTOR_SATURATED,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_roles_are_the_contract_s_columns() {
        assert_eq!(POSITION, ["plant.x", "plant.y", "plant.z"]);
        assert_eq!(REFERENCE[2], "controller.ref_z");
        assert_eq!(ROTOR_SATURATED, "controller.rotor_saturated");
        assert_eq!(
            ESTIMATES[7],
            (
                "phi_dot_hat",
                "phi_dot",
                "controller.phi_dot_hat",
                "plant.phi_dot"
            )
        );
        assert_eq!(DISTURBANCES[4].2, "plant.d_theta");
        for c in POSITION.iter().chain(&ATTITUDE) {
            assert!(c.starts_with(PLANT));
        }
        for c in REFERENCE.iter().chain(&ROTOR_SPEEDS) {
            assert!(c.starts_with(CONTROLLER));
        }
    }
}
