"""The closed loop of docs/scenario-format.md on fmpy's FMU2Slave: initialization, Gauss-Seidel
(plant first) or Jacobi stepping, recording, and the outputs of a run (CSV, summary, figures)."""

from __future__ import annotations

import ctypes
import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import scenario as sc
from .fmu import FMUCallError, Slave, status_name, vr_array

# Wiring (interface.md): plant output -> controller input of the same name.
PLANT_TO_CONTROLLER = ["meas_x", "meas_y", "meas_z", "meas_phi", "meas_theta", "meas_psi",
                       "vx", "vy", "vz", "phi_dot", "theta_dot", "psi_dot"]
CONTROLLER_TO_PLANT = ["omega1", "omega2", "omega3", "omega4"]
REFERENCE_INPUTS = ["x_ref", "y_ref", "z_ref", "psi_ref"]


@dataclass
class Result:
    scenario: dict
    columns: list
    data: np.ndarray
    summary: dict = field(default_factory=dict)
    ok: bool = True
    error: str | None = None
    out_dir: Path | None = None
    log: dict = field(default_factory=dict)   # role -> last log lines of the FMU

    def column(self, name: str) -> np.ndarray:
        """One column by its CSV name (``time``, ``plant.x``, ``controller.ref_x`` ...)."""
        try:
            return self.data[:, self.columns.index(name)]
        except ValueError:
            raise KeyError(f"no column {name!r} in the result") from None


class _Recorder:
    """Reads every output of one FMU into a slice of a row, with buffers made once."""

    def __init__(self, slave: Slave, first_col: int):
        outs = slave.info.outputs
        self.slave = slave
        self.names = [v.name for v in outs]
        groups = {"Real": [], "Integer": [], "Boolean": []}
        for i, v in enumerate(outs):
            t = "Integer" if v.type == "Enumeration" else v.type
            if t in groups:
                groups[t].append((first_col + i, v.valueReference))
        self.parts = []
        for t, items in groups.items():
            if not items:
                continue
            cols = np.array([c for c, _ in items])
            vrs = vr_array([r for _, r in items])
            buf = (ctypes.c_double if t == "Real" else ctypes.c_int) * len(items)
            buf = buf()
            self.parts.append((t, cols, vrs, buf, np.ctypeslib.as_array(buf)))

    def read(self, row: np.ndarray):
        for t, cols, vrs, buf, view in self.parts:
            if t == "Real":
                self.slave.get_real_into(vrs, buf)
            else:
                self.slave.get_int_into(vrs, buf, boolean=(t == "Boolean"))
            row[cols] = view


def _finite(buf, names, role, t):
    if not math.isfinite(sum(buf)):
        bad = [n for n, x in zip(names, buf) if not math.isfinite(x)]
        if bad:  # (a sum can overflow to inf from finite values: only real non-finite count)
            raise _NonFinite(f"{role} output(s) {', '.join(f'{n} = {buf[names.index(n)]}' for n in bad)} "
                             f"at t = {t!r} s are not finite")


class _NonFinite(Exception):
    pass


