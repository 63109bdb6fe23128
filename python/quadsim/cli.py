"""Command line: fly scenarios, write out/<name>/, print the summary table."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import scenario as sc
from .fmu import FMULoadError, preflight
from .master import engine_for, initialization_errors, run_scenario
from .metrics import verdict_line
from .scenario import ScenarioError

DEFAULT_SCENARIO = sc.SCENARIOS / "paper_mission.json"


def _f(x, fmt="{:.4f}"):
    return "-" if x is None else fmt.format(x)


def _verdict_cell(s) -> str:
    v = s.get("verdict")
    if v is None:
        return "-"
    if v["status"] == "tracked":
        return "tracked"
    return "FAILED (" + ", ".join(r["kind"] for r in v["reasons"]) + ")"


def exit_code(results) -> int:
    """docs/scenario-format.md "Exit codes": 1 a flight ended early, 3 a flight failed its
    limits, 0 every flight tracked (2, bad input, is decided before any flight)."""
    if any(not r.ok for r in results):
        return 1
    if any(r.summary.get("verdict", {}).get("status") != "tracked" for r in results):
        return 3
    return 0


def summary_table(results) -> str:
    head = ("| scenario | verdict | warnings | RMSE x / y / z [m] | max err x / y / z [m] | z overshoot [m] | "
            "max abs roll / pitch [rad] | DO RMSE x / y / z [m/s2] | sat. [s] | wall [s] |")
    lines = [head, "|" + "---|" * 10]
    for r in results:
        s = r.summary
        rm, mx, do = s.get("rmse", {}), s.get("max_error", {}), s.get("rmse_disturbance_estimate", {})
        lines.append(
            f"| {s['name']} | {_verdict_cell(s)} | {sum(s.get('warnings', {}).values())} | "
            f"{' / '.join(_f(rm.get(a)) for a in 'xyz')} | {' / '.join(_f(mx.get(a)) for a in 'xyz')} | "
            f"{_f(s.get('takeoff_overshoot_z'))} | {_f(s.get('max_abs_roll'), '{:.3f}')} / "
            f"{_f(s.get('max_abs_pitch'), '{:.3f}')} | {' / '.join(_f(do.get(a)) for a in 'xyz')} | "
            f"{_f(s.get('saturation_time_s'), '{:.3f}')} | "
            f"{_f(s.get('run_wall_s', s.get('wall_time_s')), '{:.1f}')} |")
    return "\n".join(lines)


def parser(prog="quadsim-fly"):
    p = argparse.ArgumentParser(prog=prog, description=__doc__)
    p.add_argument("scenarios", nargs="*", type=Path,
                   help=f"scenario JSON files (default: {DEFAULT_SCENARIO.relative_to(sc.ROOT)})")
    p.add_argument("--out", type=Path, default=Path("out"),
                   help="output folder (default: out/ of the working folder); relative input "
                        "files are looked up in the working folder, then in the repository")
    p.add_argument("--plant", type=Path, default=None,
                   help="plant FMU (default: the scenario's fmi_version pair: "
                        "dist/QuadrotorPlant.fmu, or dist/fmi3/QuadrotorPlant.fmu for 3.0)")
    p.add_argument("--controller", type=Path, default=None,
                   help="controller FMU (default: as --plant, dist/[fmi3/]QuadrotorController.fmu)")
    p.add_argument("--fmu", action="append", default=[], metavar="NAME=FILE",
                   help="the FMU of the system's component NAME (repeatable: --fmu "
                        "wind=my/Wind.fmu); --plant FILE is --fmu plant=FILE (default: the "
                        "system's \"fmu\", else dist/[fmi3/]<model>.fmu)")
    p.add_argument("--fmi-version", choices=sc.FMI_VERSIONS, default=None,
                   help="fly the FMI 2.0 or 3.0 FMUs (overrides the scenarios' \"fmi_version\"; "
                        "--plant / --controller / --fmu win over both)")
    p.add_argument("--no-figures", action="store_true", help="write no PNG figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--engine", choices=("native", "fmpy"), default=None,
                   help="the loop: native (the Rust master's, quadsim_native; the default when "
                        "it is installed and flies the FMUs' FMI version) or fmpy "
                        "(quadsim.master); same results")
    return p


START = [time.perf_counter()]   # the command's start (module import: Python is up by then)


def main(argv=None, prog="quadsim-fly") -> int:
    args = parser(prog).parse_args(argv)
    paths = args.scenarios or [DEFAULT_SCENARIO]
    if args.out.exists() and not args.out.is_dir():
        print(f"error: --out {args.out} is a file, not a folder", file=sys.stderr)
        return 2
    from .native import NativeUnavailable
    given = {}
    for item in args.fmu:
        name, eq, file = item.partition("=")
        if not eq or not name or not file:
            print(f"error: --fmu {item}: write NAME=FILE (a component's name, then its FMU file)",
                  file=sys.stderr)
            return 2
        if name in given:
            print(f"error: --fmu {name}= given twice", file=sys.stderr)
            return 2
        given[name] = Path(file)
    for name, f in (("plant", args.plant), ("controller", args.controller)):
        if f is not None:
            if name in given:
                print(f"error: --{name} and --fmu {name}= both given; keep one", file=sys.stderr)
                return 2
            given[name] = f
    notes = []

    def note(m):
        if m not in notes:   # (once, not once per scenario)
            notes.append(m)
            print(m, file=sys.stderr)

    # validate all first: a typo in the third file should not wait for two flights
    flights = []   # (scenario, {component: FMU file}, engine)
    named = {}     # flight name -> the file that gave it
    try:
        for p in paths:
            s = sc.load_scenario(p, check=False)
            if s["name"] in named:
                raise ScenarioError(
                    f"{named[s['name']]} and {p} both name their flight {s['name']!r}: their "
                    f"results would go to the same folder ({args.out / s['name']}); give one of "
                    "them another \"name\"")
            named[s["name"]] = p
            if args.fmi_version is not None:
                s["fmi_version"] = args.fmi_version
            system = sc.system_of(s)
            try:
                files = sc.fmu_files(s, given, system)
            except ScenarioError as e:
                raise ScenarioError(f"{sc.find_file(p)}: {e}") from None
            for f in files.values():
                preflight(f)   # a broken FMU is bad input: one message, nothing flown
            try:
                sc.resolve_system(s, files, system=system)   # names, types, ranges
            except ScenarioError as e:   # (named as load_scenario names a file)
                raise ScenarioError(f"{sc.find_file(p)}: {e}") from None
            engine = engine_for(args.engine, system, files, note=note)
            flights.append((s, files, engine))
        # what the FMUs refuse at initialization (a start value out of range) is bad input too
        groups = {}
        for p, (s, files, _) in zip(paths, flights):
            key = (str(sc.system_of(s).path), tuple(sorted((n, str(f)) for n, f in files.items())))
            groups.setdefault(key, (sc.system_of(s), files, []))[2].append((p, s))
        for system, files, group in groups.values():
            why = initialization_errors([s for _, s in group], fmus=files, system=system)
            for (p, _), w in zip(group, why):
                if w is not None:
                    raise ScenarioError(f"{sc.find_file(p)}: the FMUs refuse it "
                                        "at initialization: " + w.replace("\n", "\n  "))
    except (ScenarioError, NativeUnavailable, FMULoadError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    results = []
    for s, files, engine in flights:
        t0 = time.perf_counter()
        r = run_scenario(s, out_dir=args.out, progress=not args.no_progress, fmus=files,
                         figures=not args.no_figures, engine=engine)
        r.summary["run_wall_s"] = time.perf_counter() - t0   # flight and results, all of it
        results.append(r)
        where = r.out_dir if r.out_dir else ""
        w = r.summary["warnings"]
        print(f"{s['name']}: {'ok' if r.ok else 'ended early'} ({r.summary['rows']} rows; "
              f"{r.summary['run_wall_s']:.1f} s in all: flight {r.summary['wall_time_s']:.1f} s, "
              f"results {r.summary.get('results_write_s', 0.0):.1f} s) -> {where}",
              file=sys.stderr)
        print(f"  verdict: {verdict_line(r.summary['verdict'])}", file=sys.stderr)
        print(f"  FMU warnings: {sum(w.values())} ("
              + ", ".join(f"{n} {c}" for n, c in w.items()) + ")", file=sys.stderr)
        if not r.ok:
            print(f"  error: {r.error}", file=sys.stderr)
    print(summary_table(results))
    print(f"{len(results)} flight(s) in {time.perf_counter() - START[0]:.1f} s, all of this "
          "command", file=sys.stderr)
    return exit_code(results)
