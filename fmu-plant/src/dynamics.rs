//! Rotor mixing, the equations of motion and the RK4 step.
//!
//! Every equation is the one of `docs/model.md` (section "Plant"), which is
//! paper eq. 1 with the roll/pitch mixing read as differences, the linear drag of Table 1 and
//! the disturbances added as accelerations.

use serde::{Deserialize, Serialize};

use crate::variables::{vr, VARIABLES};

/// The state in the paper's order x1..x12.
pub type State = [f64; 12];

/// Index of `phi` (x1) in [`State`].
pub const PHI: usize = 0;
/// Index of `phi_dot` (x2).
pub const PHI_DOT: usize = 1;
/// Index of `theta` (x3).
pub const THETA: usize = 2;
/// Index of `theta_dot` (x4).
pub const THETA_DOT: usize = 3;
/// Index of `psi` (x5).
pub const PSI: usize = 4;
/// Index of `psi_dot` (x6).
pub const PSI_DOT: usize = 5;
/// Index of `x` (x7).
pub const X: usize = 6;
/// Index of `vx` (x8).
pub const VX: usize = 7;
/// Index of `y` (x9).
pub const Y: usize = 8;
/// Index of `vy` (x10).
pub const VY: usize = 9;
/// Index of `z` (x11).
pub const Z: usize = 10;
/// Index of `vz` (x12).
pub const VZ: usize = 11;

/// The FMU variable name of each state component (paper order).
pub const STATE_NAMES: [&str; 12] = [
    "phi",
    "phi_dot",
    "theta",
    "theta_dot",
    "psi",
    "psi_dot",
    "x",
    "vx",
    "y",
    "vy",
    "z",
    "vz",
];

/// The rate components (velocities and Euler-angle rates), zeroed by an inelastic landing.
pub const RATES: [usize; 6] = [PHI_DOT, THETA_DOT, PSI_DOT, VX, VY, VZ];

fmi_cs::parameters! {
    table: VARIABLES, vr: vr, wording: Relations;

    /// Physical parameters (Table 1 names of docs/model.md), each read from the variable it
    /// names; the defaults (Table 1) are the declared start values, `Params::start()`.
    #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
    pub struct Params {
        /// Mass `m` [kg].
        pub m: f64 = MASS,
        /// Arm length `l` [m].
        pub l: f64 = ARM_LENGTH,
        /// Thrust coefficient `b` [N s^2].
        pub b: f64 = THRUST_COEFF,
        /// Reaction-torque coefficient `d` [N m s^2].
        pub d: f64 = TORQUE_COEFF,
        /// Rotor inertia `Jr` [kg m^2].
        pub jr: f64 = ROTOR_INERTIA,
        /// Airframe inertias [kg m^2].
        pub ix: f64 = IX,
        pub iy: f64 = IY,
        pub iz: f64 = IZ,
        /// Linear drag coefficients [kg/s].
        pub ax: f64 = AX,
        pub ay: f64 = AY,
        pub az: f64 = AZ,
        /// Gravity [m/s^2], acting in -z.
        pub g: f64 = G,
        /// Ground at z = 0 on or off.
        pub ground_contact: bool = GROUND_CONTACT,
    }
}

/// The control inputs and per-rotor forces produced by four applied rotor speeds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Mixing {
    /// Total thrust [N].
    pub u_p: f64,
    /// Roll input [N] (roll torque `l U_phi`).
    pub u_phi: f64,
    /// Pitch input [N] (pitch torque `l U_theta`).
    pub u_theta: f64,
    /// Yaw torque [N m].
    pub u_psi: f64,
    /// Residual rotor speed [rad/s].
    pub omega_r: f64,
    /// Rotor thrusts `b w_i^2` [N].
    pub f: [f64; 4],
    /// Rotor reaction torques `d w_i^2` [N m].
    pub tau: [f64; 4],
}

