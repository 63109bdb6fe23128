"""Open-loop flights through fmpy's own master (simulate_fmu): hover and a roll step."""

from __future__ import annotations

import math

import numpy as np
import pytest

H = 1e-3
POSITIONS = ("x", "y", "z", "meas_x", "meas_y", "meas_z")
STATE = ("x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot")
INPUTS = ("omega1", "omega2", "omega3", "omega4",
          "d_ext_x", "d_ext_y", "d_ext_z", "d_ext_phi", "d_ext_theta", "d_ext_psi")


def hover_speed(defaults):
    return math.sqrt(defaults["mass"] * defaults["g"] / (4.0 * defaults["thrust_coeff"]))


@pytest.mark.parametrize("z0", [1.0, 0.0], ids=["in_the_air", "on_the_ground"])
def test_hover_stays_put(plant_fmu, plant_defaults, z0):
    from fmpy import simulate_fmu
    w = hover_speed(plant_defaults)
    start = dict(disturbances=False, x0=0.5, y0=-1.25, z0=z0,
                 omega1=w, omega2=w, omega3=w, omega4=w)
    res = simulate_fmu(str(plant_fmu), start_time=0.0, stop_time=10.0, output_interval=H,
                       start_values=start, output=list(STATE) + ["meas_x", "meas_y", "meas_z"])
    assert res["time"][-1] == pytest.approx(10.0)
    assert len(res) == 10001, f"expected 10001 samples at 1 ms, got {len(res)}"
    p0 = dict(x=0.5, y=-1.25, z=z0)
    for name in POSITIONS:
        ref = p0[name.replace("meas_", "")]
        err = np.max(np.abs(res[name] - ref))
        assert err <= 1e-9, f"hover at z0 = {z0}: {name} drifts by {err:.3e} m over 10 s"
    for name in ("phi", "theta", "psi", "vx", "vy", "vz", "phi_dot", "theta_dot", "psi_dot"):
        assert np.max(np.abs(res[name])) <= 1e-9, f"hover at z0 = {z0}: {name} moves"


def _roll_step_table(w, dw, t_step, t_end):
    dtype = [("time", np.float64)] + [(n, np.float64) for n in INPUTS]
    rows = []
    for t, d in ((0.0, 0.0), (t_step, 0.0), (t_step, dw), (t_end, dw)):
        # omega4 up, omega2 down: roll torque, total thrust nearly unchanged
        rows.append((t, w, w - d, w, w + d) + (0.0,) * 6)
    return np.array(rows, dtype=dtype)


def test_roll_step(plant_fmu, plant_defaults):
    from fmpy import simulate_fmu
    d = plant_defaults
    w, dw, t_step, t_end = hover_speed(d), 2.0, 2.0, 3.0
    res = simulate_fmu(str(plant_fmu), start_time=0.0, stop_time=t_end, output_interval=H,
                       start_values=dict(disturbances=False, z0=1.0, x0=0.0, y0=0.0),
                       input=_roll_step_table(w, dw, t_step, t_end),
                       output=list(STATE) + ["U_phi", "U_p"])
    t = res["time"]
    k_step = int(np.argmin(np.abs(t - t_step)))
    assert t[k_step] == pytest.approx(t_step, abs=1e-12)

    # before the step: still
    start = dict(x=0.0, y=0.0, z=1.0)
    for name in STATE:
        err = np.max(np.abs(res[name][:k_step + 1] - start.get(name, 0.0)))
        assert err <= 1e-12, f"{name} moves before the roll step ({err:.3e})"

    # right after it: phi_ddot = (l / Ix) b (w4^2 - w2^2)
    b, l, Ix = d["thrust_coeff"], d["arm_length"], d["Ix"]
    U_phi = b * ((w + dw) ** 2 - (w - dw) ** 2)
    expect = l / Ix * U_phi
    assert res["U_phi"][k_step + 1] == pytest.approx(U_phi, rel=1e-12)
    assert res["U_p"][k_step + 1] == pytest.approx(b * (4 * w * w + 2 * dw * dw), rel=1e-12)
    acc = np.diff(res["phi_dot"][k_step:k_step + 11]) / H
    np.testing.assert_allclose(acc, expect, rtol=1e-6,
                               err_msg="roll acceleration after the step != l/Ix * b (w4^2 - w2^2)")
    assert res["phi"][-1] > 0.0

    # z up, ZYX: positive roll tilts the thrust toward -y
    assert res["vy"][-1] < 0.0 and res["y"][-1] < 0.0, \
        f"positive roll should move the vehicle toward -y (y = {res['y'][-1]}, vy = {res['vy'][-1]})"
    assert np.all(res["vy"][k_step + 1:] <= 0.0)
    # thrust almost unchanged: little vertical motion over 1 s
    assert abs(res["z"][-1] - 1.0) < 0.05


def test_a_tumbling_flight_ends_at_the_last_good_time_under_simulate_fmu(plant_fmu, plant_defaults):
    """Open loop in the air with the paper's built-in disturbances, no controller: the vehicle
    tumbles; the plant discards the step where |theta| reaches max_pitch = pi/2 (fmi2Discard,
    fmi2Terminated true), and fmpy's simulate_fmu ends the run there, without an exception,
    with its last sample at fmi2LastSuccessfulTime and every value finite. With max_pitch
    raised, the same flight runs to the stop time."""
    from fmpy import simulate_fmu
    w = hover_speed(plant_defaults)
    start = dict(z0=50.0, ground_contact=False, omega1=w, omega2=w, omega3=w, omega4=w)
    out = ["theta", "phi", "z"]
    res = simulate_fmu(str(plant_fmu), stop_time=6.0, output_interval=H, start_values=start,
                       output=out)
    t_end = res["time"][-1]
    assert 0.5 < t_end < 5.9, f"the flight should end early, ended at {t_end}"
    assert all(np.isfinite(res[n]).all() for n in out)
    assert np.abs(res["theta"]).max() < math.pi / 2
    # the last good sample is within one step of the crossing
    assert abs(res["theta"][-1]) > math.pi / 2 - 0.1
    full = simulate_fmu(str(plant_fmu), stop_time=6.0, output_interval=H,
                        start_values={**start, "max_pitch": 1e3}, output=out)
    assert full["time"][-1] == pytest.approx(6.0)
    assert np.abs(full["theta"]).max() > math.pi / 2
    n = len(res)
    assert np.array_equal(res["theta"][: n - 1], full["theta"][: n - 1])
