#!/usr/bin/env python3
"""Run dist/QuadrotorClosedLoop.ssp in libcosim (fixed step, Jacobi) and, optionally, in fmpy.

    run_ssp.py [--ssp dist/QuadrotorClosedLoop.ssp] [--parameter-set default|table2|authors_code|FILE.ssv]
               [--duration 120] [--step 0.001] [--output-interval 0.01] [--csv out/ssp/<set>/trajectory.csv]
               [--fmpy] [--log-level warning]

libcosim (libcosimpy 0.0.6): the controller's parameter binding of the SSP is pointed at the
chosen .ssv (libcosim applies the first ParameterBinding of each component and offers no other
way to pick a set), the SSP is loaded with `CosimExecution.from_ssp_file(dir, step_size)` and
stepped `duration / step` times. The CSV has `time`, the plant's true position and attitude
`plant.x plant.y plant.z plant.phi plant.theta plant.psi` and the controller's reference
`controller.ref_x controller.ref_y controller.ref_z` (%.17g), one row per output interval,
row 0 at the start time. The final state (every plant output, the reference) is printed.

--fmpy: the same SSP through fmpy's `fmpy.ssp.simulation.simulate_ssp` (0.3.32), three ways
(plain; with the .ssv as read by `read_ssv`; with the .ssv renamed to `controller.<name>`), and
what each gives compared with libcosim (see docs/ssp.md). Its result goes to
<csv folder>/fmpy_trajectory.csv.

The functions are imported by tests/test_ssp.py.
"""

from __future__ import annotations

import argparse
import math
import shutil
import sys
import tempfile
import time
import zipfile
from pathlib import Path

import numpy as np
from lxml import etree

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SSP = ROOT / "dist" / "QuadrotorClosedLoop.ssp"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
}
PLANT, CONTROLLER = "plant", "controller"
CSV_PLANT = ["x", "y", "z", "phi", "theta", "psi"]
CSV_CONTROLLER = ["ref_x", "ref_y", "ref_z"]
PRESETS = ["default", "table2", "authors_code"]


# --- the SSP ------------------------------------------------------------------------------

def read_experiment(ssp: Path) -> dict:
    """DefaultExperiment of the SSD: start, stop and the OSP fixed-step size (None if absent)."""
    with zipfile.ZipFile(ssp) as zf:
        root = etree.fromstring(zf.read("SystemStructure.ssd"))
    de = root.find("ssd:DefaultExperiment", NS)
    out = {"start": 0.0, "stop": None, "step": None}
    if de is not None:
        out["start"] = float(de.get("startTime", "0"))
        if de.get("stopTime") is not None:
            out["stop"] = float(de.get("stopTime"))
        fs = de.find("ssd:Annotations/ssc:Annotation/osp:Algorithm/osp:FixedStepAlgorithm", NS)
        if fs is not None:
            out["step"] = float(fs.get("baseStepSize"))
    return out


def read_ssv_values(path_or_bytes) -> dict:
    """{name: value} of an .ssv (Real -> float, Integer -> int, Boolean -> bool)."""
    if isinstance(path_or_bytes, (bytes, bytearray)):
        root = etree.fromstring(path_or_bytes)
    else:
        root = etree.parse(str(path_or_bytes)).getroot()
    values = {}
    for p in root.findall("ssv:Parameters/ssv:Parameter", NS):
        el = next(iter(p))
        tag = etree.QName(el).localname
        v = el.get("value")
        values[p.get("name")] = (float(v) if tag == "Real" else int(v) if tag == "Integer"
                                 else v in ("true", "1") if tag == "Boolean" else v)
    return values


def ssv_source(parameter_set: str) -> str | Path:
    """'default' -> 'resources/default.ssv' (inside the SSP); a path -> that file."""
    if parameter_set in PRESETS or (not parameter_set.endswith(".ssv") and "/" not in parameter_set):
        return f"resources/{parameter_set}.ssv"
    p = Path(parameter_set)
    if not p.is_file():
        raise FileNotFoundError(parameter_set)
    return p.resolve()


