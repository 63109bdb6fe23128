//! Position -> attitude coupling (docs/model.md "Coupling", paper eq. `eq:Pos_U1`), with limits on
//! the vertical acceleration `U_z + g` and on the tilt.
//!
//! ```text
//! theta_des = atan( (U_x cos psi_des + U_y sin psi_des) / (U_z + g) )
//! phi_des   = atan( (U_x sin psi_des - U_y cos psi_des) cos theta_des / (U_z + g) )
//! U_p       = m (U_z + g) / (cos phi_des cos theta_des)
//! ```
//!
//! These invert the plant's translational model: the thrust direction of the ZYX attitude
//! `(phi_des, theta_des, psi_des)` is parallel to `(U_x, U_y, U_z + g)`, so the tilt (angle
//! between thrust and vertical) is `atan(|(U_x, U_y)| / (U_z + g))`. The limits are applied in
//! that geometry: `U_z + g` is clamped to `[accel_z_min, accel_z_max]` (never zero or negative:
//! no division by zero, no inverted flight), then the horizontal pair is scaled down, keeping
//! its direction, so that the tilt does not exceed `tilt_max`.

/// Limits of the coupling.
#[derive(Clone, Copy, Debug)]
pub struct CouplingLimits {
    /// Lower bound of `U_z + g` [m/s2], > 0.
    pub accel_z_min: f64,
    /// Upper bound of `U_z + g` [m/s2].
    pub accel_z_max: f64,
    /// Maximum tilt [rad], in (0, pi/2).
    pub tilt_max: f64,
}

/// What the coupling commands.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AttitudeCommand {
    /// The virtual accelerations after the limits.
    pub u_x: f64,
    pub u_y: f64,
    pub u_z: f64,
    pub phi_des: f64,
    pub theta_des: f64,
    /// Total thrust [N].
    pub u_p: f64,
}

/// Desired roll, pitch and thrust from the virtual accelerations (module docs).
pub fn couple(
    u_x: f64,
    u_y: f64,
    u_z: f64,
    psi_des: f64,
    mass: f64,
    g: f64,
    lim: &CouplingLimits,
) -> AttitudeCommand {
    let sincos_psi = libm::sincos(psi_des);
    couple_tan(
        u_x,
        u_y,
        u_z,
        sincos_psi,
        mass,
        g,
        lim,
        libm::tan(lim.tilt_max),
    )
}

/// [`couple`] with `sincos_psi = libm::sincos(psi_des)` and `tan_tilt_max =
/// libm::tan(lim.tilt_max)` given (the same every step of a flight at a constant yaw
/// reference: the controller keeps them).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn couple_tan(
    u_x: f64,
    u_y: f64,
    u_z: f64,
    sincos_psi: (f64, f64),
    mass: f64,
    g: f64,
    lim: &CouplingLimits,
    tan_tilt_max: f64,
) -> AttitudeCommand {
    // U_z + g, limited
    let az = (u_z + g).clamp(lim.accel_z_min, lim.accel_z_max);
    // horizontal pair, scaled so that atan(|U_h| / (U_z + g)) <= tilt_max
    let h_max = az * tan_tilt_max;
    let h = libm::hypot(u_x, u_y);
    let scale = if h > h_max { h_max / h } else { 1.0 };
    let (ux, uy) = (u_x * scale, u_y * scale);
    let (sp, cp) = sincos_psi;
    // theta_des = atan((U_x cos psi + U_y sin psi) / (U_z + g))      (paper eq:Pos_U1)
    let theta_des = libm::atan((ux * cp + uy * sp) / az);
    // cos theta_des, taken once for both equations below
    let c_theta = libm::cos(theta_des);
    // phi_des = atan((U_x sin psi - U_y cos psi) cos theta_des / (U_z + g))   (paper eq:Pos_U1)
    let phi_des = libm::atan((ux * sp - uy * cp) * c_theta / az);
    // U_p = m (U_z + g) / (cos phi_des cos theta_des)               (paper eq:Pos_U1)
    let u_p = mass * az / (libm::cos(phi_des) * c_theta);
    AttitudeCommand {
        u_x: ux,
        u_y: uy,
        u_z: az - g,
        phi_des,
        theta_des,
        u_p,
    }
}

/// The acceleration the thrust `U_p` produces at attitude `(phi, theta, psi)` (paper eq. 1
/// without drag and disturbance; docs/model.md's `f_4(x_hat, U_p)` with `sin x1 sin x5`).
pub fn thrust_acceleration(
    phi: f64,
    theta: f64,
    psi: f64,
    u_p: f64,
    mass: f64,
    g: f64,
) -> [f64; 3] {
    let (sf, cf) = libm::sincos(phi);
    let (st, ct) = libm::sincos(theta);
    let (ss, cs) = libm::sincos(psi);
    let a = u_p / mass;
    [
        (cf * st * cs + sf * ss) * a,
        (cf * st * ss - sf * cs) * a,
        cf * ct * a - g,
    ]
}

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions as independent references
mod tests {
    use super::*;

    const LIM: CouplingLimits = CouplingLimits {
        accel_z_min: 1.0,
        accel_z_max: 20.0,
        tilt_max: 0.6,
    };

    #[test]
    fn zero_lateral_command_gives_zero_tilt() {
        for &psi in &[0.0, 0.5, -2.0, std::f64::consts::PI] {
            for &uz in &[-5.0, 0.0, 3.0] {
                let c = couple(0.0, 0.0, uz, psi, 0.65, 9.81, &LIM);
                assert_eq!(c.phi_des, 0.0);
                assert_eq!(c.theta_des, 0.0);
                assert!((c.u_p - 0.65 * (uz + 9.81)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn coupling_inverts_the_translational_model() {
        // Away from the limits, the thrust at the commanded attitude produces exactly U.
        for &(ux, uy, uz, psi) in &[
            (1.0, -0.5, 0.3, 0.0),
            (-0.7, 0.9, -1.0, 0.5),
            (0.2, 0.1, 2.0, -1.2),
        ] {
            let c = couple(ux, uy, uz, psi, 0.65, 9.81, &LIM);
            let a = thrust_acceleration(c.phi_des, c.theta_des, psi, c.u_p, 0.65, 9.81);
            assert!(
                (a[0] - ux).abs() < 1e-12 && (a[1] - uy).abs() < 1e-12 && (a[2] - uz).abs() < 1e-12,
                "{a:?}"
            );
        }
    }

    #[test]
    fn limits_tilt_and_vertical_acceleration() {
        let c = couple(100.0, -50.0, -20.0, 0.3, 0.65, 9.81, &LIM);
        // U_z + g clamped to its minimum
        assert!((c.u_z + 9.81 - LIM.accel_z_min).abs() < 1e-12);
        // tilt: cos(tilt) = cos(phi) cos(theta)
        let tilt = (c.phi_des.cos() * c.theta_des.cos()).acos();
        assert!((tilt - LIM.tilt_max).abs() < 1e-9, "tilt {tilt}");
        // direction kept
        assert!((c.u_y / c.u_x + 0.5).abs() < 1e-12);
        assert!(c.u_p.is_finite() && c.u_p > 0.0);
        let c = couple(0.0, 0.0, 1e6, 0.0, 0.65, 9.81, &LIM);
        assert!((c.u_p - 0.65 * LIM.accel_z_max).abs() < 1e-9);
    }
}
