#!/usr/bin/env python3
"""Export both FMUs in the layout of the FMI Cross-Check repository (docs/cross-check.md).

    cross_check.py [--out out/cross-check] [--dist dist] [--duration 5] [--interval 0.01]

writes, for every platform whose binaries the FMU holds (linux64, win64):

    <out>/fmus/2.0/cs/<platform>/<tool>/<version>/<model>/
        <model>.fmu         dist/<model>.fmu, byte for byte
        <model>_in.csv      every input of the FMU (names from its modelDescription.xml)
        <model>_ref.csv     reference results: fmpy's simulate_fmu of the FMU with that input
        <model>_ref.opt     StartTime, StopTime, StepSize, RelTol
        ReadMe.txt          what the FMU is, where the input comes from, how the results were made
        LICENSE.txt         the licence (the workspace Cargo.toml's)

<tool> is the FMUs' generationTool (its first word, "fmi-cs"), <version> the workspace
Cargo.toml's version. The inputs are recorded from our own closed loop (quadsim, Jacobi, the
paper mission's first `duration` seconds): the controller gets the plant's measurements and
rates, the plant the controller's rotor speeds; inputs that the loop does not drive keep the
FMU's start value. The reference results are then produced by simulating each FMU alone with
fmpy.simulate_fmu on that input file (as fmpy.cross_check re-simulates it), so an importer that
reads `_in.csv` the same way reproduces them. The output is checked with
fmpy.cross_check.validate_vendor_repo; any problem is an error (exit 1).
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tomllib
import zipfile
from pathlib import Path

import numpy as np

from .fmu import FMULoadError, missing_fmu, preflight
from .scenario import ROOT
from .system import default as default_system
FMI_VERSION, FMI_TYPE = "2.0", "cs"
PLATFORMS = {"linux64": ".so", "win64": ".dll"}   # binaries/<platform>/<id><ext>
# the rules ask for "at most 10 of the important variables" in _ref.csv; these are outputs
# (checked against the modelDescription)
REF_OUTPUTS = {
    "QuadrotorPlant": ["x", "y", "z", "phi", "theta", "psi"],
    "QuadrotorController": ["omega1", "omega2", "omega3", "omega4", "ref_x", "ref_y", "ref_z"],
}
START, STEP, REL_TOL = 0.0, 0.001, 1e-4
MAX_CSV = 1_000_000   # bytes: the rules' (and the validator's) limit for a CSV


class ExportError(Exception):
    pass


def tool_version() -> tuple[str, str]:
    """(tool name, version): the FMUs' generationTool's first word, the workspace version."""
    data = tomllib.loads((ROOT / "Cargo.toml").read_text())
    version = data["workspace"]["package"]["version"]
    from fmpy import read_model_description
    tools = {read_model_description(str(ROOT / "dist" / f"{m}.fmu")).generationTool.split()[0]
             for m in REF_OUTPUTS}
    if len(tools) != 1:
        raise ExportError(f"the FMUs name different generation tools: {sorted(tools)}")
    return tools.pop(), version


def platforms(fmu: Path, model_identifier: str) -> list[str]:
    with zipfile.ZipFile(fmu) as zf:
        names = set(zf.namelist())
    return [p for p, ext in PLATFORMS.items() if f"binaries/{p}/{model_identifier}{ext}" in names]


def record_closed_loop(dist: Path, duration: float, interval: float):
    """Fly the paper mission's first `duration` s in quadsim (Jacobi, h = 1 ms) and return
    {'plant'|'controller': (names, time, values)}: each FMU's wired inputs as the loop gave them,
    sampled every `interval` s."""
    from .master import Session
    every = int(round(interval / STEP))
    scenario = {"name": "cross_check_inputs", "duration": duration, "step": STEP,
                "algorithm": "jacobi", "output_interval": interval,
                "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": True}},
                "controller": {"preset": "default"}, "reference": {"kind": "paper_helix"}}
    system = default_system()   # systems/quadrotor.json
    links = {(a, b): system.links(a, b) for a, b in (("plant", "controller"), ("controller", "plant"))}
    outputs = ([f"plant.{n}" for n in dict.fromkeys(a for a, _ in links["plant", "controller"])]
               + [f"controller.{n}" for n in dict.fromkeys(a for a, _ in links["controller", "plant"])])
    with Session({c.name: dist / f"{c.model}.fmu" for c in system.components}) as s:
        res = s.fly(scenario, outputs=outputs)
    if not res.ok:
        raise ExportError(f"the closed loop that records the inputs failed: {res.error}")
    t = res.data[:, 0]
    if every > 1 and len(t) > 1 and abs((t[1] - t[0]) - interval) > 1e-9:
        raise ExportError("the closed loop did not sample at the requested interval")
    # input <- output along the system's connections
    to_ctrl = {b: res.column(f"plant.{a}") for a, b in links["plant", "controller"]}
    to_plant = {b: res.column(f"controller.{a}") for a, b in links["controller", "plant"]}
    return {"QuadrotorController": (t, to_ctrl), "QuadrotorPlant": (t, to_plant)}


def write_csv(path: Path, names: list[str], columns: list[np.ndarray]):
    """Cross-check CSV: quoted names in line 1, unquoted C floats, comma-separated."""
    with open(path, "w", newline="\n") as f:
        f.write(",".join(f'"{n}"' for n in names) + "\n")
        np.savetxt(f, np.column_stack(columns), fmt="%.17g", delimiter=",")
    if path.stat().st_size > MAX_CSV:
        raise ExportError(f"{path.name} is {path.stat().st_size} bytes, over the rules' 1 MB: "
                          "use a shorter --duration or a longer --interval")


def input_table(md, recorded) -> tuple[list[str], list[np.ndarray]]:
    """Every input of the FMU, in modelDescription order: the recorded ones, the rest at their
    start values."""
    t, values = recorded
    names, cols = ["time"], [t]
    for v in md.modelVariables:
        if v.causality != "input":
            continue
        if v.type != "Real":
            raise ExportError(f"{md.modelName}.{v.name}: only Real inputs are written")
        names.append(v.name)
        cols.append(values[v.name] if v.name in values else np.full(len(t), float(v.start)))
    return names, cols


def simulate(fmu: Path, input_csv: Path, stop: float, outputs: list[str], interval: float):
    """fmpy's simulate_fmu with the input file, called exactly as fmpy.cross_check re-simulates
    an FMU (step size and stop time of the _ref.opt, no output interval: fmpy then communicates
    every step, 1 ms); the rows are then thinned to one every `interval` s for the 1 MB limit."""
    from fmpy import simulate_fmu
    from fmpy.util import read_csv
    res = simulate_fmu(str(fmu), validate=False, step_size=STEP, stop_time=stop,
                       input=read_csv(str(input_csv)), output=outputs)
    every = int(round(interval / STEP))
    keep = np.zeros(len(res), dtype=bool)
    keep[::every] = True
    keep[-1] = True
    return res[keep]


README = """{model} ({tool} {version}), FMI 2.0 co-simulation, {platform}

