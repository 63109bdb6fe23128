"""Figures of merit of one run (summary.json). Windows: tracking and DO figures over
t >= start + 10 s (the whole flight when it is shorter than 10 s); the DO figures also leave out
the 2 s after each disturbance jump at 50 s and 100 s."""

from __future__ import annotations

import numpy as np

SETTLE = 10.0
JUMPS = (50.0, 100.0)
JUMP_EXCLUDE = 2.0
AXES = ("x", "y", "z")
ANGLES = ("phi", "theta", "psi")
# controller estimate -> plant true state
ESTIMATES = {"x_hat": "x", "vx_hat": "vx", "y_hat": "y", "vy_hat": "vy", "z_hat": "z",
             "vz_hat": "vz", "phi_hat": "phi", "phi_dot_hat": "phi_dot", "theta_hat": "theta",
             "theta_dot_hat": "theta_dot", "psi_hat": "psi", "psi_dot_hat": "psi_dot"}
DISTURBANCES = ("x", "y", "z", "phi", "theta", "psi")


def _rms(e):
    return float(np.sqrt(np.mean(np.square(e)))) if len(e) else None


def _max_abs(e):
    return float(np.max(np.abs(e))) if len(e) else None


def summarize(res, ctrl_values=()) -> dict:
    s = res.scenario
    cols = {c: i for i, c in enumerate(res.columns)}
    D = res.data
    out = {"name": s["name"], "algorithm": s["algorithm"], "step": s["step"],
           "duration_planned": s["duration"]}
    if len(D) == 0:
        out["duration"] = 0.0
        return out
    t = D[:, 0]
    t0 = s["start_time"]
    out["duration"] = float(t[-1] - t0)
    settle = SETTLE if s["duration"] > SETTLE else 0.0
    out["metric_window"] = f"t >= {t0 + settle:g} s"

    def c(name):
        i = cols.get(name)
        return None if i is None else D[:, i]

    win = t >= t0 + settle
    do_win = win.copy()
    for tj in JUMPS:
        do_win &= ~((t >= tj) & (t < tj + JUMP_EXCLUDE))

    # tracking: true position against the reference the controller used
    rmse, maxe, rmse_est = {}, {}, {}
    for a in AXES:
        e = c(f"plant.{a}") - c(f"controller.ref_{a}")
        rmse[a], maxe[a] = _rms(e[win]), _max_abs(e[win])
        rmse_est[a] = _rms((c(f"controller.{a}_hat") - c(f"controller.ref_{a}"))[win])
    out["rmse"], out["max_error"], out["rmse_estimated_position"] = rmse, maxe, rmse_est
    early = t < t0 + SETTLE
    ez = (c("plant.z") - c("controller.ref_z"))[early]
    out["takeoff_overshoot_z"] = max(0.0, float(ez.max())) if len(ez) else None

    # attitude against the desired angles of the position loop
    out["rmse_attitude"] = {a: _rms((c(f"plant.{a}") - c(f"controller.{a}_des"))[win])
                            for a in ANGLES}
    out["rmse_estimated_attitude"] = {
        a: _rms((c(f"controller.{a}_hat") - c(f"controller.{a}_des"))[win]) for a in ANGLES}
    out["max_abs_roll"] = _max_abs(c("plant.phi"))
    out["max_abs_pitch"] = _max_abs(c("plant.theta"))

    # state estimation (HGO, or the sensors under state feedback)
    out["rmse_state_estimate"] = {k: _rms((c(f"controller.{k}") - c(f"plant.{v}"))[win])
                                  for k, v in ESTIMATES.items()}
    # disturbance observer
    out["rmse_disturbance_estimate"] = {
        a: _rms((c(f"controller.d_hat_{a}") - c(f"plant.d_{a}"))[do_win]) for a in DISTURBANCES}

    # control effort
    up = c("controller.U_p")
    out["control_effort"] = {
        "integral_Up2_N2s": float(np.trapezoid(up ** 2, t)) if len(t) > 1 else 0.0,
        **{f"rms_{u}": _rms(c(f"controller.{u}")) for u in ("U_p", "U_phi", "U_theta", "U_psi")}}

    # rotor saturation, sampled at the recorded rows
    dt_row = s["step"] * max(1, round(s["output_interval"] / s["step"]))
    sat = c("controller.rotor_saturated")
    if sat is not None:
        sat_rows = sat > 0.5
        out["saturation_source"] = "controller.rotor_saturated"
    else:
        params = {v.name: x for v, x in ctrl_values}
        wmin, wmax = params.get("omega_min", 0.0), params.get("omega_max", 1500.0)
        w = np.column_stack([c(f"controller.omega{i}") for i in range(1, 5)])
        sat_rows = ((w <= wmin + 1e-9) | (w >= wmax - 1e-9)).any(axis=1)
        out["saturation_source"] = f"omega at {wmin:g} or {wmax:g} rad/s"
    out["saturated_rows"] = int(sat_rows[1:].sum())
    out["saturation_time_s"] = float(sat_rows[1:].sum() * dt_row)
    out["non_finite_values"] = int((~np.isfinite(D)).sum())
    return out
