"""The FMU against an independent integration of docs/model.md's plant equations.

tests/reference_model.py implements the equations in numpy; scipy's DOP853 (rtol = atol =
1e-12) integrates them over each communication step with the FMU's inputs held (zero-order
hold). For the random disturbance channels (d_phi, d_theta, d_psi) the reference uses the FMU's
own outputs, which report the value acting on [t, t + h); d_x, d_y, d_z it computes itself.
Ground contact is off and the vehicle starts in the air.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pytest

import reference_model as rm

H = 1e-3
TOL = 1e-6
ROTOR_OUTPUTS = ("U_p", "U_phi", "U_theta", "U_psi", "Omega_r",
                 "f1", "f2", "f3", "f4", "tau1", "tau2", "tau3", "tau4")
INPUTS = ("omega1", "omega2", "omega3", "omega4",
          "d_ext_x", "d_ext_y", "d_ext_z", "d_ext_phi", "d_ext_theta", "d_ext_psi")
OUTPUTS = rm.STATE_NAMES + rm.POS_DIST + rm.ATT_DIST + ROTOR_OUTPUTS
W0 = rm.PlantParams().hover_speed


def _win(t, a, b):
    return 1.0 if a <= t + 1e-12 and t + 1e-12 < b else 0.0


@dataclass
class Profile:
    name: str
    duration: float
    # (k, t) -> (w1, w2, w3, w4), and optionally the six d_ext inputs
    rotors: Callable
    d_ext: Callable = lambda k, t: (0.0,) * 6
    initial: rm.InitialState = field(default_factory=lambda: rm.InitialState(x0=0.4, y0=-0.3, z0=5.0))
    params: dict = field(default_factory=dict)   # extra FMU start values (disturbances, seeds)

    def inputs(self, k, t):
        w = self.rotors(k, t)
        d = self.d_ext(k, t)
        return dict(zip(INPUTS, tuple(w) + tuple(d)))


def attitude_doublets(k, t):
    """Roll, then pitch doublets (each stops its own rotation), then a yaw step."""
    r = 1.5 * (_win(t, 0.5, 1.0) - _win(t, 1.0, 1.5))
    p = 1.5 * (_win(t, 2.0, 2.5) - _win(t, 2.5, 3.0))
    y = 1.0 * _win(t, 3.5, 4.5)
    return (W0 - p + y, W0 - r - y, W0 + p + y, W0 + r - y)


def climb(k, t):
    c = 15.0 * _win(t, 0.2, 2.2) - 15.0 * _win(t, 2.2, 3.0)
    return (W0 + c,) * 4


def combined(k, t):
    """Every channel at once, varying at every step (so the zero-order hold matters)."""
    c = 5.0 * _win(t, 1.0, 3.0)
    return tuple(W0 + c + 2.0 * math.sin(2 * math.pi * (0.7 + 0.2 * i) * t + i) for i in range(4))


def combined_d_ext(k, t):
    return (0.3 * _win(t, 1.0, 99.0), -0.1 * math.cos(t), -0.2 * _win(t, 2.0, 99.0),
            0.05 * math.sin(t), -0.03 * _win(t, 0.5, 99.0), 0.01)


def roll_pitch_small(k, t):
    r = 0.8 * (_win(t, 0.3, 0.8) - _win(t, 0.8, 1.3))
    p = 0.8 * (_win(t, 1.5, 2.0) - _win(t, 2.0, 2.5))
    return (W0 - p, W0 - r, W0 + p, W0 + r)


PROFILES = [
    Profile("attitude_doublets", 5.0, attitude_doublets),
    Profile("climb", 5.0, climb),
    Profile("combined_d_ext", 6.0, combined, combined_d_ext,
            initial=rm.InitialState(x0=1.0, y0=2.0, z0=3.0, phi0=0.02, theta0=-0.01,
                                    psi0=0.3, vx0=0.5, vy0=-0.2, vz0=0.1, phi_dot0=0.01,
                                    theta_dot0=-0.02, psi_dot0=0.1)),
    # built-in disturbances on, attitude channels scaled down so the flight stays gentle
    Profile("disturbed_hover", 8.0, lambda k, t: (W0,) * 4,
            lambda k, t: (0.0, 0.0, 0.0, 0.0, 0.0, 0.01),
            params=dict(disturbances=True, disturbance_seed=11, dist_gain_phi=0.1,
                        dist_gain_theta=0.1, dist_gain_psi=0.5)),
    # built-in disturbances at the paper's strength (the vehicle tumbles: a hard case)
    Profile("disturbed_full", 3.0, roll_pitch_small,
            params=dict(disturbances=True, disturbance_seed=3, dist_gain_x=2.0,
                        dist_gain_z=1.5)),
]


def _fmu_start_values(profile: Profile):
    ic = profile.initial
    sv = dict(x0=ic.x0, y0=ic.y0, z0=ic.z0, phi0=ic.phi0, theta0=ic.theta0, psi0=ic.psi0,
              vx0=ic.vx0, vy0=ic.vy0, vz0=ic.vz0, phi_dot0=ic.phi_dot0,
              theta_dot0=ic.theta_dot0, psi_dot0=ic.psi_dot0,
              ground_contact=False, disturbances=False)
    sv.update(profile.params)
    return sv


def _ref_params(profile: Profile) -> rm.PlantParams:
    p = rm.PlantParams()
    for k, v in profile.params.items():
        if hasattr(p, k):
            setattr(p, k, v)
    return p


@pytest.fixture(scope="module", params=PROFILES, ids=lambda p: p.name)
def flight(request, plant_dir, plant_md):
    """(profile, t, FMU outputs by name, reference states) for one profile."""
    from fmu_helpers import Slave
    profile = request.param
    n = int(round(profile.duration / H))
    with Slave(plant_dir, plant_md, instance_name=profile.name) as s:
        s.initialize(_fmu_start_values(profile), stop_time=profile.duration)
        t, Y = s.run(n, H, OUTPUTS, inputs=profile.inputs)
        log = str(s.logger)
    out = {name: Y[:, i] for i, name in enumerate(OUTPUTS)}

    p = _ref_params(profile)
    zoh = []
    for k in range(n):
        u = profile.inputs(k, t[k])
        zoh.append(rm.ZohInput(
            w=tuple(u[f"omega{i}"] for i in range(1, 5)),
            d_ext_pos=(u["d_ext_x"], u["d_ext_y"], u["d_ext_z"]),
            d_att=(out["d_phi"][k], out["d_theta"][k], out["d_psi"][k])))
    ref = rm.integrate(profile.initial.vector(), 0.0, H, zoh, p)
    return profile, t, out, ref, zoh, log


def test_true_state_matches_reference(flight):
    profile, t, out, ref, _, log = flight
    worst = []
    for i, name in enumerate(rm.STATE_NAMES):
        err = np.abs(out[name] - ref[:, i])
        k = int(np.argmax(err))
        worst.append((err[k], name, t[k], out[name][k], ref[k, i]))
    worst.sort(reverse=True)
    msg = "\n".join(f"  {n:>9}: |FMU - ref| = {e:.3e} at t = {tk:.3f} s (FMU {a:.12g}, ref {b:.12g})"
                    for e, n, tk, a, b in worst)
    assert worst[0][0] <= TOL, f"{profile.name}: true state differs from the reference by more than {TOL}:\n{msg}\nFMU log:\n{log}"


def test_position_disturbances_follow_the_profiles(flight):
    profile, t, out, _, zoh, _ = flight
    p = _ref_params(profile)
    n = len(zoh)
    for j, name in enumerate(rm.POS_DIST):
        expect = np.array([rm.builtin_position_disturbance(t[k], p)[j] + zoh[k].d_ext_pos[j]
                           for k in range(n)])
        np.testing.assert_allclose(out[name][:n], expect, rtol=1e-12, atol=1e-15,
                                   err_msg=f"{profile.name}: {name} at the communication points")


def test_attitude_disturbances_are_held(flight):
    """Random channels: constant over each sample interval (15 s for d_phi and d_theta, 1 s for
    d_psi), measured as the total output minus the external input; zero when switched off."""
    profile, t, out, _, _, _ = flight
    n = len(t) - 1
    ext = np.array([profile.inputs(k, t[k])[f] for k in range(n)
                    for f in ("d_ext_phi", "d_ext_theta", "d_ext_psi")]).reshape(n, 3)
    builtin = np.column_stack([out[c][:n] for c in rm.ATT_DIST]) - ext
    if not profile.params.get("disturbances", False):
        assert np.all(np.abs(builtin) <= 1e-15), f"{profile.name}: random disturbances act while switched off"
        return
    for j, (name, ts) in enumerate(zip(rm.ATT_DIST, (15.0, 15.0, 1.0))):
        seg = np.floor(t[:n] / ts + 1e-9).astype(int)
        for s in np.unique(seg):
            vals = builtin[seg == s, j]
            assert np.ptp(vals) <= 1e-12, f"{profile.name}: {name} changes inside sample interval {s}"
        if ts == 1.0 and len(np.unique(seg)) > 2:
            firsts = [builtin[seg == s, j][0] for s in np.unique(seg)]
            assert len(set(firsts)) > 1, f"{profile.name}: {name} never draws a new sample"
        assert np.any(builtin[:, j] != 0.0), f"{profile.name}: {name} is zero with disturbances on"


def test_rotor_outputs_match_mixing(flight):
    profile, t, out, _, zoh, _ = flight
    p = _ref_params(profile)
    for k in range(0, len(zoh), 97):
        expect = rm.rotor_outputs(zoh[k].w, p)
        for name in ROTOR_OUTPUTS:
            assert out[name][k] == pytest.approx(expect[name], rel=1e-12, abs=1e-15), \
                f"{profile.name}: {name} at t = {t[k]:.3f} s"
