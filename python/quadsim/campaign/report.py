"""The campaign's table, summary and figures, from its chunk files."""

from __future__ import annotations

import json
import math
import textwrap
from pathlib import Path

import numpy as np

from ..metrics import settle_time
from . import grid as gridmod
from . import spec as sp

PERCENTILES = (5, 25, 50, 75, 95, 99)
METRICS = ["rmse_x", "rmse_y", "rmse_z", "rmse_pos", "max_err_x", "max_err_y", "max_err_z",
           "max_err", "max_abs_roll", "max_abs_pitch", "saturation_time_s"]
UNITS = {"rmse_x": "m", "rmse_y": "m", "rmse_z": "m", "rmse_pos": "m", "max_err_x": "m",
         "max_err_y": "m", "max_err_z": "m", "max_err": "m", "max_abs_roll": "rad",
         "max_abs_pitch": "rad", "saturation_time_s": "s"}
N_WORST = 10


def _fmt_csv(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return ""
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    s = str(v)
    if any(ch in s for ch in ',"\n'):
        s = '"' + s.replace('"', '""') + '"'
    return s


def write_csv(path: Path, rows: list, cols: list):
    with open(path, "w", newline="\n") as f:
        f.write(",".join(cols) + "\n")
        for r in rows:
            f.write(",".join(_fmt_csv(r[c]) for c in cols) + "\n")


def wilson(k: int, n: int, z: float = 1.959963984540054):
    if n == 0:
        return [math.nan, math.nan]
    p = k / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return [max(0.0, mid - half), min(1.0, mid + half)]


def replay_command(c: sp.Campaign, k: int) -> str:
    """The command that flies flight k again, with its figures, as printed from any folder:
    absolute paths (the console command of this environment, the campaign file, its output
    folder and FMUs: replay_args)."""
    import shlex
    import sys
    cmd = Path(sys.executable).parent / "quadsim-campaign"
    exe = shlex.quote(str(cmd)) if cmd.is_file() else \
        f"{shlex.quote(sys.executable)} -m quadsim.campaign.cli"
    src = shlex.quote(str(Path(c.source).resolve())) if c.source != "campaign" else c.source
    extra = f" {c.replay_args}" if c.replay_args else ""
    return f"{exe} {src}{extra} --replay {k}"


def summarize(c: sp.Campaign, rows: list, key: str) -> dict:
    n = len(rows)
    failed = [r for r in rows if r["failed"]]
    kinds = {}
    for r in failed:
        kinds[r["failure_kind"]] = kinds.get(r["failure_kind"], 0) + 1
    comp = [r for r in rows if r["completed"]]
    pct = {}
    for m in METRICS:
        x = np.array([r[m] for r in comp], dtype=float)
        x = x[np.isfinite(x)]
        if len(x):
            pct[m] = {**{f"p{p}": float(np.percentile(x, p)) for p in PERCENTILES},
                      "mean": float(x.mean()), "max": float(x.max()), "min": float(x.min()),
                      "unit": UNITS[m]}

    def badness(r):
        v = r["rmse_pos"]
        return (1 if r["failed"] else 0, v if isinstance(v, float) and math.isfinite(v) else math.inf)
    worst = sorted(rows, key=badness, reverse=True)[:N_WORST]
    keep = ["flight", "variant", "disturbance_seed", "noise_seed", "mass_mismatch", "dist_gain",
            "rmse_pos", "rmse_x", "rmse_y", "rmse_z", "max_err", "failed", "failure_reason"]
    worst = [{**{k: r[k] for k in keep if k in r}, "replay": replay_command(c, r["flight"])}
             for r in worst]
    out = {
        "campaign": c.name, "key": key, "source": c.source, "seed": c.seed,
        "flights_planned": c.flights, "flights_done": n,
        "duration_s": c.base["duration"], "step_s": c.base["step"],
        "metric_window": summarize_window(c),
        "failure_limits": c.failure,
        "failures": len(failed), "failure_rate": len(failed) / n if n else math.nan,
        "failure_rate_ci95": wilson(len(failed), n), "failure_kinds": kinds,
        "completed": len(comp),
        "percentiles_of_completed_flights": pct,
        "worst_flights": worst,
    }
    variants = sorted({r["variant"] for r in rows})
    if len(variants) > 1:
        bv = {}
        for v in variants:
            rv = [r for r in rows if r["variant"] == v]
            x = np.array([r["rmse_pos"] for r in rv if r["completed"]], dtype=float)
            x = x[np.isfinite(x)]
            nf = sum(r["failed"] for r in rv)
            bv[v] = {"flights": len(rv), "failures": nf, "failure_rate": nf / len(rv),
                     "rmse_pos_p50": float(np.median(x)) if len(x) else None,
                     "rmse_pos_p95": float(np.percentile(x, 95)) if len(x) else None}
        out["by_variant"] = bv
    if c.grid is not None:
        out["grid"] = grid_summary(c, rows)
    return out


def grid_summary(c: sp.Campaign, rows: list) -> dict:
    """Per cell: median RMSE and failures; the largest usable level of a step axis."""
    g = c.grid
    out = {"design": g.design, "repeats": g.repeats, "cells": len(g.cells),
           "axes": {a.name: {"levels": list(a.labels), "nominal": a.labels[a.nominal],
                             "unit": a.unit} for a in g.axes},
           "pairs": {}}
    for a, b in g.pairs():
        med, fail = gridmod.cell_table(g, rows, a, b, "rmse_pos")
        out["pairs"][gridmod.group_name(a, b)] = {
            "rmse_pos_median": med.tolist(), "failed_fraction": fail.tolist()}
    step_axes = [a.name for a in g.axes if all(set(lvl) == {"step"} for lvl in a.levels)]
    if step_axes:
        out["largest_usable_step"] = gridmod.largest_usable(g, rows, step_axes[0])
    if g.envelope is not None:
        out["largest_usable"] = gridmod.largest_usable(g, rows, g.envelope)
    return out


def _usable(v, unit) -> str:
    """A largest usable level as the table shows it: the level, 'none' (its first level
    failed) or 'not flown' (a partial run has no flight there)."""
    if v is None:
        return "none"
    return v if v == gridmod.NOT_FLOWN else f"{v}{unit}"


def summary_markdown(s: dict) -> str:
    L = [f"# Campaign {s['campaign']}", "",
         f"{s['flights_done']} of {s['flights_planned']} flights of {s['duration_s']:g} s "
         f"(seed {s['seed']}); metrics over {s['metric_window']}.", "",
         f"Failures: {s['failures']} ({100 * s['failure_rate']:.1f} %, 95 % CI "
         f"{100 * s['failure_rate_ci95'][0]:.1f} - {100 * s['failure_rate_ci95'][1]:.1f} %)"
         + (": " + ", ".join(f"{k} {v}" for k, v in sorted(s["failure_kinds"].items()))
            if s["failure_kinds"] else ""),
         f"(limits: position error {s['failure_limits']['max_position_error']} m, "
         f"tilt {s['failure_limits']['max_tilt']} rad"
         + (f", position RMSE {s['failure_limits']['max_rmse']} m"
            if s['failure_limits'].get('max_rmse') is not None else "")
         + "; an FMU error or a non-finite value always fails).", ""]
    if "run" in s and s["run"].get("flights_per_minute"):
        r = s["run"]
        eng = f" ({r['engine']} engine)" if r.get("engine") else ""
        L += [f"This run: {r['flights_run']} flights on {r['workers']} worker(s){eng} in "
              f"{r['wall_s']:.1f} s ({r['cluster_startup_s']:.1f} s of it starting the cluster): "
              f"{r['flights_per_minute']:.1f} flights/min once started.", ""]
    L += ["| metric | unit | p5 | p25 | p50 | p75 | p95 | p99 | max | mean |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    for m, p in s["percentiles_of_completed_flights"].items():
        L.append(f"| {m} | {p['unit']} | " + " | ".join(f"{p[k]:.4g}" for k in
                 ("p5", "p25", "p50", "p75", "p95", "p99", "max", "mean")) + " |")
    if "grid" in s and "largest_usable_step" in s["grid"]:
        u = s["grid"]["largest_usable_step"]
        unit = f" {u['unit']}" if u["unit"] else ""
        L += ["", f"Largest usable communication step (axis `{u['axis']}`: every flight up to "
              f"that step tracked within the limits): **{_usable(u['nominal'], unit)}** with "
              "the other axes nominal.", "",
              "| with | level | largest usable step |", "|---|---|---|"]
        for o, by in u["by"].items():
            for lvl, v in by.items():
                L.append(f"| {o} | {lvl} | {_usable(v, unit)} |")
    if "grid" in s and "largest_usable" in s["grid"]:
        u = s["grid"]["largest_usable"]
        unit = f" {u['unit']}" if u["unit"] else ""
        L += ["", f"Largest usable level of `{u['axis']}` (every flight of the cells up to that "
              f"level, counted from its first, tracked within the limits): "
              f"**{_usable(u['nominal'], unit)}** with the other axes nominal.", "",
              f"| with | level | largest usable {u['axis']} |", "|---|---|---|"]
        for o, by in u["by"].items():
            for lvl, v in by.items():
                L.append(f"| {o} | {lvl} | {_usable(v, unit)} |")
    if "by_variant" in s:
        L += ["", "| variant | flights | failures | RMSE p50 [m] | RMSE p95 [m] |", "|---|---|---|---|---|"]
        for v, b in s["by_variant"].items():
            f = lambda x: "-" if x is None else f"{x:.4g}"  # noqa: E731
            L.append(f"| {v} | {b['flights']} | {b['failures']} | {f(b['rmse_pos_p50'])} | "
                     f"{f(b['rmse_pos_p95'])} |")
    L += ["", "Worst flights (failed first, then by 3-D position RMSE):", "",
          "| flight | disturbance seed | noise seed | mass mismatch | RMSE 3-D [m] | max error [m] | "
          "failure | replay |", "|---|---|---|---|---|---|---|---|"]
    for w in s["worst_flights"]:
        L.append(f"| {w['flight']} | {w.get('disturbance_seed')} | {w.get('noise_seed')} | "
                 f"{100 * w.get('mass_mismatch', 0):+.1f} % | {w['rmse_pos']:.4g} | "
                 f"{w['max_err']:.4g} | {w['failure_reason'] or '-'} | `{w['replay']}` |")
    return "\n".join(L) + "\n"


def figures(c: sp.Campaign, rows: list, d: Path) -> list:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    made = []
    comp = [r for r in rows if r["completed"]]
    if not comp:
        return made
    fail = np.array([r["failed"] for r in comp])
    title = (f"{c.name}: {len(rows)} flights of {c.base['duration']:g} s, "
             f"{int(sum(r['failed'] for r in rows))} failed")

    fig, axs = plt.subplots(2, 2, figsize=(10, 7))
    for ax, m, lab in zip(axs.flat, ["rmse_x", "rmse_y", "rmse_z", "rmse_pos"],
                          ["x", "y", "z", "3-D position"]):
        x = np.array([r[m] for r in comp], dtype=float) * 1000.0
        x = x[np.isfinite(x)]
        ax.hist(x, bins=min(40, max(5, len(x) // 4)), color="tab:blue", edgecolor="white")
        if len(x):
            ax.axvline(np.median(x), color="k", ls="--", lw=1, label=f"median {np.median(x):.2f} mm")
            ax.axvline(np.percentile(x, 95), color="tab:red", ls=":", lw=1,
                       label=f"p95 {np.percentile(x, 95):.2f} mm")
            ax.legend(fontsize=8)
        ax.set_xlabel(f"RMSE of {lab} [mm]")
        ax.set_ylabel("flights")
        ax.grid(alpha=0.3)
    fig.suptitle(title + f"\nRMSE of the true position against the reference, "
                 f"over {summarize_window(c)}")
    fig.tight_layout()
    p = d / "rmse_hist.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    made.append(p.name)

    mm = np.array([r["mass_mismatch"] for r in comp]) * 100.0
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    for m, lab, col in (("rmse_x", "x", "tab:blue"), ("rmse_y", "y", "tab:orange"),
                        ("rmse_z", "z", "tab:green"), ("rmse_pos", "3-D", "k")):
        y = np.array([r[m] for r in comp], dtype=float) * 1000.0
        axs[0].scatter(mm[~fail], y[~fail], s=10, color=col, label=f"RMSE {lab}", alpha=0.7)
        if fail.any():
            axs[0].scatter(mm[fail], y[fail], s=30, color=col, marker="x")
    axs[0].set_xlabel("plant mass mismatch against the controller's nominal mass [%]")
    axs[0].set_ylabel("RMSE [mm]")
    axs[0].legend(fontsize=8)
    axs[0].grid(alpha=0.3)
    y = np.array([r["max_err"] for r in comp], dtype=float) * 1000.0
    axs[1].scatter(mm[~fail], y[~fail], s=10, color="tab:purple", label="completed, not failed")
    if fail.any():
        axs[1].scatter(mm[fail], y[fail], s=30, color="tab:red", marker="x", label="failed")
    lim = c.failure["max_position_error"]
    if lim is not None:
        top = np.nanmax(y) if np.isfinite(y).any() else 0.0
        if lim * 1000 <= 1.5 * top:
            axs[1].axhline(lim * 1000, color="tab:red", ls=":", lw=1, label="failure limit")
        else:   # far above the data: say it rather than squash the points
            axs[1].text(0.02, 0.97, f"failure limit {lim * 1000:g} mm (off scale)",
                        transform=axs[1].transAxes, va="top", fontsize=8, color="tab:red")
    axs[1].set_xlabel("plant mass mismatch against the controller's nominal mass [%]")
    axs[1].set_ylabel("max 3-D position error [mm]")
    axs[1].legend(fontsize=8)
    axs[1].grid(alpha=0.3)
    fig.suptitle(title + " (x: failed flights)")
    fig.tight_layout()
    p = d / "rmse_vs_mass.png"
    fig.savefig(p, dpi=110)
    plt.close(fig)
    made.append(p.name)
    if c.grid is not None:
        made += grid_figures(c, rows, d, plt)
    return made


def grid_figures(c: sp.Campaign, rows: list, d: Path, plt) -> list:
    """envelope_rmse.png and envelope_failure.png: a heat map per pair of grid axes (the other
    axes at their nominal levels)."""
    import copy as _copy
    from matplotlib.colors import LogNorm
    g = c.grid
    pairs = g.pairs()
    if not pairs:
        return []
    made = []
    ncol = min(len(pairs), 4)
    nrow = -(-len(pairs) // ncol)
    limits = ", ".join(f"{k} {v:g}" for k, v in c.failure.items() if v is not None)
    tables = [gridmod.cell_table(g, rows, a, b, "rmse_pos") for a, b in pairs]
    # the colour scale spans the cells that did not fail throughout (failed ones are grey)
    ok_vals = np.concatenate([(m * 1000.0)[(f < 1) & np.isfinite(m) & (m > 0)] for m, f in tables])
    for kind in ("rmse", "failure"):
        fig, axs = plt.subplots(nrow, ncol, figsize=(4.8 * ncol, 4.1 * nrow), squeeze=False,
                                layout="constrained")
        for ax in axs.flat[len(pairs):]:
            ax.set_visible(False)
        if kind == "rmse":
            cmap = _copy.copy(plt.get_cmap("viridis"))
            cmap.set_bad("0.78")
            norm = (LogNorm(vmin=ok_vals.min(), vmax=max(ok_vals.max(), ok_vals.min() * 1.01))
                    if ok_vals.size else None)
        else:
            cmap = _copy.copy(plt.get_cmap("Reds"))
            cmap.set_bad("white")
        im = None
        for ax, (a, b), (med, fail) in zip(axs.flat, pairs, tables):
            A, B = g.axis(a), g.axis(b)
            if kind == "rmse":
                shown = np.where(fail < 1, med * 1000.0, np.nan)
                im = ax.imshow(shown, origin="lower", aspect="auto", cmap=cmap, norm=norm)
            else:
                im = ax.imshow(fail, origin="lower", aspect="auto", cmap=cmap, vmin=0, vmax=1)
            for i in range(med.shape[0]):
                for j in range(med.shape[1]):
                    f = fail[i, j]
                    if not np.isfinite(f):
                        txt, color = "", "k"
                    elif kind == "rmse":
                        if f >= 1:
                            txt, color = "×", "k"
                        else:
                            v = med[i, j] * 1000.0
                            txt = f"{v:.3g}" if np.isfinite(v) else "-"
                            if f > 0:
                                txt += f"\n{100 * f:.0f}% ×"
                            color = "w"
                    else:
                        txt = f"{100 * f:.0f}%"
                        color = "k" if f < 0.5 else "w"
                    ax.text(j, i, txt, ha="center", va="center", fontsize=7, color=color)
            ax.set_xticks(range(len(B.labels)), B.labels, fontsize=7, rotation=30)
            ax.set_yticks(range(len(A.labels)), A.labels, fontsize=7)
            ax.set_xlabel(f"{b}" + (f" [{B.unit}]" if B.unit else ""), fontsize=8)
            ax.set_ylabel(f"{a}" + (f" [{A.unit}]" if A.unit else ""), fontsize=8)
            nominal = ", ".join(f"{o.name} {o.labels[o.nominal]}" for o in g.axes
                                if o.name not in (a, b))
            ax.set_title(f"others: {nominal}" if nominal and g.design != "full" else "",
                         fontsize=7)
        if im is not None:
            cb = fig.colorbar(im, ax=axs.ravel().tolist(), shrink=0.6)
            cb.set_label("median 3-D position RMSE [mm]\n(grey ×: every flight of the cell failed)"
                         if kind == "rmse" else "flights of the cell that failed [fraction]",
                         fontsize=8)
        what = ("median 3-D position RMSE [mm] per cell" if kind == "rmse"
                else "failed flights per cell")
        # wrapped to the figure's width (a single heat map is narrow)
        fig.suptitle(textwrap.fill(
            f"{c.name}: {what}; {len(rows)} flights of {c.base['duration']:g} s, "
            f"{g.repeats} per cell, metrics over {summarize_window(c)}; "
            f"failure: {limits}, or an FMU error / non-finite value", width=70 * ncol),
            fontsize=9)
        p = d / f"envelope_{kind}.png"
        fig.savefig(p, dpi=100)
        plt.close(fig)
        made.append(p.name)
    return made


def summarize_window(c):
    """The campaign's metric window, as flight_row takes it (quadsim.metrics.settle_time)."""
    return f"t >= {c.base['start_time'] + settle_time(c.base, c.settle_time):g} s"


def assemble(c: sp.Campaign, d: Path, rows_by_chunk: dict, key: str, wall=None, ran=0,
             workers=None, errors=None, figures_too=True, timing=None) -> dict:
    import pyarrow.parquet as pq
    from .engine import OUTPUT_COLUMNS, TIMING_COLUMNS, _to_arrow
    rows = [r for i in sorted(rows_by_chunk) for r in rows_by_chunk[i]]
    rows.sort(key=lambda r: r["flight"])
    s = {"campaign": c.name, "flights_planned": c.flights, "flights_done": len(rows)}
    if rows:
        cols = [k for k in rows[0] if k not in TIMING_COLUMNS]
        table = [{k: r[k] for k in cols} for r in rows]
        pq.write_table(_to_arrow(table), d / "flights.parquet")
        write_csv(d / "flights.csv", table, cols)
        write_csv(d / "timing.csv", [{"flight": r["flight"], "wall_s": r["_wall_s"],
                                      "worker": r["_worker"], "instances_reused": r["_reused"]}
                                     for r in rows], ["flight", "wall_s", "worker", "instances_reused"])
        s = summarize(c, table, key)
        assert set(OUTPUT_COLUMNS) <= set(cols)
    if wall is not None and ran:
        t = timing or {}
        fly = t.get("flying_s")
        s["run"] = {"flights_run": ran, "wall_s": wall, "workers": workers,
                    "engine": t.get("engine"),
                    "cluster_startup_s": t.get("startup_s"), "flying_s": fly,
                    "flights_per_minute": 60.0 * ran / fly if fly else None,
                    "flights_per_minute_incl_startup": 60.0 * ran / wall if wall > 0 else None}
    if errors:
        s["errors"] = {str(k): v for k, v in sorted(errors.items())}
    s["missing_chunks"] = [i for i in range(c.n_chunks) if i not in rows_by_chunk]
    if rows and figures_too:
        s["figures"] = figures(c, table, d)
    with open(d / "summary.json", "w") as f:
        json.dump(_jsonable(s), f, indent=1)
        f.write("\n")
    if rows:
        (d / "summary.md").write_text(summary_markdown(s))
    return s


def _jsonable(x):
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x