/// Clamp commanded rotor speeds to what the plant applies, `[0, omega_max]`.
pub fn applied_speeds(cmd: [f64; 4], omega_max: f64) -> [f64; 4] {
    cmd.map(|w| w.clamp(0.0, omega_max))
}

/// Plus-configuration mixing of applied rotor speeds `w` (docs/model.md, Plant: rotor mixing).
pub fn mix(b: f64, d: f64, w: &[f64; 4]) -> Mixing {
    let w2 = w.map(|wi| wi * wi);
    Mixing {
        // docs/model.md, Plant: U_p = b (w1^2 + w2^2 + w3^2 + w4^2)
        u_p: b * (w2[0] + w2[1] + w2[2] + w2[3]),
        // docs/model.md, Plant: U_phi = b (w4^2 - w2^2) (the paper prints a sum; docs/model.md reads a difference)
        u_phi: b * (w2[3] - w2[1]),
        // docs/model.md, Plant: U_theta = b (w3^2 - w1^2) (likewise)
        u_theta: b * (w2[2] - w2[0]),
        // docs/model.md, Plant: U_psi = d (w1^2 - w2^2 + w3^2 - w4^2) (as printed)
        u_psi: d * (w2[0] - w2[1] + w2[2] - w2[3]),
        // docs/model.md, Plant: Omega_r = w1 - w2 + w3 - w4
        omega_r: w[0] - w[1] + w[2] - w[3],
        // docs/model.md, Plant: f_i = b w_i^2
        f: w2.map(|x| b * x),
        // docs/model.md, Plant: tau_i = d w_i^2
        tau: w2.map(|x| d * x),
    }
}

/// The vertical acceleration the vehicle would have in free flight (thrust, gravity, drag,
/// disturbance): the right-hand side of `z_ddot`.
#[inline]
pub fn free_vertical_accel(p: &Params, x: &State, u_p: f64, d_z: f64) -> f64 {
    vertical_accel(p, libm::cos(x[PHI]), libm::cos(x[THETA]), x[VZ], u_p, d_z)
}

/// [`free_vertical_accel`] from `cos phi`, `cos theta` already computed.
#[inline]
fn vertical_accel(p: &Params, cphi: f64, cth: f64, vz: f64, u_p: f64, d_z: f64) -> f64 {
    // docs/model.md, Dynamics: z_ddot = (cos phi cos theta) U_p/m - g - (Az/m) vz + d_z
    cphi * cth * u_p / p.m - p.g - p.az / p.m * vz + d_z
}

/// The free vertical acceleration with the drag on the air-relative vertical velocity
/// `vz - wind_z`: exactly (the same operations, the same bits) the `z_ddot` that
/// [`derivatives_in_wind`] computes and hands to [`resting`] (Model Exchange's ground event
/// indicator on the ground, and its lift-off test).
#[inline]
pub fn free_vertical_accel_in_wind(p: &Params, x: &State, u_p: f64, d_z: f64, wind_z: f64) -> f64 {
    let (_, cphi) = libm::sincos(x[PHI]);
    let (_, cth) = libm::sincos(x[THETA]);
    // docs/model.md, Wind: the drag acts on the air-relative velocity vz - wind_z
    vertical_accel(p, cphi, cth, x[VZ] - wind_z, u_p, d_z)
}

/// Whether the ground holds the vehicle: contact on, at or below z = 0, not rising, and the
/// free vertical acceleration not lifting it (docs/model.md ground contact, as decided for the FMU).
#[inline]
pub fn resting(p: &Params, x: &State, az_free: f64) -> bool {
    p.ground_contact && x[Z] <= 0.0 && x[VZ] <= 0.0 && az_free <= 0.0
}

/// The state derivative for held rotor inputs `u` and disturbance accelerations
/// `dist = [d_x, d_y, d_z, d_phi, d_theta, d_psi]`, in still air.
pub fn derivatives(p: &Params, x: &State, u: &Mixing, dist: &[f64; 6]) -> State {
    derivatives_in_wind(p, x, u, dist, &[0.0; 3])
}