def run_scenario(scenario, out_dir=None, progress=True, plant_fmu=sc.PLANT_FMU,
                 controller_fmu=sc.CONTROLLER_FMU, figures=True, csv=True) -> Result:
    """Fly a scenario (path, dict or the result of :func:`load_scenario`).

    ``out_dir``: None keeps the run in memory; otherwise the files go to
    ``<out_dir>/<scenario name>/`` (trajectory.csv, summary.json, PNG figures).
    Raises :class:`ScenarioError` for a bad scenario; an FMU failure during the run does not
    raise: it ends the run, ``ok`` is False and ``error`` says which call failed, when, and what
    the FMU logged."""
    s = sc.load_scenario(scenario, plant_fmu=None, controller_fmu=None)
    plant_values, ctrl_values, pinfo, cinfo = sc.resolve(s, plant_fmu, controller_fmu)

    h, t0, N = s["step"], s["start_time"], sc.n_steps(s)
    every = sc.output_every(s)
    t_stop = t0 + s["duration"]
    jacobi = s["algorithm"] == "jacobi"
    ref_f = sc.reference_function(s["reference"])

    columns = (["time"] + [f"plant.{v.name}" for v in pinfo.outputs]
               + [f"controller.{v.name}" for v in cinfo.outputs])
    n_rows = N // every + 1
    data = np.full((n_rows, len(columns)), np.nan)
    rows = 0
    error = None
    err_detail = {}
    wall0 = time.perf_counter()

    plant = Slave(pinfo, "plant")
    ctrl = Slave(cinfo, "controller")
    pbar = None
    phase = "instantiation"
    t_now = t0
    k = -1  # the step under way (steps 0 .. k-1 are complete)
    try:
        # value-reference arrays and buffers, made once
        p_out_vr = vr_array([pinfo.variables[n].valueReference for n in PLANT_TO_CONTROLLER])
        c_in_vr = vr_array([cinfo.variables[n].valueReference for n in PLANT_TO_CONTROLLER])
        c_out_vr = vr_array([cinfo.variables[n].valueReference for n in CONTROLLER_TO_PLANT])
        p_in_vr = vr_array([pinfo.variables[n].valueReference for n in CONTROLLER_TO_PLANT])
        c_ref_vr = vr_array([cinfo.variables[n].valueReference for n in REFERENCE_INPUTS])
        meas = (ctypes.c_double * len(PLANT_TO_CONTROLLER))()
        omega = (ctypes.c_double * len(CONTROLLER_TO_PLANT))()
        refbuf = (ctypes.c_double * 4)()
        rec_p = _Recorder(plant, 1)
        rec_c = _Recorder(ctrl, 1 + len(pinfo.outputs))

        def record(t):
            nonlocal rows
            row = data[rows]
            row[0] = t
            rec_p.read(row)
            rec_c.read(row)
            rows += 1

        def set_reference(t):
            r = ref_f(np.array([t]))[0]
            for i in range(4):
                refbuf[i] = r[i]
            _finite(refbuf, REFERENCE_INPUTS, "reference", t)
            ctrl.set_real_from(c_ref_vr, refbuf)

        # 1. instantiate, setup experiment
        plant.instantiate()
        ctrl.instantiate()
        phase = "initialization"
        plant.setup_experiment(t0, t_stop)
        ctrl.setup_experiment(t0, t_stop)
        # 2. parameters (preset first, then the scenario's, then the reference kind)
        plant.set_start_values(plant_values)
        ctrl.set_start_values(ctrl_values)
        # 3.
        plant.enter_initialization_mode()
        ctrl.enter_initialization_mode()
        # 4. plant outputs -> controller (and the external reference at start_time)
        plant.get_real_into(p_out_vr, meas)
        _finite(meas, PLANT_TO_CONTROLLER, "plant", t0)
        ctrl.set_real_from(c_in_vr, meas)
        if ref_f is not None:
            set_reference(t0)
        # 5.
        plant.exit_initialization_mode()
        ctrl.exit_initialization_mode()
        # 6. controller commands -> plant
        ctrl.get_real_into(c_out_vr, omega)
        _finite(omega, CONTROLLER_TO_PLANT, "controller", t0)
        plant.set_real_from(p_in_vr, omega)
        # 7.
        record(t0)

        phase = "stepping"
        from tqdm import tqdm
        show = progress and sys.stderr.isatty()
        pbar = tqdm(total=N, unit="step", unit_scale=True, desc=s["name"], delay=2.0,
                    disable=not show, leave=False, mininterval=0.5)
        chunk = 2000

        p_step, c_step = plant.do_step, ctrl.do_step
        p_get, p_set = plant.get_real_into, plant.set_real_from
        c_get, c_set = ctrl.get_real_into, ctrl.set_real_from
        ref_table = None
        exact_clock = s.get("clock", "exact") == "exact"
        tk = sc.communication_points
        for k in range(N):
            if exact_clock:
                t_now = t0 + k * h
                t_next = t0 + (k + 1) * h
                hk = h
            else:
                t_now, t_next = tk(s, k), tk(s, k + 1)
                hk = t_next - t_now
            if ref_f is not None and (ref_table is None or k % 10000 == 0):
                # the reference at every time the controller's inputs describe, 10000 at a time
                kk = np.arange(k, min(N, k + 10000)) + (0 if jacobi else 1)
                ref_table = ref_f(t0 + kk * h if exact_clock else tk(s, kk))
                ref_base = k
            if jacobi:
                p_get(p_out_vr, meas)
                c_get(c_out_vr, omega)
                _finite(meas, PLANT_TO_CONTROLLER, "plant", t_now)
                _finite(omega, CONTROLLER_TO_PLANT, "controller", t_now)
                c_set(c_in_vr, meas)
                p_set(p_in_vr, omega)
                if ref_f is not None:
                    r = ref_table[k - ref_base]
                    refbuf[0], refbuf[1], refbuf[2], refbuf[3] = r
                    _finite(refbuf, REFERENCE_INPUTS, "reference", t_now)
                    c_set(c_ref_vr, refbuf)
                p_step(t_now, hk)
                c_step(t_now, hk)
            else:
                p_step(t_now, hk)
                p_get(p_out_vr, meas)
                _finite(meas, PLANT_TO_CONTROLLER, "plant", t_next)
                c_set(c_in_vr, meas)
                if ref_f is not None:
                    r = ref_table[k - ref_base]
                    refbuf[0], refbuf[1], refbuf[2], refbuf[3] = r
                    _finite(refbuf, REFERENCE_INPUTS, "reference", t_next)
                    c_set(c_ref_vr, refbuf)
                c_step(t_now, hk)
                c_get(c_out_vr, omega)
                _finite(omega, CONTROLLER_TO_PLANT, "controller", t_next)
                p_set(p_in_vr, omega)
            if (k + 1) % every == 0:
                record(t_next)
                if not np.isfinite(data[rows - 1]).all():
                    bad = [c for c, x in zip(columns, data[rows - 1]) if not np.isfinite(x)]
                    raise _NonFinite(f"recorded output(s) {', '.join(bad[:8])} at t = {t_next!r} s "
                                     "are not finite")
            if (k + 1) % chunk == 0:
                pbar.update(chunk)
    except FMUCallError as e:
        who = plant if e.fmu == "plant" else ctrl
        error = (f"{e.fmu} ({who.info.identifier}): {e.call}{e.detail} returned "
                 f"{status_name(e.status)} during {phase} at t = {t_now!r} s")
        err_detail = {"fmu": e.fmu, "call": e.call + e.detail, "status": status_name(e.status),
                      "phase": phase, "time": t_now}
    except _NonFinite as e:
        error = f"non-finite value during {phase}: {e}"
        err_detail = {"fmu": None, "call": None, "status": "non-finite value", "phase": phase,
                      "time": t_now}
    finally:
        if pbar is not None:
            pbar.close()
        plant.terminate_and_free()
        ctrl.terminate_and_free()
    wall = time.perf_counter() - wall0

    logs = {"plant": list(plant.logger.lines), "controller": list(ctrl.logger.lines)}
    if error is not None:
        tail = []
        for role in ("plant", "controller"):
            for line in logs[role][-10:]:
                tail.append(f"  {role}: {line}")
        error += "\nFMU log:\n" + ("\n".join(tail) if tail else "  (no messages)")
        err_detail["log"] = {r: logs[r][-20:] for r in logs}
        err_detail["message"] = error.split("\nFMU log:")[0]

    data = data[:rows]
    res = Result(scenario=s, columns=columns, data=data, ok=error is None, error=error, log=logs)
    from .metrics import summarize
    res.summary = summarize(res, ctrl_values=ctrl_values)
    res.summary.update({
        "ok": res.ok,
        "error": err_detail or None,
        "steps_planned": N,
        "steps_done": N if error is None else max(k, 0),
        "rows": rows,
        "wall_time_s": wall,
        "warnings": {"plant": plant.logger.counts["warning"],
                     "controller": ctrl.logger.counts["warning"]},
        "first_warnings": plant.logger.first_warnings[:5] + ctrl.logger.first_warnings[:5],
    })
    if out_dir is not None:
        write_outputs(res, Path(out_dir) / s["name"], figures=figures, csv=csv)
    return res


def write_csv(res: Result, path: Path):
    """trajectory.csv as the contract has it: header, then %.17g numbers (Booleans 0/1)."""
    with open(path, "w", newline="\n") as f:
        f.write(",".join(res.columns) + "\n")
        if len(res.data):
            np.savetxt(f, res.data, fmt="%.17g", delimiter=",")


def write_outputs(res: Result, folder: Path, figures=True, csv=True):
    folder.mkdir(parents=True, exist_ok=True)
    res.out_dir = folder
    if csv:
        write_csv(res, folder / "trajectory.csv")
    if figures and len(res.data) > 1:
        from .plots import make_figures
        res.summary["figures"] = make_figures(res, folder)
    with open(folder / "summary.json", "w") as f:
        json.dump(_jsonable({"scenario": res.scenario, **res.summary}), f, indent=2)
        f.write("\n")


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.floating, float)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x
