"""Fly the paper mission with the full controller, each ablation, the PID baseline and both
gain presets; write out/comparison/comparison.csv, comparison.md and rmse_bars.png.

    quadsim-compare [--out out] [--no-progress] [--engine native|fmpy]
    (or: .venv/bin/python scripts/compare.py ...)

The runs are the scenario files below (scenarios/); their trajectories are not written (pass
--write-runs to also get out/<name>/ for each).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

from . import scenario as sc
from .fmu import FMULoadError, preflight
from .master import _jsonable, run_scenario
from .scenario import ScenarioError, load_scenario

RUNS = [  # (label, scenario file)
    ("full controller (DO + HGO)", "paper_mission.json"),
    ("no disturbance observer", "no_disturbance_observer.json"),
    ("state feedback (no HGO)", "state_feedback.json"),
    ("PID baseline", "pid.json"),
    ("Table 2 preset", "preset_table2.json"),
    ("author's-code preset", "preset_authors_code.json"),
]

FIELDS = ["configuration", "scenario", "ok", "rmse_x", "rmse_y", "rmse_z", "max_err_x",
          "max_err_y", "max_err_z", "takeoff_overshoot_z", "rmse_phi", "rmse_theta", "rmse_psi",
          "max_abs_roll", "max_abs_pitch", "do_rmse_x", "do_rmse_y", "do_rmse_z",
          "do_rmse_phi", "do_rmse_theta", "do_rmse_psi", "rms_U_p", "saturation_time_s",
          "wall_time_s", "error"]


def row_of(label, res):
    s = res.summary
    r = {"configuration": label, "scenario": s["name"], "ok": res.ok,
         "takeoff_overshoot_z": s.get("takeoff_overshoot_z"),
         "max_abs_roll": s.get("max_abs_roll"), "max_abs_pitch": s.get("max_abs_pitch"),
         "rms_U_p": s.get("control_effort", {}).get("rms_U_p"),
         "saturation_time_s": s.get("saturation_time_s"), "wall_time_s": s.get("wall_time_s"),
         "error": (s.get("error") or {}).get("message", "")}
    for a in "xyz":
        r[f"rmse_{a}"] = s.get("rmse", {}).get(a)
        r[f"max_err_{a}"] = s.get("max_error", {}).get(a)
    for a in ("phi", "theta", "psi"):
        r[f"rmse_{a}"] = s.get("rmse_attitude", {}).get(a)
    for a in ("x", "y", "z", "phi", "theta", "psi"):
        r[f"do_rmse_{a}"] = s.get("rmse_disturbance_estimate", {}).get(a)
    return r


def fmt(x, nd=4):
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "FAILED"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return str(x)


def write_md(rows, path, cmd, engine="fmpy"):
    """comparison.md; ``engine``: the loop that flew the runs ("native" or "fmpy")."""
    loop = "the native engine" if engine == "native" else "the fmpy master"
    lines = [
        f"# Paper mission: full controller, ablations, PID baseline, presets ({loop})",
        "",
        f"Produced by `{cmd}`. 120 s, 1 ms, Gauss-Seidel (plant first); RMSE and max error of "
        "the true position against the controller's reference over t >= 10 s; overshoot = max "
        "of z - z_ref over t < 10 s (0 if none); DO RMSE = d_hat - d over t >= 10 s without "
        "[50, 52) and [100, 102) s. The DO figures of the runs without DO in the law are those "
        "of the observer that still runs.",
        "",
        "| configuration | RMSE x / y / z [m] | max err x / y / z [m] | z overshoot [m] | "
        "attitude RMSE φ / θ / ψ [rad] | max abs roll / pitch [rad] | DO RMSE x / y / z [m/s²] "
        "| saturation [s] | wall [s] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['configuration']}{'' if r['ok'] else ' (FAILED)'} | "
            f"{' / '.join(fmt(r[f'rmse_{a}']) for a in 'xyz')} | "
            f"{' / '.join(fmt(r[f'max_err_{a}']) for a in 'xyz')} | {fmt(r['takeoff_overshoot_z'])} | "
            f"{' / '.join(fmt(r[f'rmse_{a}']) for a in ('phi', 'theta', 'psi'))} | "
            f"{fmt(r['max_abs_roll'], 3)} / {fmt(r['max_abs_pitch'], 3)} | "
            f"{' / '.join(fmt(r[f'do_rmse_{a}']) for a in 'xyz')} | "
            f"{fmt(r['saturation_time_s'], 3)} | {fmt(r['wall_time_s'], 1)} |")
    failed = [r for r in rows if not r["ok"]]
    for r in failed:
        lines += ["", f"**{r['configuration']} failed**: {r['error']}"]
    path.write_text("\n".join(lines) + "\n")


def bar_chart(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 2, figsize=(13, 5.6), layout="constrained")
    n = len(rows)
    w = 0.8 / n
    for ax, keys, ticks, unit, title in (
            (axs[0], ["rmse_x", "rmse_y", "rmse_z"], ["x", "y", "z"], "m", "position"),
            (axs[1], ["rmse_phi", "rmse_theta", "rmse_psi"], ["roll φ", "pitch θ", "yaw ψ"], "rad",
             "attitude (against φ_des, θ_des, ψ_des)")):
        x = np.arange(len(keys))
        for i, r in enumerate(rows):
            vals = [r[k] if r[k] is not None else np.nan for k in keys]
            ax.bar(x + (i - (n - 1) / 2) * w, vals, w, label=r["configuration"])
        ax.set_xticks(x, ticks)
        ax.set_yscale("log")
        ax.set_xlabel("axis")
        ax.set_ylabel(f"RMSE over t >= 10 s [{unit}] (log scale)")
        ax.set_title(title)
        ax.grid(True, axis="y", which="both", alpha=0.3)
    fig.legend(*axs[0].get_legend_handles_labels(), loc="outside lower center", ncol=3, fontsize=9)
    fig.suptitle("Paper mission: RMSE of each configuration")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="quadsim-compare", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=Path("out"),
                   help="output folder (default: out/ of the working folder): comparison/ in it")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--write-runs", action="store_true",
                   help="also write out/<name>/ (CSV, summary, figures) of every run")
    p.add_argument("--engine", choices=("native", "fmpy"), default=None,
                   help="the loop: native (the Rust master's; the default when quadsim_native is "
                        "installed) or fmpy; same results")
    p.add_argument("--plant", type=Path, default=None,
                   help="plant FMU (default: dist/QuadrotorPlant.fmu)")
    p.add_argument("--controller", type=Path, default=None,
                   help="controller FMU (default: dist/QuadrotorController.fmu)")
    args = p.parse_args(argv)
    from .master import engine_for
    from .native import NativeUnavailable
    given = {"plant": args.plant, "controller": args.controller}   # (the two options' components)
    try:
        args.engine = engine_for(args.engine, sc.system_of({}), sc.fmu_files({}, given),
                                 note=lambda m: print(m, file=sys.stderr))
    except NativeUnavailable as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    try:
        scenarios = [(label, load_scenario(sc.SCENARIOS / f)) for label, f in RUNS]
        files = {s["name"]: sc.fmu_files(s, given) for _, s in scenarios}
        for f in {f for fs in files.values() for f in fs.values()}:
            preflight(f)   # a broken FMU is bad input: one message, nothing flown
    except (ScenarioError, FMULoadError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    folder = args.out / "comparison"
    folder.mkdir(parents=True, exist_ok=True)
    rows, summaries = [], {}
    for label, s in scenarios:
        res = run_scenario(s, out_dir=args.out if args.write_runs else None,
                           progress=not args.no_progress, engine=args.engine,
                           fmus=files[s["name"]])
        print(f"{label}: {'ok' if res.ok else 'FAILED'} "
              f"({res.summary['wall_time_s']:.1f} s wall)", file=sys.stderr)
        rows.append(row_of(label, res))
        summaries[s["name"]] = res.summary
    with open(folder / "comparison.csv", "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=FIELDS)
        wr.writeheader()
        for r in rows:
            wr.writerow({k: ("" if r[k] is None else (f"{r[k]:.10g}" if isinstance(r[k], float)
                                                     else r[k])) for k in FIELDS})
    with open(folder / "summaries.json", "w") as f:
        json.dump(_jsonable(summaries), f, indent=2)
    write_md(rows, folder / "comparison.md", "quadsim-compare", args.engine)
    bar_chart(rows, folder / "rmse_bars.png")
    print((folder / "comparison.md").read_text())
    return 0 if all(r["ok"] for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