/// [`derivatives`] in a wind of velocity `wind = [w_x, w_y, w_z]`: the linear drag acts on the
/// velocity relative to the air, `v - wind` (docs/model.md "Wind"); no wind gives
/// [`derivatives`]' bits (`v - 0.0 = v`).
#[inline(always)]
pub fn derivatives_in_wind(
    p: &Params,
    x: &State,
    u: &Mixing,
    dist: &[f64; 6],
    wind: &[f64; 3],
) -> State {
    let (phi, theta, psi) = (x[PHI], x[THETA], x[PSI]);
    let (sphi, cphi) = libm::sincos(phi);
    let (sth, cth) = libm::sincos(theta);
    // docs/model.md, Wind: the air-relative velocity the drag acts on
    let air = [x[VX] - wind[0], x[VY] - wind[1], x[VZ] - wind[2]];
    let z_ddot = vertical_accel(p, cphi, cth, air[2], u.u_p, dist[2]);
    if resting(p, x, z_ddot) {
        // Resting on the ground: the ground holds position and attitude, velocities are zero.
        return [0.0; 12];
    }
    let (phi_dot, theta_dot, psi_dot) = (x[PHI_DOT], x[THETA_DOT], x[PSI_DOT]);
    let (spsi, cpsi) = libm::sincos(psi);

    // docs/model.md, Dynamics: phi_ddot = theta_dot psi_dot (Iy - Iz)/Ix + theta_dot Omega_r Jr/Ix + (l/Ix) U_phi + d_phi
    let phi_ddot = theta_dot * psi_dot * (p.iy - p.iz) / p.ix
        + theta_dot * u.omega_r * p.jr / p.ix
        + p.l / p.ix * u.u_phi
        + dist[3];
    // docs/model.md, Dynamics: theta_ddot = phi_dot psi_dot (Iz - Ix)/Iy - phi_dot Omega_r Jr/Iy + (l/Iy) U_theta + d_theta
    let theta_ddot = phi_dot * psi_dot * (p.iz - p.ix) / p.iy - phi_dot * u.omega_r * p.jr / p.iy
        + p.l / p.iy * u.u_theta
        + dist[4];
    // docs/model.md, Dynamics: psi_ddot = phi_dot theta_dot (Ix - Iy)/Iz + (1/Iz) U_psi + d_psi
    let psi_ddot = phi_dot * theta_dot * (p.ix - p.iy) / p.iz + u.u_psi / p.iz + dist[5];
    // docs/model.md, Dynamics: x_ddot = (cos phi sin theta cos psi + sin phi sin psi) U_p/m - (Ax/m) vx + d_x
    let x_ddot = (cphi * sth * cpsi + sphi * spsi) * u.u_p / p.m - p.ax / p.m * air[0] + dist[0];
    // docs/model.md, Dynamics: y_ddot = (cos phi sin theta sin psi - sin phi cos psi) U_p/m - (Ay/m) vy + d_y
    let y_ddot = (cphi * sth * spsi - sphi * cpsi) * u.u_p / p.m - p.ay / p.m * air[1] + dist[1];

    // paper eq. (state-space form): x1' = x2, x3' = x4, ..., x11' = x12
    [
        phi_dot, phi_ddot, theta_dot, theta_ddot, psi_dot, psi_ddot, x[VX], x_ddot, x[VY], y_ddot,
        x[VZ], z_ddot,
    ]
}

/// A direction for [`derivatives_jvp`]: how the state, the mixing, the disturbance and the
/// wind move.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Tangent {
    pub x: State,
    /// `d U_p, d U_phi, d U_theta, d U_psi, d Omega_r`.
    pub u: [f64; 5],
    pub dist: [f64; 6],
    pub wind: [f64; 3],
}

