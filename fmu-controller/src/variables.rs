//! The controller's variables, each declared once (name, causality, variability, type, unit,
//! start, bounds, description) with [`fmi_cs::variables!`]: the value references `vr::*`,
//! one constant per variable named exactly like the variable and numbered in declaration
//! order, and the table [`VARIABLES`] (the XML, the documentation, the set checks and the
//! parameter checks at initialization come from it). How to add a variable:
//! [`fmi_cs::declare`]; the parameters are read by [`crate::params::Params`].
//!
//! Per-channel gains are laid out in channel order `_phi _theta _psi _x _y _z`, so
//! `vr::p_phi + i` is the gain of channel `i` (checked by a test).

fmi_cs::variables! {
    /// Value references: `VARIABLES[vr::name as usize].name == "name"`.
    pub mod vr {}

    /// The table, in value-reference order.
    pub const VARIABLES = [
        meas_x: input(0.0, "m", "Measured position x (sample at the end of the coming step)"),
        meas_y: input(0.0, "m", "Measured position y (sample at the end of the coming step)"),
        meas_z: input(0.0, "m", "Measured position z (sample at the end of the coming step)"),
        meas_phi: input(0.0, "rad", "Measured roll angle phi (sample at the end of the coming step)"),
        meas_theta: input(0.0, "rad", "Measured pitch angle theta (sample at the end of the coming step)"),
        meas_psi: input(0.0, "rad", "Measured yaw angle psi (sample at the end of the coming step)"),
        vx: input(0.0, "m/s", "Velocity vx, read only when use_state_observer = false"),
        vy: input(0.0, "m/s", "Velocity vy, read only when use_state_observer = false"),
        vz: input(0.0, "m/s", "Velocity vz, read only when use_state_observer = false"),
        phi_dot: input(0.0, "rad/s", "Euler-angle rate phi_dot, read only when use_state_observer = false"),
        theta_dot: input(0.0, "rad/s", "Euler-angle rate theta_dot, read only when use_state_observer = false"),
        psi_dot: input(0.0, "rad/s", "Euler-angle rate psi_dot, read only when use_state_observer = false"),
        x_ref: input(0.0, "m", "External reference x, read only when reference = external"),
        y_ref: input(0.0, "m", "External reference y, read only when reference = external"),
        z_ref: input(0.0, "m", "External reference z, read only when reference = external"),
        psi_ref: input(0.0, "rad", "External yaw reference, read only when reference = external"),
        omega1: output("rad/s", "Rotor speed command of rotor 1, clamped to [omega_min, omega_max]"),
        omega2: output("rad/s", "Rotor speed command of rotor 2, clamped to [omega_min, omega_max]"),
        omega3: output("rad/s", "Rotor speed command of rotor 3, clamped to [omega_min, omega_max]"),
        omega4: output("rad/s", "Rotor speed command of rotor 4, clamped to [omega_min, omega_max]"),
        U_p: output("N", "Total thrust of the commanded rotor speeds"),
        U_phi: output("N", "Roll input of the commanded rotor speeds (roll torque = arm_length U_phi)"),
        U_theta: output("N", "Pitch input of the commanded rotor speeds (pitch torque = arm_length U_theta)"),
        U_psi: output("N.m", "Yaw torque of the commanded rotor speeds"),
        U_x: output("m/s2", "Virtual acceleration U_x of the position law, after the tilt and thrust limits"),
        U_y: output("m/s2", "Virtual acceleration U_y of the position law, after the tilt and thrust limits"),
        U_z: output("m/s2", "Virtual acceleration U_z of the position law, after the tilt and thrust limits"),
        phi_des: output("rad", "Desired roll from the coupling (reference of the roll command filter)"),
        theta_des: output("rad", "Desired pitch from the coupling (reference of the pitch command filter)"),
        psi_des: output("rad", "Desired yaw (the yaw reference)"),
        ref_x: output("m", "Raw reference x in use at the output's time"),
        ref_y: output("m", "Raw reference y in use at the output's time"),
        ref_z: output("m", "Raw reference z in use at the output's time"),
        x_hat: output("m", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): x"),
        vx_hat: output("m/s", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vx"),
        y_hat: output("m", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): y"),
        vy_hat: output("m/s", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vy"),
        z_hat: output("m", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): z"),
        vz_hat: output("m/s", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): vz"),
        phi_hat: output("rad", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): phi"),
        phi_dot_hat: output("rad/s", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): phi_dot"),
        theta_hat: output("rad", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): theta"),
        theta_dot_hat: output("rad/s", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): theta_dot"),
        psi_hat: output("rad", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): psi"),
        psi_dot_hat: output("rad/s", "State used by the control law (high-gain observer estimate, or measurement with use_state_observer = false): psi_dot"),
        d_hat_phi: output("rad/s2", "Disturbance-observer estimate of the roll disturbance d_phi"),
        d_hat_theta: output("rad/s2", "Disturbance-observer estimate of the pitch disturbance d_theta"),
        d_hat_psi: output("rad/s2", "Disturbance-observer estimate of the yaw disturbance d_psi"),
        d_hat_x: output("m/s2", "Disturbance-observer estimate of the x disturbance d_x"),
        d_hat_y: output("m/s2", "Disturbance-observer estimate of the y disturbance d_y"),
        d_hat_z: output("m/s2", "Disturbance-observer estimate of the z disturbance d_z"),
        z1_phi: output("rad", "Command filter output z1 (filtered reference) of the roll channel"),
        z1_theta: output("rad", "Command filter output z1 (filtered reference) of the pitch channel"),
        z1_psi: output("rad", "Command filter output z1 (filtered reference) of the yaw channel"),
        z1_x: output("m", "Command filter output z1 (filtered reference) of the x channel"),
        z1_y: output("m", "Command filter output z1 (filtered reference) of the y channel"),
        z1_z: output("m", "Command filter output z1 (filtered reference) of the z channel"),
        z2_phi: output("rad/s", "Command filter output z2 (filtered reference rate) of the roll channel"),
        z2_theta: output("rad/s", "Command filter output z2 (filtered reference rate) of the pitch channel"),
        z2_psi: output("rad/s", "Command filter output z2 (filtered reference rate) of the yaw channel"),
        z2_x: output("m/s", "Command filter output z2 (filtered reference rate) of the x channel"),
        z2_y: output("m/s", "Command filter output z2 (filtered reference rate) of the y channel"),
        z2_z: output("m/s", "Command filter output z2 (filtered reference rate) of the z channel"),
        rotor_saturated: bool_output("true when the last rotor command was clamped to [omega_min, omega_max]"),
        use_disturbance_observer: bool_param(true, "Feed the disturbance estimates d_hat into the control law (false: d_hat = 0 in the law; the observer still runs)"),
        use_state_observer: bool_param(true, "Use the high-gain observer (false: state feedback from the measured positions and angles and the rate inputs)"),
        control_law: enum_param(0, 1, "Control law: backstepping (the paper) or the cascaded PID baseline"),
        reference: enum_param(1, 1, "Reference: the paper's helix, the external inputs x_ref y_ref z_ref psi_ref, or hover"),
        model_drag: bool_param(true, "Model the linear drag -A/m v in the position observers and position laws"),
        hgo_uses_d_hat: bool_param(false, "Add d_hat to the high-gain observer's model (a documented option; the paper leaves it out)"),
        psi_helix: param(0.0, "rad", "Yaw reference on the helix and in hover"),
        hover_x: param(0.0, "m", "Hover position x (reference = hover)"),
        hover_y: param(2.0, "m", "Hover position y (reference = hover)"),
        hover_z: param(1.0, "m", "Hover position z (reference = hover)"),
        p_phi: param(20.0, "1/s", "Virtual-control gain p (nu = -p xi1 + z2), roll channel").gt(0.0),
        p_theta: param(20.0, "1/s", "Virtual-control gain p (nu = -p xi1 + z2), pitch channel").gt(0.0),
        p_psi: param(20.0, "1/s", "Virtual-control gain p (nu = -p xi1 + z2), yaw channel").gt(0.0),
        p_x: param(2.0, "1/s", "Virtual-control gain p (nu = -p xi1 + z2), x channel").gt(0.0),
        p_y: param(2.0, "1/s", "Virtual-control gain p (nu = -p xi1 + z2), y channel").gt(0.0),
        p_z: param(2.0, "1/s", "Virtual-control gain p (nu = -p xi1 + z2), z channel").gt(0.0),
        k_phi: param(5.0, "1/s", "Control gain k of the second error xi2, roll channel").gt(0.0),
        k_theta: param(5.0, "1/s", "Control gain k of the second error xi2, pitch channel").gt(0.0),
        k_psi: param(5.0, "1/s", "Control gain k of the second error xi2, yaw channel").gt(0.0),
        k_x: param(2.0, "1/s", "Control gain k of the second error xi2, x channel").gt(0.0),
        k_y: param(2.0, "1/s", "Control gain k of the second error xi2, y channel").gt(0.0),
        k_z: param(2.0, "1/s", "Control gain k of the second error xi2, z channel").gt(0.0),
        beta1_phi: param(1.0, "1", "High-gain observer gain beta1, roll channel").gt(0.0),
        beta1_theta: param(1.0, "1", "High-gain observer gain beta1, pitch channel").gt(0.0),
        beta1_psi: param(1.0, "1", "High-gain observer gain beta1, yaw channel").gt(0.0),
        beta1_x: param(1.0, "1", "High-gain observer gain beta1, x channel").gt(0.0),
        beta1_y: param(1.0, "1", "High-gain observer gain beta1, y channel").gt(0.0),
        beta1_z: param(1.0, "1", "High-gain observer gain beta1, z channel").gt(0.0),
        beta2_phi: param(2.0, "1", "High-gain observer gain beta2, roll channel").gt(0.0),
        beta2_theta: param(2.0, "1", "High-gain observer gain beta2, pitch channel").gt(0.0),
        beta2_psi: param(2.0, "1", "High-gain observer gain beta2, yaw channel").gt(0.0),
        beta2_x: param(2.0, "1", "High-gain observer gain beta2, x channel").gt(0.0),
        beta2_y: param(2.0, "1", "High-gain observer gain beta2, y channel").gt(0.0),
        beta2_z: param(2.0, "1", "High-gain observer gain beta2, z channel").gt(0.0),
        eps_phi: param(1e-5, "s", "High-gain observer parameter eps (> 0), roll channel").gt(0.0),
        eps_theta: param(1e-5, "s", "High-gain observer parameter eps (> 0), pitch channel").gt(0.0),
        eps_psi: param(1e-5, "s", "High-gain observer parameter eps (> 0), yaw channel").gt(0.0),
        eps_x: param(1e-5, "s", "High-gain observer parameter eps (> 0), x channel").gt(0.0),
        eps_y: param(1e-5, "s", "High-gain observer parameter eps (> 0), y channel").gt(0.0),
        eps_z: param(1e-5, "s", "High-gain observer parameter eps (> 0), z channel").gt(0.0),
        m1_phi: param(5.0, "sqrt(rad)/s", "Command-filter (Levant) gain m1, roll channel").gt(0.0),
        m1_theta: param(5.0, "sqrt(rad)/s", "Command-filter (Levant) gain m1, pitch channel").gt(0.0),
        m1_psi: param(5.0, "sqrt(rad)/s", "Command-filter (Levant) gain m1, yaw channel").gt(0.0),
        m1_x: param(1.5, "sqrt(m)/s", "Command-filter (Levant) gain m1, x channel").gt(0.0),
        m1_y: param(1.5, "sqrt(m)/s", "Command-filter (Levant) gain m1, y channel").gt(0.0),
        m1_z: param(1.5, "sqrt(m)/s", "Command-filter (Levant) gain m1, z channel").gt(0.0),
        m2_phi: param(10.0, "rad/s2", "Command-filter (Levant) gain m2 (must exceed the reference's max |r''|), roll channel").gt(0.0),
        m2_theta: param(10.0, "rad/s2", "Command-filter (Levant) gain m2 (must exceed the reference's max |r''|), pitch channel").gt(0.0),
        m2_psi: param(10.0, "rad/s2", "Command-filter (Levant) gain m2 (must exceed the reference's max |r''|), yaw channel").gt(0.0),
        m2_x: param(1.0, "m/s2", "Command-filter (Levant) gain m2 (must exceed the reference's max |r''|), x channel").gt(0.0),
        m2_y: param(1.0, "m/s2", "Command-filter (Levant) gain m2 (must exceed the reference's max |r''|), y channel").gt(0.0),
        m2_z: param(1.0, "m/s2", "Command-filter (Levant) gain m2 (must exceed the reference's max |r''|), z channel").gt(0.0),
        lambda_phi: param(10.0, "1/s", "Disturbance-observer gain lambda (d_hat' = lambda (d - d_hat)), roll channel").gt(0.0),
        lambda_theta: param(10.0, "1/s", "Disturbance-observer gain lambda (d_hat' = lambda (d - d_hat)), pitch channel").gt(0.0),
        lambda_psi: param(10.0, "1/s", "Disturbance-observer gain lambda (d_hat' = lambda (d - d_hat)), yaw channel").gt(0.0),
        lambda_x: param(2.0, "1/s", "Disturbance-observer gain lambda (d_hat' = lambda (d - d_hat)), x channel").gt(0.0),
        lambda_y: param(2.0, "1/s", "Disturbance-observer gain lambda (d_hat' = lambda (d - d_hat)), y channel").gt(0.0),
        lambda_z: param(2.0, "1/s", "Disturbance-observer gain lambda (d_hat' = lambda (d - d_hat)), z channel").gt(0.0),
        tau: param(0.1, "s", "Time constant of the dynamic-surface filters (> 0)").gt(0.0),
        mass: param(0.650, "kg", "Nominal mass (controller's model, Table 1)").gt(0.0),
        arm_length: param(0.235, "m", "Nominal arm length l (controller's model, Table 1)").gt(0.0),
        thrust_coeff: param(2.980e-6, "N.s2", "Nominal thrust coefficient b (controller's model, Table 1)").gt(0.0),
        torque_coeff: param(7.5e-7, "N.m.s2", "Nominal rotor torque coefficient d (controller's model, Table 1)").gt(0.0),
        rotor_inertia: param(3.357e-5, "kg.m2", "Nominal rotor inertia Jr (controller's model, Table 1)").ge(0.0),
        Ix: param(7.5e-3, "kg.m2", "Nominal roll inertia (controller's model, Table 1)").gt(0.0),
        Iy: param(7.5e-3, "kg.m2", "Nominal pitch inertia (controller's model, Table 1)").gt(0.0),
        Iz: param(1.3e-3, "kg.m2", "Nominal yaw inertia (controller's model, Table 1)").gt(0.0),
        Ax: param(0.25, "kg/s", "Nominal linear drag coefficient x (controller's model, Table 1)").ge(0.0),
        Ay: param(0.25, "kg/s", "Nominal linear drag coefficient y (controller's model, Table 1)").ge(0.0),
        Az: param(0.25, "kg/s", "Nominal linear drag coefficient z (controller's model, Table 1)").ge(0.0),
        g: param(9.81, "m/s2", "Gravity (controller's model, Table 1)").gt(0.0),
        omega_min: param(0.0, "rad/s", "Lowest rotor speed commanded").ge(0.0),
        omega_max: param(1500.0, "rad/s", "Highest rotor speed commanded").ge(0.0),
        tilt_max: param(0.5, "rad", "Tilt limit of the coupling (angle between thrust and vertical)").gt(0.0).le(std::f64::consts::FRAC_PI_2),
        accel_z_min: param(2.0, "m/s2", "Lower limit of U_z + g in the coupling (> 0)").gt(0.0),
        accel_z_max: param(19.62, "m/s2", "Upper limit of U_z + g in the coupling").ge(0.0),
        max_internal_step: param(1e-3, "s", "Longest internal step of the observers and filters within a communication step").gt(0.0),
        pid_kp_phi: param(400.0, "1/s2", "PID baseline, proportional gain, roll channel").ge(0.0),
        pid_kp_theta: param(400.0, "1/s2", "PID baseline, proportional gain, pitch channel").ge(0.0),
        pid_kp_psi: param(100.0, "1/s2", "PID baseline, proportional gain, yaw channel").ge(0.0),
        pid_kp_x: param(4.0, "1/s2", "PID baseline, proportional gain, x channel").ge(0.0),
        pid_kp_y: param(4.0, "1/s2", "PID baseline, proportional gain, y channel").ge(0.0),
        pid_kp_z: param(4.0, "1/s2", "PID baseline, proportional gain, z channel").ge(0.0),
        pid_ki_phi: param(400.0, "1/s3", "PID baseline, integral gain, roll channel").ge(0.0),
        pid_ki_theta: param(400.0, "1/s3", "PID baseline, integral gain, pitch channel").ge(0.0),
        pid_ki_psi: param(50.0, "1/s3", "PID baseline, integral gain, yaw channel").ge(0.0),
        pid_ki_x: param(1.0, "1/s3", "PID baseline, integral gain, x channel").ge(0.0),
        pid_ki_y: param(1.0, "1/s3", "PID baseline, integral gain, y channel").ge(0.0),
        pid_ki_z: param(2.0, "1/s3", "PID baseline, integral gain, z channel").ge(0.0),
        pid_kd_phi: param(40.0, "1/s", "PID baseline, derivative gain, roll channel").ge(0.0),
        pid_kd_theta: param(40.0, "1/s", "PID baseline, derivative gain, pitch channel").ge(0.0),
        pid_kd_psi: param(20.0, "1/s", "PID baseline, derivative gain, yaw channel").ge(0.0),
        pid_kd_x: param(3.0, "1/s", "PID baseline, derivative gain, x channel").ge(0.0),
        pid_kd_y: param(3.0, "1/s", "PID baseline, derivative gain, y channel").ge(0.0),
        pid_kd_z: param(3.0, "1/s", "PID baseline, derivative gain, z channel").ge(0.0),
        // additions (issue 13): the adaptive HGO (adaptive_eps.rs), after the existing rows so
        // that no existing value reference moves
        eps_hat_phi: output("s", "High-gain observer eps in use (adaptive: max(eps_phi, c sqrt(sigma_hat_phi))), roll channel"),
        eps_hat_theta: output("s", "High-gain observer eps in use (adaptive: max(eps_theta, c sqrt(sigma_hat_theta))), pitch channel"),
        eps_hat_psi: output("s", "High-gain observer eps in use (adaptive: max(eps_psi, c sqrt(sigma_hat_psi))), yaw channel"),
        eps_hat_x: output("s", "High-gain observer eps in use (adaptive: max(eps_x, c sqrt(sigma_hat_x))), x channel"),
        eps_hat_y: output("s", "High-gain observer eps in use (adaptive: max(eps_y, c sqrt(sigma_hat_y))), y channel"),
        eps_hat_z: output("s", "High-gain observer eps in use (adaptive: max(eps_z, c sqrt(sigma_hat_z))), z channel"),
        sigma_hat_phi: output("rad", "Measurement-noise standard deviation estimated from the samples (model-corrected second differences), roll channel"),
        sigma_hat_theta: output("rad", "Measurement-noise standard deviation estimated from the samples (model-corrected second differences), pitch channel"),
        sigma_hat_psi: output("rad", "Measurement-noise standard deviation estimated from the samples (model-corrected second differences), yaw channel"),
        sigma_hat_x: output("m", "Measurement-noise standard deviation estimated from the samples (model-corrected second differences), x channel"),
        sigma_hat_y: output("m", "Measurement-noise standard deviation estimated from the samples (model-corrected second differences), y channel"),
        sigma_hat_z: output("m", "Measurement-noise standard deviation estimated from the samples (model-corrected second differences), z channel"),
        hgo_c_pos: param(0.35, "s/sqrt(m)", "Adaptive HGO gain of the position channels: eps = max(eps_*, hgo_c_pos sqrt(sigma_hat)); 0: fixed eps_* (the paper)").ge(0.0),
        hgo_c_att: param(0.3, "s/sqrt(rad)", "Adaptive HGO gain of the attitude channels: eps = max(eps_*, hgo_c_att sqrt(sigma_hat)); 0: fixed eps_* (the paper)").ge(0.0),
        hgo_noise_tau: param(2.0, "s", "Time constant of the noise-variance filter of the adaptive HGO (> 0)").gt(0.0),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::channel::CHANNELS;

    #[test]
    fn table_is_consistent() {
        assert_eq!(VARIABLES.len(), vr::NAMES.len());
        for (i, v) in VARIABLES.iter().enumerate() {
            assert_eq!(v.vr as usize, i, "{}", v.name);
            assert_eq!(v.name, vr::NAMES[i]);
            if v.causality == fmi_cs::Causality::Output {
                assert!(v.depends_on.is_empty(), "{} has direct feedthrough", v.name);
            }
        }
        for first in [
            "p",
            "k",
            "beta1",
            "beta2",
            "eps",
            "m1",
            "m2",
            "lambda",
            "d_hat",
            "z1",
            "z2",
            "pid_kp",
            "pid_ki",
            "pid_kd",
            "eps_hat",
            "sigma_hat",
        ] {
            let base = fmi_cs::find_var(VARIABLES, &format!("{first}_phi"))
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
            assert!(fmi_cs::find_var(VARIABLES, n).is_some(), "missing {n}");
        }
        for g in ["p", "k", "beta1", "beta2", "eps", "m1", "m2", "lambda"] {
            for c in CHANNELS {
                assert!(fmi_cs::find_var(VARIABLES, &format!("{g}_{c}")).is_some());
            }
        }
    }
}
