"""An independent implementation of the QuadrotorPlant equations (docs/model.md).

Written from the design note alone, not from the Rust code, so that the FMU can be checked
against it. State order (paper's x1..x12):

    phi, phi_dot, theta, theta_dot, psi, psi_dot, x, vx, y, vy, z, vz

World frame z up, ZYX Euler angles, Euler-angle rates. No ground contact here (the tests that
use this module switch the FMU's ``ground_contact`` off and start in the air).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields

import numpy as np
from scipy.integrate import solve_ivp

STATE_NAMES = ("phi", "phi_dot", "theta", "theta_dot", "psi", "psi_dot",
               "x", "vx", "y", "vy", "z", "vz")
ATT_DIST = ("d_phi", "d_theta", "d_psi")
POS_DIST = ("d_x", "d_y", "d_z")


@dataclass
class PlantParams:
    """Table 1 of the paper; field names are the FMU's parameter names."""
    mass: float = 0.650
    arm_length: float = 0.235
    thrust_coeff: float = 2.980e-6
    torque_coeff: float = 7.5e-7
    rotor_inertia: float = 3.357e-5
    Ix: float = 7.5e-3
    Iy: float = 7.5e-3
    Iz: float = 1.3e-3
    Ax: float = 0.25
    Ay: float = 0.25
    Az: float = 0.25
    g: float = 9.81
    # built-in disturbance profiles
    disturbances: bool = False
    dist_gain_x: float = 1.0
    dist_gain_y: float = 1.0
    dist_gain_z: float = 1.0

    def fmu_start_values(self) -> dict:
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def hover_speed(self) -> float:
        """Rotor speed at which four rotors carry the weight: 4 b w^2 = m g."""
        return math.sqrt(self.mass * self.g / (4.0 * self.thrust_coeff))


def mixing(w, p: PlantParams):
    """Rotor speeds -> (U_p, U_phi, U_theta, U_psi, Omega_r), docs/model.md 'Rotor mixing'."""
    w1, w2, w3, w4 = w
    b, d = p.thrust_coeff, p.torque_coeff
    s1, s2, s3, s4 = w1 * w1, w2 * w2, w3 * w3, w4 * w4
    U_p = b * (s1 + s2 + s3 + s4)
    U_phi = b * (s4 - s2)
    U_theta = b * (s3 - s1)
    U_psi = d * (s1 - s2 + s3 - s4)
    Omega_r = w1 - w2 + w3 - w4
    return U_p, U_phi, U_theta, U_psi, Omega_r


def rotor_outputs(w, p: PlantParams) -> dict:
    """Every output that depends on the rotor speeds only (U_*, Omega_r, f1..f4, tau1..tau4)."""
    U_p, U_phi, U_theta, U_psi, Omega_r = mixing(w, p)
    out = dict(U_p=U_p, U_phi=U_phi, U_theta=U_theta, U_psi=U_psi, Omega_r=Omega_r)
    for i, wi in enumerate(w, start=1):
        out[f"f{i}"] = p.thrust_coeff * wi * wi
        out[f"tau{i}"] = p.torque_coeff * wi * wi
    return out


def builtin_position_disturbance(t: float, p: PlantParams):
    """The deterministic built-in profiles (d_x, d_y, d_z) at time t, scaled by the gains.

    Right-continuous: d_y = 1 for t >= 50 s, d_z = 0.1 + 0.01 t for t < 100 s."""
    if not p.disturbances:
        return 0.0, 0.0, 0.0
    dx = math.sin(0.1 * t)
    dy = 1.0 if t >= 50.0 else 0.0
    dz = 0.1 + 0.01 * t if t < 100.0 else 0.0
    return p.dist_gain_x * dx, p.dist_gain_y * dy, p.dist_gain_z * dz


def rhs(t, s, w, d_ext_pos, d_att, p: PlantParams):
    """Time derivative of the state.

    w          rotor speeds (held over the step)
    d_ext_pos  external (d_ext_x, d_ext_y, d_ext_z), held
    d_att      total (d_phi, d_theta, d_psi) acting on the step, held
    """
    phi, phi_d, theta, theta_d, psi, psi_d, _x, vx, _y, vy, _z, vz = s
    U_p, U_phi, U_theta, U_psi, Om = mixing(w, p)
    Ix, Iy, Iz, Jr, l, m = p.Ix, p.Iy, p.Iz, p.rotor_inertia, p.arm_length, p.mass
    bx, by, bz = builtin_position_disturbance(t, p)
    dx, dy, dz = bx + d_ext_pos[0], by + d_ext_pos[1], bz + d_ext_pos[2]

    phi_dd = (theta_d * psi_d * (Iy - Iz) / Ix + theta_d * Om * Jr / Ix
              + (l / Ix) * U_phi + d_att[0])
    theta_dd = (phi_d * psi_d * (Iz - Ix) / Iy - phi_d * Om * Jr / Iy
                + (l / Iy) * U_theta + d_att[1])
    psi_dd = phi_d * theta_d * (Ix - Iy) / Iz + (1.0 / Iz) * U_psi + d_att[2]

    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cpsi, spsi = math.cos(psi), math.sin(psi)
    ax = (cphi * sth * cpsi + sphi * spsi) * U_p / m - (p.Ax / m) * vx + dx
    ay = (cphi * sth * spsi - sphi * cpsi) * U_p / m - (p.Ay / m) * vy + dy
    az = (cphi * cth) * U_p / m - p.g - (p.Az / m) * vz + dz
    return [phi_d, phi_dd, theta_d, theta_dd, psi_d, psi_dd, vx, ax, vy, ay, vz, az]


@dataclass
class ZohInput:
    """The inputs held over one communication step [t, t + h)."""
    w: tuple
    d_ext_pos: tuple = (0.0, 0.0, 0.0)
    d_att: tuple = (0.0, 0.0, 0.0)   # total attitude disturbance acting on the step


def step(s0, t, h, u: ZohInput, p: PlantParams, rtol=1e-12, atol=1e-12):
    """Integrate one communication step with the inputs held (DOP853)."""
    sol = solve_ivp(rhs, (t, t + h), s0, method="DOP853", rtol=rtol, atol=atol,
                    args=(u.w, u.d_ext_pos, u.d_att, p))
    if not sol.success:
        raise RuntimeError(f"reference integration failed at t={t}: {sol.message}")
    return sol.y[:, -1]


def integrate(s0, t0, h, inputs, p: PlantParams, **kw):
    """Integrate over len(inputs) communication steps; inputs[k] is held on [t_k, t_k + h).

    Returns the state at every communication point, shape (len(inputs) + 1, 12)."""
    out = np.empty((len(inputs) + 1, len(s0)))
    out[0] = s0
    s = np.asarray(s0, dtype=float)
    for k, u in enumerate(inputs):
        s = step(s, t0 + k * h, h, u, p, **kw)
        out[k + 1] = s
    return out


@dataclass
class InitialState:
    x0: float = 0.0
    y0: float = 0.0
    z0: float = 1.0
    phi0: float = 0.0
    theta0: float = 0.0
    psi0: float = 0.0
    vx0: float = 0.0
    vy0: float = 0.0
    vz0: float = 0.0
    phi_dot0: float = 0.0
    theta_dot0: float = 0.0
    psi_dot0: float = 0.0
    extra: dict = field(default_factory=dict)

    def vector(self):
        return np.array([self.phi0, self.phi_dot0, self.theta0, self.theta_dot0, self.psi0,
                         self.psi_dot0, self.x0, self.vx0, self.y0, self.vy0, self.z0,
                         self.vz0])