def prepare_ssp(ssp: Path, parameter_set: str, workdir: Path) -> Path:
    """Extract the SSP into workdir and bind the controller to the chosen parameter set.

    Returns the folder (libcosim loads a folder holding SystemStructure.ssd as it loads the
    archive). The SSD is changed only in the controller's ParameterBinding source."""
    with zipfile.ZipFile(ssp) as zf:
        zf.extractall(workdir)
    src = ssv_source(parameter_set)
    if isinstance(src, Path):
        shutil.copyfile(src, workdir / "resources" / "user.ssv")
        src = "resources/user.ssv"
    elif not (workdir / src).is_file():
        raise FileNotFoundError(f"{ssp} has no {src}")
    ssd_path = workdir / "SystemStructure.ssd"
    tree = etree.parse(str(ssd_path))
    comp = tree.getroot().find(f"ssd:System/ssd:Elements/ssd:Component[@name='{CONTROLLER}']", NS)
    pbs = comp.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS)
    if len(pbs) != 1:
        raise ValueError("expected one ParameterBinding on the controller")
    pbs[0].set("source", src)
    tree.write(str(ssd_path), xml_declaration=True, encoding="UTF-8")
    return workdir


def ssp_variant(ssp: Path, parameter_set: str, out: Path) -> Path:
    """A copy of the .ssp archive with the controller bound to another parameter set."""
    with tempfile.TemporaryDirectory(prefix="ssp-variant-") as d:
        folder = prepare_ssp(ssp, parameter_set, Path(d))
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
            for f in sorted(folder.rglob("*")):
                if f.is_file():
                    zout.write(f, f.relative_to(folder).as_posix())
    return out


# --- libcosim -----------------------------------------------------------------------------

def _lc():
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimEnums import CosimVariableType, CosimVariableCausality
    from libcosimpy.CosimLogging import log_output_level, CosimLogLevel
    return CosimExecution, CosimObserver, CosimVariableType, CosimVariableCausality, \
        log_output_level, CosimLogLevel


def set_log_level(level: str):
    *_, log_output_level, CosimLogLevel = _lc()
    log_output_level(getattr(CosimLogLevel, level.upper()))


class LibcosimRun:
    """The result of :func:`run_libcosim`."""

    def __init__(self):
        self.columns: list[str] = []
        self.data: np.ndarray | None = None
        self.final: dict[str, float] = {}   # every real output of both, 'plant.x' ...
        self.parameters: dict[str, float] = {}  # the controller's parameters as libcosim ran them
        self.wall = 0.0
        self.steps = 0
        self.ok = True
        self.error = None


def run_libcosim(ssp: Path = DEFAULT_SSP, parameter_set: str = "default", duration: float | None = None,
                 step: float | None = None, output_every: int = 1) -> LibcosimRun:
    """Run the SSP in libcosim's fixed-step (Jacobi) algorithm; see the module doc."""
    CosimExecution, CosimObserver, VT, VC, *_ = _lc()
    exp = read_experiment(ssp)
    step = step or exp["step"] or 0.001
    if duration is None:
        duration = (exp["stop"] if exp["stop"] is not None else 120.0) - exp["start"]
    step_ns = int(round(step * 1e9))
    n = int(round(duration / step))
    res = LibcosimRun()
    with tempfile.TemporaryDirectory(prefix="ssp-libcosim-") as d:
        folder = prepare_ssp(Path(ssp), parameter_set, Path(d))
        ex = CosimExecution.from_ssp_file(str(folder), step_size=step_ns)
        idx = {s.name.decode(): s.index for s in ex.slave_infos()}
        variables = {k: ex.slave_variables(i) for k, i in idx.items()}
        vr = {k: {v.name.decode(): v.reference for v in vs} for k, vs in variables.items()}
        last = CosimObserver.create_last_value()
        ex.add_observer(last)
        series = CosimObserver.create_time_series()
        ex.add_observer(series)
        rec = [(PLANT, n_) for n_ in CSV_PLANT] + [(CONTROLLER, n_) for n_ in CSV_CONTROLLER]
        for comp, name in rec:
            series.start_time_series(idx[comp], vr[comp][name], VT.REAL)
        p_vrs = [vr[PLANT][x] for x in CSV_PLANT]
        c_vrs = [vr[CONTROLLER][x] for x in CSV_CONTROLLER]
        t0 = exp["start"]
        rows = [None]  # row 0 filled from the time series (the values after initialization)
        times = [t0]
        wall0 = time.perf_counter()
        for k in range(n):
            if not ex.step():
                res.ok = False
                res.error = f"libcosim step {k} (t = {t0 + k * step!r} s) failed: {ex.status()}"
                break
            res.steps = k + 1
            if k == 0:
                # row 0: the values after initialization, step 0 of the time series (read
                # now: its buffer keeps only the latest samples). libcosimpy trims the samples
                # by counting step numbers equal to 0, so ask for 2 to get 1.
                rows[0] = []
                for comp, name in rec:
                    _, _, values = series.time_series_real_samples(idx[comp], vr[comp][name], 0, 2)
                    rows[0].append(values[0] if values else math.nan)
                for comp, name in rec:
                    series.stop_time_series(idx[comp], vr[comp][name], VT.REAL)
            if (k + 1) % output_every == 0:
                times.append((k + 1) * step_ns / 1e9 + t0)
                rows.append(last.last_real_values(idx[PLANT], p_vrs)
                            + last.last_real_values(idx[CONTROLLER], c_vrs))
        res.wall = time.perf_counter() - wall0
        if rows[0] is None:
            rows[0] = [math.nan] * len(rec)
        res.columns = ["time"] + [f"{c}.{x}" for c, x in rec]
        res.data = np.column_stack([np.array(times), np.array(rows, dtype=float)])
        for comp in (PLANT, CONTROLLER):
            reals = [v for v in variables[comp] if v.type == VT.REAL.value
                     and v.causality in (VC.OUTPUT.value, VC.PARAMETER.value)]
            vals = last.last_real_values(idx[comp], [v.reference for v in reals])
            for v, x in zip(reals, vals):
                key = f"{comp}.{v.name.decode()}"
                if v.causality == VC.OUTPUT.value:
                    res.final[key] = x
                else:
                    res.parameters[key] = x
        del ex
    return res