/// The mixing's tangent for applied speeds `w` moving by `dw` (eq. of [`mix`] differentiated:
/// `d (w_j^2) = 2 w_j d w_j`).
pub fn mix_tangent(b: f64, d: f64, w: &[f64; 4], dw: &[f64; 4]) -> [f64; 5] {
    let dw2: [f64; 4] = std::array::from_fn(|j| 2.0 * w[j] * dw[j]);
    [
        b * (dw2[0] + dw2[1] + dw2[2] + dw2[3]),
        b * (dw2[3] - dw2[1]),
        b * (dw2[2] - dw2[0]),
        d * (dw2[0] - dw2[1] + dw2[2] - dw2[3]),
        dw[0] - dw[1] + dw[2] - dw[3],
    ]
}

/// The Jacobian-vector product of [`derivatives_in_wind`]: how the state derivative moves
/// along the direction `dt`, exact (eq. 1 differentiated by hand; 0 while resting on the
/// ground, where the derivative is 0 around the point).
pub fn derivatives_jvp(
    p: &Params,
    x: &State,
    u: &Mixing,
    dist: &[f64; 6],
    wind: &[f64; 3],
    dt: &Tangent,
) -> State {
    let (sphi, cphi) = libm::sincos(x[PHI]);
    let (sth, cth) = libm::sincos(x[THETA]);
    let z_ddot = vertical_accel(p, cphi, cth, x[VZ] - wind[2], u.u_p, dist[2]);
    if resting(p, x, z_ddot) {
        return [0.0; 12];
    }
    let (spsi, cpsi) = libm::sincos(x[PSI]);
    let (phd, thd, psd) = (x[PHI_DOT], x[THETA_DOT], x[PSI_DOT]);
    let d = &dt.x;
    let (dphi, dphd, dth, dthd, dpsi, dpsd) = (
        d[PHI],
        d[PHI_DOT],
        d[THETA],
        d[THETA_DOT],
        d[PSI],
        d[PSI_DOT],
    );
    let [du_p, du_phi, du_theta, du_psi, d_om] = dt.u;
    let (dd, dw) = (&dt.dist, &dt.wind);
    let om = u.omega_r;
    // d of phi_ddot = theta_dot psi_dot (Iy - Iz)/Ix + theta_dot Omega_r Jr/Ix + (l/Ix) U_phi + d_phi
    let phi_ddot = (dthd * psd + thd * dpsd) * (p.iy - p.iz) / p.ix
        + (dthd * om + thd * d_om) * p.jr / p.ix
        + p.l / p.ix * du_phi
        + dd[3];
    // d of theta_ddot = phi_dot psi_dot (Iz - Ix)/Iy - phi_dot Omega_r Jr/Iy + (l/Iy) U_theta + d_theta
    let theta_ddot = (dphd * psd + phd * dpsd) * (p.iz - p.ix) / p.iy
        - (dphd * om + phd * d_om) * p.jr / p.iy
        + p.l / p.iy * du_theta
        + dd[4];
    // d of psi_ddot = phi_dot theta_dot (Ix - Iy)/Iz + (1/Iz) U_psi + d_psi
    let psi_ddot = (dphd * thd + phd * dthd) * (p.ix - p.iy) / p.iz + du_psi / p.iz + dd[5];
    let up_m = u.u_p / p.m;
    // d of x_ddot = (cos phi sin theta cos psi + sin phi sin psi) U_p/m - (Ax/m)(vx - w_x) + d_x
    let ax = cphi * sth * cpsi + sphi * spsi;
    let dax = (-sphi * sth * cpsi + cphi * spsi) * dphi
        + cphi * cth * cpsi * dth
        + (-cphi * sth * spsi + sphi * cpsi) * dpsi;
    let x_ddot = dax * up_m + ax * du_p / p.m - p.ax / p.m * (d[VX] - dw[0]) + dd[0];
    // d of y_ddot = (cos phi sin theta sin psi - sin phi cos psi) U_p/m - (Ay/m)(vy - w_y) + d_y
    let ay = cphi * sth * spsi - sphi * cpsi;
    let day = (-sphi * sth * spsi - cphi * cpsi) * dphi
        + cphi * cth * spsi * dth
        + (cphi * sth * cpsi + sphi * spsi) * dpsi;
    let y_ddot = day * up_m + ay * du_p / p.m - p.ay / p.m * (d[VY] - dw[1]) + dd[1];
    // d of z_ddot = cos phi cos theta U_p/m - g - (Az/m)(vz - w_z) + d_z
    let daz = -sphi * cth * dphi - cphi * sth * dth;
    let z_ddot = daz * up_m + cphi * cth * du_p / p.m - p.az / p.m * (d[VZ] - dw[2]) + dd[2];
    [
        dphd, phi_ddot, dthd, theta_ddot, dpsd, psi_ddot, d[VX], x_ddot, d[VY], y_ddot, d[VZ],
        z_ddot,
    ]
}