{description}

Exported by the quadrotor FMU project's scripts/cross_check.py (docs/cross-check.md there).

Files
  {model}.fmu       the FMU (binaries: {binaries})
  {model}_in.csv    every input of the FMU: {recorded} recorded every {interval} s from the
                    project's closed loop (plant and controller FMUs, Jacobi, h = 1 ms, the
                    paper's mission: take-off from (0, 2, 0) onto a helix, disturbances on);
                    {others}; linear interpolation between rows
  {model}_ref.csv   reference results: the FMU simulated alone with fmpy {fmpy} simulate_fmu
                    (start values of the modelDescription, inputs from {model}_in.csv,
                    communication step {step} s; every {interval} s a row)
  {model}_ref.opt   the options of that run

The run is deterministic (the plant's random disturbances and sensor noise are seeded). The
FMU needs no licence and no files besides itself. {platform_note}
"""

LICENSE = """{model}: licensed under {license} (SPDX), as the project's Cargo.toml declares:
the MIT licence or the Apache License, Version 2.0, at your option.
"""


def export(out: Path, dist: Path = ROOT / "dist", duration: float = 5.0, interval: float = 0.01,
           check: bool = True) -> list[Path]:
    """Write the export under `out` (see the module doc); returns the model folders."""
    import fmpy
    from fmpy import read_model_description
    for model in REF_OUTPUTS:
        if not (dist / f"{model}.fmu").is_file():
            raise FMULoadError(missing_fmu(dist / f"{model}.fmu"))
        preflight(dist / f"{model}.fmu")   # FMULoadError: nothing is exported
    tool, version = tool_version()
    license_ = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["package"]["license"]
    recorded = record_closed_loop(dist, duration, interval)
    folders = []
    for model, ref_names in REF_OUTPUTS.items():
        fmu = dist / f"{model}.fmu"
        if not fmu.is_file():
            raise ExportError(f"{fmu} is missing: run scripts/build_fmus.sh first")
        md = read_model_description(str(fmu), validate=True)
        outputs = {v.name for v in md.modelVariables if v.causality == "output"}
        if not set(ref_names) <= outputs:
            raise ExportError(f"{model}: {sorted(set(ref_names) - outputs)} are not outputs")
        plats = platforms(fmu, md.coSimulation.modelIdentifier)
        if not plats:
            raise ExportError(f"{fmu} holds no linux64 or win64 binary")
        in_names, in_cols = input_table(md, recorded[model])
        for platform in plats:
            d = out / "fmus" / FMI_VERSION / FMI_TYPE / platform / tool / version / model
            if d.exists():
                shutil.rmtree(d)
            d.mkdir(parents=True)
            shutil.copyfile(fmu, d / f"{model}.fmu")
            write_csv(d / f"{model}_in.csv", in_names, in_cols)
            (d / f"{model}_ref.opt").write_text(
                f"StartTime, {START!r}\nStopTime, {float(duration)!r}\nStepSize, {STEP!r}\n"
                f"RelTol, {REL_TOL!r}\n")
            if platform == "linux64" or "linux64" not in plats:
                if sys.platform != "linux" and platform == "linux64":
                    raise ExportError("the reference results are simulated on linux64: run this on Linux")
                res = simulate(d / f"{model}.fmu", d / f"{model}_in.csv", duration, ref_names, interval)
                ref = (["time"] + ref_names, [res["time"]] + [res[n] for n in ref_names])
            write_csv(d / f"{model}_ref.csv", *ref)
            recorded_names = [n for n in in_names[1:] if n in recorded[model][1]]
            others = [n for n in in_names[1:] if n not in recorded[model][1]]
            (d / "ReadMe.txt").write_text(README.format(
                model=model, tool=tool, version=version, platform=platform,
                description=md.description, binaries=", ".join(plats),
                recorded=" ".join(recorded_names), interval=interval,
                others=(f"{' '.join(others)} at their start values" if others
                        else "no other inputs"),
                fmpy=fmpy.__version__, step=STEP,
                platform_note=("" if platform == "linux64" else
                               "The reference results are those of the linux64 binary: the two "
                               "binaries compute the same bits (docs/platforms.md).")))
            (d / "LICENSE.txt").write_text(LICENSE.format(model=model, license=license_))
            folders.append(d)
    if check:
        problems = validate(out)
        if problems:
            raise ExportError("fmpy.cross_check.validate_vendor_repo: " + "; ".join(problems))
    return folders


def validate(out: Path) -> list[str]:
    from fmpy.cross_check.validate_vendor_repo import validate_repo
    fmu_count, _, problems = validate_repo(str(out))
    if fmu_count == 0:
        problems = problems + [f"no FMU found under {out}/fmus"]
    return problems


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path("out") / "cross-check",
                    help="output folder (default: out/cross-check of the working folder)")
    ap.add_argument("--dist", type=Path, default=ROOT / "dist",
                    help="folder with QuadrotorPlant.fmu and QuadrotorController.fmu "
                         "(default: the repository's dist/)")
    ap.add_argument("--duration", type=float, default=5.0, help="StopTime, s (default 5)")
    ap.add_argument("--interval", type=float, default=0.01,
                    help="row spacing of the CSVs, s (default 0.01; a CSV must stay under 1 MB)")
    args = ap.parse_args(argv)
    if not (args.duration > 0 and args.interval >= STEP):
        print(f"cross_check: error: need --duration > 0 and --interval >= {STEP}", file=sys.stderr)
        return 2
    try:
        folders = export(args.out, args.dist, args.duration, args.interval)
    except FMULoadError as e:
        print(f"cross_check: error: {e}", file=sys.stderr)
        return 2
    except ExportError as e:
        print(f"cross_check: error: {e}", file=sys.stderr)
        return 1
    for d in folders:
        print(f"[cross_check] {d.relative_to(args.out)}: "
              + " ".join(sorted(p.name for p in d.iterdir())))
    print(f"[cross_check] {len(folders)} FMU folders under {args.out}; "
          "fmpy.cross_check.validate_vendor_repo: no problem")
    return 0


if __name__ == "__main__":
    sys.exit(main())