# --- fmpy ---------------------------------------------------------------------------------

def run_fmpy(ssp: Path, duration: float, step: float, parameter_set=None):
    """fmpy.ssp.simulation.simulate_ssp as a user calls it (stop_time and step_size given)."""
    from fmpy.ssp.simulation import simulate_ssp
    return simulate_ssp(str(ssp), stop_time=duration, step_size=step, parameter_set=parameter_set)


def prefixed_parameter_set(ssp: Path, parameter_set: str):
    """The chosen .ssv as an fmpy ParameterSet with names `controller.<name>` (what fmpy's
    set_parameters needs), plus the plant's mission values as `plant.<name>`."""
    from fmpy.ssp.ssd import read_ssv
    src = ssv_source(parameter_set)
    ps = read_ssv(str(ssp), resource=src) if isinstance(src, str) else read_ssv(str(src))
    mission = read_ssv(str(ssp), resource="resources/mission.ssv")
    for p in ps.parameters:
        p.name = f"{CONTROLLER}.{p.name}"
    for p in mission.parameters:
        if p.type == "Boolean":   # fmpy's set_value sets `value != 0.0`: a string is always True
            p.value = 1.0 if p.value in ("true", "1") else 0.0
        p.name = f"{PLANT}.{p.name}"
        ps.parameters.append(p)
    return ps


def fmpy_report(ssp: Path, parameter_set: str, duration: float, step: float, lc: LibcosimRun) -> list[str]:
    """What simulate_ssp gives, compared with the libcosim run `lc` (same duration and step)."""
    from fmpy.ssp.ssd import read_ssv
    lines = []
    with tempfile.TemporaryDirectory(prefix="ssp-fmpy-") as d:
        variant = ssp_variant(ssp, parameter_set, Path(d) / "variant.ssp")
        runs = {}
        t = time.perf_counter()
        runs["plain"] = run_fmpy(variant, duration, step)
        wall = time.perf_counter() - t
        src = ssv_source(parameter_set)
        raw = read_ssv(str(variant), resource=src) if isinstance(src, str) else read_ssv(str(src))
        runs["raw_ssv"] = run_fmpy(variant, duration, step, parameter_set=raw)
        runs["prefixed"] = run_fmpy(variant, duration, step, parameter_set=prefixed_parameter_set(variant, parameter_set))
    plain = runs["plain"]
    lines.append(f"fmpy simulate_ssp: {len(plain)} rows, first row time {float(plain['time'][0])!r} "
                 f"(values after the first step), last row time {float(plain['time'][-1])!r}, "
                 f"{wall:.1f} s wall")
    lines.append(f"  first step: plant.U_p (thrust of the rotor speeds applied) = "
                 f"{float(plain['plant.U_p'][0])!r} N -> the plant's omega1..4 inputs start at 0")
    lines.append(f"  the controller's first command (plant.omega1 after step 1): {float(plain['plant.omega1'][0])!r} rad/s")
    lc_final = np.array([lc.final[f"plant.{x}"] for x in CSV_PLANT])
    for key, label in [("plain", "bindings ignored (FMU start values)"),
                       ("raw_ssv", "parameter_set=read_ssv(...) (bare names)"),
                       ("prefixed", "parameter_set with 'controller.'/'plant.' names")]:
        r = runs[key]
        fin = np.array([r[f"plant.{x}"][-1] for x in CSV_PLANT])
        err = np.sqrt((r["plant.x"] - r["controller.ref_x"]) ** 2 + (r["plant.y"] - r["controller.ref_y"]) ** 2
                      + (r["plant.z"] - r["controller.ref_z"]) ** 2)
        lines.append(f"  {label}: final x y z = {fin[0]:.6f} {fin[1]:.6f} {fin[2]:.6f}; "
                     f"max |pos - ref| over the last 10 s = {err[-int(round(10 / step)):].max():.4f} m; "
                     f"max |final - libcosim| = {np.abs(fin - lc_final).max():.3e}")
    same = all(np.array_equal(runs["plain"][c], runs["raw_ssv"][c]) for c in plain.dtype.names)
    lines.append(f"  plain and bare-name runs identical: {same}")
    return lines, runs