#[inline]
fn axpy(x: &State, a: f64, k: &State) -> State {
    let mut out = *x;
    for (o, ki) in out.iter_mut().zip(k) {
        *o += a * ki;
    }
    out
}

/// One classical RK4 step of length `dt` from time `t`, rotor inputs and the wind held,
/// disturbances evaluated at each stage time by `dist`.
pub fn rk4_step(
    p: &Params,
    u: &Mixing,
    x: &State,
    t: f64,
    dt: f64,
    wind: &[f64; 3],
    dist: impl Fn(f64) -> [f64; 6],
) -> State {
    rk4_step_stages(p, [u, u, u], x, t, dt, wind, dist)
}

/// [`rk4_step`] with the rotor inputs given at the stage times `t`, `t + dt/2`, `t + dt`
/// (`u = [start, middle, end]`): the lagged rotors of docs/model.md "Rotor dynamics",
/// whose speeds are known exactly along the step. Equal inputs give [`rk4_step`]'s bits.
pub fn rk4_step_stages(
    p: &Params,
    u: [&Mixing; 3],
    x: &State,
    t: f64,
    dt: f64,
    wind: &[f64; 3],
    dist: impl Fn(f64) -> [f64; 6],
) -> State {
    let [u0, um, u1] = u;
    let d_mid = dist(t + 0.5 * dt);
    let k1 = derivatives_in_wind(p, x, u0, &dist(t), wind);
    let k2 = derivatives_in_wind(p, &axpy(x, 0.5 * dt, &k1), um, &d_mid, wind);
    let k3 = derivatives_in_wind(p, &axpy(x, 0.5 * dt, &k2), um, &d_mid, wind);
    let k4 = derivatives_in_wind(p, &axpy(x, dt, &k3), u1, &dist(t + dt), wind);
    let mut out = *x;
    for i in 0..12 {
        // RK4: x(t + dt) = x + dt/6 (k1 + 2 k2 + 2 k3 + k4)
        out[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    out
}

/// The substep rule of Co-Simulation: the layer's own, for every continuous model.
pub use fmi_cs::continuous::substeps;

#[cfg(test)]
#[allow(clippy::disallowed_methods, clippy::disallowed_types)] // std's functions as independent references
mod tests {
    use super::*;

    use fmi_cs::Parameters;
    use std::sync::LazyLock;

    /// Table 1: the declared start values.
    static P: LazyLock<Params> = LazyLock::new(Params::start);

    fn hover() -> f64 {
        (P.m * P.g / (4.0 * P.b)).sqrt()
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn mixing_hand_computed() {
        let m = mix(P.b, P.d, &[400.0, 500.0, 600.0, 700.0]);
        // squares: 160000, 250000, 360000, 490000
        assert!(rel(m.u_p, 2.98e-6 * 1_260_000.0) < 1e-14 && rel(m.u_p, 3.7548) < 1e-14);
        assert!(rel(m.u_phi, 0.7152) < 1e-14); // b (490000 - 250000)
        assert!(rel(m.u_theta, 0.596) < 1e-14); // b (360000 - 160000)
        assert!(rel(m.u_psi, -0.165) < 1e-14); // d (160000 - 250000 + 360000 - 490000)
        assert_eq!(m.omega_r, -200.0);
        let f = [0.4768, 0.745, 1.0728, 1.4602];
        let tau = [0.12, 0.1875, 0.27, 0.3675];
        for i in 0..4 {
            assert!(rel(m.f[i], f[i]) < 1e-14, "f{}", i + 1);
            assert!(rel(m.tau[i], tau[i]) < 1e-14, "tau{}", i + 1);
        }
    }

    #[test]
    fn clamp_to_limits() {
        assert_eq!(
            applied_speeds([-5.0, 0.0, 700.0, 2000.0], 1500.0),
            [0.0, 0.0, 700.0, 1500.0]
        );
    }

    #[test]
    fn hover_derivative_is_zero() {
        let w = hover();
        let u = mix(P.b, P.d, &[w; 4]);
        let mut x = [0.0; 12];
        x[Z] = 1.0;
        let dx = derivatives(&P, &x, &u, &[0.0; 6]);
        for (i, v) in dx.iter().enumerate() {
            assert!(v.abs() < 1e-14, "{} derivative {v}", STATE_NAMES[i]);
        }
    }

    #[test]
    fn derivative_terms_analytic() {
        // A generic state: every coupling term of docs/model.md, Dynamics against a hand evaluation.
        let x: State = [
            0.1, 0.3, -0.2, 0.5, 0.7, -0.4, 1.0, 2.0, 3.0, -1.0, 5.0, 0.5,
        ];
        let u = Mixing {
            u_p: 7.0,
            u_phi: 0.01,
            u_theta: -0.02,
            u_psi: 0.003,
            omega_r: 50.0,
            ..Mixing::default()
        };
        let d = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
        let dx = derivatives(&P, &x, &u, &d);
        let (phi, phid, th, thd, psi, psid) = (0.1f64, 0.3, -0.2f64, 0.5, 0.7f64, -0.4);
        let e_phi =
            thd * psid * (P.iy - P.iz) / P.ix + thd * 50.0 * P.jr / P.ix + P.l / P.ix * 0.01 + 0.4;
        let e_th = phid * psid * (P.iz - P.ix) / P.iy - phid * 50.0 * P.jr / P.iy
            + P.l / P.iy * -0.02
            + 0.5;
        let e_psi = phid * thd * (P.ix - P.iy) / P.iz + 0.003 / P.iz + 0.6;
        let e_x = (phi.cos() * th.sin() * psi.cos() + phi.sin() * psi.sin()) * 7.0 / P.m
            - P.ax / P.m * 2.0
            + 0.1;
        let e_y = (phi.cos() * th.sin() * psi.sin() - phi.sin() * psi.cos()) * 7.0 / P.m
            + P.ay / P.m * 1.0
            + 0.2;
        let e_z = phi.cos() * th.cos() * 7.0 / P.m - P.g - P.az / P.m * 0.5 + 0.3;
        let expect = [
            phid, e_phi, thd, e_th, psid, e_psi, 2.0, e_x, -1.0, e_y, 0.5, e_z,
        ];
        for i in 0..12 {
            assert!(
                (dx[i] - expect[i]).abs() <= 1e-12 * expect[i].abs().max(1.0),
                "{}",
                STATE_NAMES[i]
            );
        }
    }

    #[test]
    fn gyroscopic_term() {
        // theta_dot with Omega_r and nothing else: phi_ddot = theta_dot Omega_r Jr / Ix
        let mut x = [0.0; 12];
        x[Z] = 1.0;
        x[THETA_DOT] = 0.5;
        let u = Mixing {
            omega_r: 120.0,
            ..Mixing::default()
        };
        let dx = derivatives(&P, &x, &u, &[0.0; 6]);
        assert!(rel(dx[PHI_DOT], 0.5 * 120.0 * P.jr / P.ix) < 1e-15);
        // and phi_dot with Omega_r: theta_ddot = -phi_dot Omega_r Jr / Iy (note the minus)
        let mut x = [0.0; 12];
        x[Z] = 1.0;
        x[PHI_DOT] = 0.5;
        let dx = derivatives(&P, &x, &u, &[0.0; 6]);
        assert!(rel(dx[THETA_DOT], -0.5 * 120.0 * P.jr / P.iy) < 1e-15);
    }

    #[test]
    fn resting_on_ground() {
        let x = [0.0; 12];
        let u = mix(P.b, P.d, &[0.0; 4]);
        assert_eq!(
            derivatives(&P, &x, &u, &[1.0, 1.0, 0.5, 1.0, 1.0, 1.0]),
            [0.0; 12]
        );
        // thrust above weight: lifts off with the free acceleration, from rest
        let u = mix(P.b, P.d, &[hover() * 1.1; 4]);
        let dx = derivatives(&P, &x, &u, &[0.0; 6]);
        assert!(rel(dx[VZ], P.g * (1.21 - 1.0)) < 1e-12);
        assert_eq!(dx[Z], 0.0);
        // contact off: free fall through z = 0
        let p = Params {
            ground_contact: false,
            ..*P
        };
        let dx = derivatives(&p, &x, &mix(P.b, P.d, &[0.0; 4]), &[0.0; 6]);
        assert_eq!(dx[VZ], -P.g);
    }

    #[test]
    fn free_vertical_accel_in_wind_is_the_resting_test_s() {
        // the very bits of derivatives_in_wind's z_ddot (in flight, where it is dx[VZ])
        let u = mix(P.b, P.d, &[700.0, 710.0, 720.0, 730.0]);
        for (k, wind_z) in [0.0, 0.3, -2.5].into_iter().enumerate() {
            let kf = k as f64;
            let x: State = [
                0.1 + kf,
                0.2,
                -0.3 * kf,
                0.4,
                0.5,
                0.6,
                1.0,
                2.0,
                3.0,
                4.0,
                5.0,
                -0.7 + kf,
            ];
            let d = [0.1, 0.2, 0.3 * kf, 0.4, 0.5, 0.6];
            let dx = derivatives_in_wind(&P, &x, &u, &d, &[1.0, -1.0, wind_z]);
            assert_eq!(
                free_vertical_accel_in_wind(&P, &x, u.u_p, d[2], wind_z).to_bits(),
                dx[VZ].to_bits(),
                "case {k}"
            );
        }
    }

    #[test]
    fn rk4_exact_for_quadratic() {
        let p = Params { az: 0.0, ..*P };
        let mut x = [0.0; 12];
        x[Z] = 10.0;
        x[VZ] = 1.0;
        let u = mix(P.b, P.d, &[0.0; 4]);
        let x1 = rk4_step(&p, &u, &x, 0.0, 0.5, &[0.0; 3], |_| [0.0; 6]);
        assert!((x1[Z] - (10.0 + 0.5 - 0.5 * P.g * 0.25)).abs() < 1e-14);
        assert!((x1[VZ] - (1.0 - P.g * 0.5)).abs() < 1e-14);
    }

    #[test]
    fn substep_count() {
        assert_eq!(substeps(1e-3, 1e-3), 1);
        assert_eq!(substeps(7e-3, 1e-3), 7);
        assert_eq!(substeps(3e-3, 1e-3), 3);
        assert_eq!(substeps(0.1, 1e-3), 100);
        assert_eq!(substeps(1.0000001e-3, 1e-3), 2);
        assert_eq!(substeps(1e-9, 1e-3), 1);
        assert_eq!(substeps(0.0, 1e-3), 1);
        for k in 1..2000u64 {
            let len = k as f64 * 1e-3;
            assert_eq!(substeps(len, 1e-3), k, "len {len}");
            let len = k as f64 * 0.7;
            assert_eq!(substeps(len, 0.1), 7 * k, "len {len}");
        }
    }
}