# --- CLI ----------------------------------------------------------------------------------

def write_csv(path: Path, columns, data):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="\n") as f:
        f.write(",".join(columns) + "\n")
        np.savetxt(f, data, fmt="%.17g", delimiter=",")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ssp", type=Path, default=DEFAULT_SSP)
    ap.add_argument("--parameter-set", default="default",
                    help="default, table2, authors_code (the .ssv in the SSP) or a path to an .ssv")
    ap.add_argument("--duration", type=float, default=None, help="s (default: the SSD's experiment)")
    ap.add_argument("--step", type=float, default=None, help="s (default: the SSD's baseStepSize)")
    ap.add_argument("--output-interval", type=float, default=None, help="CSV row spacing, s (default: step)")
    ap.add_argument("--csv", type=Path, default=None, help="default out/ssp/<set>/trajectory.csv")
    ap.add_argument("--fmpy", action="store_true", help="also run fmpy's simulate_ssp and report")
    ap.add_argument("--log-level", default="warning",
                    choices=["trace", "debug", "info", "warning", "error", "fatal"],
                    help="libcosim's log level (trace shows every FMI call the FMUs log)")
    args = ap.parse_args(argv)
    if not args.ssp.is_file():
        print(f"run_ssp: {args.ssp} is missing: run scripts/build_ssp.py", file=sys.stderr)
        return 1
    exp = read_experiment(args.ssp)
    step = args.step or exp["step"] or 0.001
    duration = args.duration if args.duration is not None else exp["stop"] - exp["start"]
    every = max(1, int(round((args.output_interval or step) / step)))
    set_name = Path(args.parameter_set).stem
    csv = args.csv or ROOT / "out" / "ssp" / set_name / "trajectory.csv"

    set_log_level(args.log_level)
    print(f"[run_ssp] libcosim: {args.ssp.name}, parameter set {args.parameter_set}, "
          f"{duration} s at h = {step} s (fixed step, Jacobi)")
    try:
        lc = run_libcosim(args.ssp, args.parameter_set, duration, step, every)
    except FileNotFoundError as e:
        print(f"run_ssp: no parameter set {args.parameter_set!r}: {e} (choose one of "
              f"{', '.join(PRESETS)} or a path to an .ssv)", file=sys.stderr)
        return 1
    write_csv(csv, lc.columns, lc.data)
    print(f"[run_ssp] {lc.steps} steps in {lc.wall:.1f} s; wrote {csv} ({len(lc.data)} rows)")
    if not lc.ok:
        print(f"[run_ssp] error: {lc.error}", file=sys.stderr)
    t_end = exp["start"] + lc.steps * step
    print(f"final state at t = {t_end:.6g} s:")
    for grp in (["x", "y", "z"], ["vx", "vy", "vz"], ["phi", "theta", "psi"],
                ["phi_dot", "theta_dot", "psi_dot"]):
        print("  " + "  ".join(f"{g} = {lc.final['plant.' + g]: .9f}" for g in grp))
    ref = [lc.final[f"controller.ref_{a}"] for a in "xyz"]
    pos = [lc.final[f"plant.{a}"] for a in "xyz"]
    print("  reference " + "  ".join(f"ref_{a} = {r: .9f}" for a, r in zip("xyz", ref))
          + f"   |pos - ref| = {math.dist(pos, ref):.6f} m")
    print("  omega1..4 = " + " ".join(f"{lc.final[f'controller.omega{i}']:.3f}" for i in range(1, 5)))
    if args.fmpy:
        lines, runs = fmpy_report(args.ssp, args.parameter_set, duration, step, lc)
        print("\n".join(lines))
        r = runs["plain"]
        write_csv(csv.with_name("fmpy_trajectory.csv"), list(r.dtype.names),
                  np.column_stack([r[c].astype(float) for c in r.dtype.names]))
    return 0 if lc.ok else 1


if __name__ == "__main__":
    sys.exit(main())
