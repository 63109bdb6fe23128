"""The two closed-loop masters agree: the native Rust master (``target/release/quadsim``, crate
``master/``) and the fmpy master (``python/quadsim/``) fly the same short scenarios and write the
same ``trajectory.csv`` header and numbers to 1e-9 (docs/scenario-format.md is their contract).

Scenarios: a few seconds of the paper mission in Gauss-Seidel and in Jacobi, an external
figure-eight reference in both algorithms, an external table reference (held before its first
and after its last point), and a coarser output interval with a non-zero start time; their verdicts (tracked or failed, the
checked values, the FMUs' warning counts) agree too. ``test_summaries_agree``: both write one
summary.json layout, the same keys and numbers (1e-12 relative), over shortened paper, Jacobi,
PID, no-DO and wind missions, a flight across a disturbance jump, one that ends early and one
that fails its limits. The Rust master is
built here (``cargo build --release -p master``) when its binary is missing; the FMUs must be in
``dist/`` (``scripts/build_fmus.sh``): the test fails rather than skips without them.
"""

from __future__ import annotations

import copy
import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DIST = ROOT / "dist"
PLANT_FMU = DIST / "QuadrotorPlant.fmu"
CONTROLLER_FMU = DIST / "QuadrotorController.fmu"
QUADSIM_BIN = ROOT / "target" / "release" / "quadsim"
TOL = 1e-9

PAPER = {
    "name": "agree_paper",
    "description": "the paper's mission, shortened",
    "duration": 3.0,
    "step": 0.001,
    "algorithm": "gauss-seidel",
    "output_interval": 0.001,
    "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": True}},
    "controller": {"preset": "default", "parameters": {"use_disturbance_observer": True}},
    "reference": {"kind": "paper_helix"},
}
FIGURE_EIGHT = {
    "kind": "figure_eight", "center": [0.0, 2.0, 1.5], "a": 3.0, "b": 1.0, "period": 40.0,
    "climb": 0.05, "psi": 0.1,
}


def _variant(name, **changes):
    s = copy.deepcopy(PAPER)
    s["name"] = name
    s.update(changes)
    return s


SCENARIOS = {
    "paper_gs": _variant("agree_paper_gs"),
    "paper_jacobi": _variant("agree_paper_jacobi", algorithm="jacobi"),
    "figure8_gs": _variant("agree_figure8_gs", reference=FIGURE_EIGHT),
    "figure8_jacobi": _variant("agree_figure8_jacobi", algorithm="jacobi", reference=FIGURE_EIGHT),
    "table_jacobi": _variant("agree_table_jacobi", algorithm="jacobi", reference={
        "kind": "table",
        "points": [[0.5, 0.0, 2.0, 0.8, 0.0], [1.5, 0.3, 2.2, 1.2, 0.05],
                   [2.2, 0.1, 1.9, 1.0, -0.05]]}),
    "paper_jacobi_ns_clock": _variant("agree_paper_jacobi_ns", algorithm="jacobi",
                                      clock="nanoseconds", start_time=0.25),
    "paper_every10_start1": _variant("agree_paper_every10", output_interval=0.01, start_time=1.0,
                                     duration=2.0),
    # limits it fails (exit 3 in both; the verdicts must still agree)
    "paper_tight_limits": _variant("agree_paper_tight", limits={
        "after": 1.0, "max_position_error": 0.05, "max_rmse": 0.01,
        "max_saturation_fraction": None}),
}


@pytest.fixture(scope="session")
def fmus():
    for p in (PLANT_FMU, CONTROLLER_FMU):
        if not p.is_file():
            pytest.fail(f"{p.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first "
                        "(both masters run the packed FMUs)", pytrace=False)
    return PLANT_FMU, CONTROLLER_FMU



@pytest.fixture(scope="session")
def fmpy_master():
    """The fmpy master package python/quadsim."""
    try:
        import quadsim
    except ImportError as e:
        pytest.fail(f"the fmpy master python/quadsim cannot be imported: {e}", pytrace=False)
    return quadsim


def _read_csv(path: Path):
    with open(path) as f:
        header = f.readline().rstrip("\n").split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def _run_rust(binary, scenario, tmp: Path):
    sc_path = tmp / f"{scenario['name']}.json"
    sc_path.write_text(json.dumps(scenario))
    out = tmp / "rust"
    r = subprocess.run([str(binary), "--quiet", "--plant", str(PLANT_FMU), "--controller",
                        str(CONTROLLER_FMU), "--out", str(out), str(sc_path)],
                       cwd=ROOT, capture_output=True, text=True)
    folder = out / scenario["name"]
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["status"] == "ok", summary
    # docs/scenario-format.md "Exit codes": 0 tracked, 3 a completed flight that failed its limits
    want = 0 if summary["verdict"]["status"] == "tracked" else 3
    assert r.returncode == want, f"quadsim exited with {r.returncode}:\n{r.stderr}"
    return (*_read_csv(folder / "trajectory.csv"), folder / "trajectory.csv", summary)


def _run_fmpy(quadsim, scenario, tmp: Path):
    out = tmp / "fmpy"
    res = quadsim.run_scenario(copy.deepcopy(scenario), out_dir=out, progress=False,
                               fmus={"plant": PLANT_FMU, "controller": CONTROLLER_FMU},
                               figures=False)
    assert res.ok, res.error
    path = out / scenario["name"] / "trajectory.csv"
    return (*_read_csv(path), path, res.summary)


def assert_same_verdict(rust, fmpy):
    """The verdicts of docs/scenario-format.md "limits and the verdict" agree: status, the
    reasons' kinds, the window, every check's value (1e-9 relative), limit and outcome, and the
    FMUs' warning counts."""
    vr, vf = rust["verdict"], fmpy["verdict"]
    assert vr["status"] == vf["status"], (vr, vf)
    assert [x["kind"] for x in vr["reasons"]] == [x["kind"] for x in vf["reasons"]], (vr, vf)
    assert vr["window_rows"] == vf["window_rows"]
    assert vr["window_start"] == pytest.approx(vf["window_start"], abs=1e-12)
    assert set(vr["checks"]) == set(vf["checks"])
    for k, c in vr["checks"].items():
        assert (c["ok"], c["limit"]) == (vf["checks"][k]["ok"], vf["checks"][k]["limit"]), k
        assert c["value"] == pytest.approx(vf["checks"][k]["value"], rel=1e-9, abs=1e-12), k
    assert rust["limits"] == fmpy["limits"]
    assert rust["warnings"] == fmpy["warnings"]


@pytest.mark.parametrize("key", list(SCENARIOS))
def test_masters_agree(key, fmus, rust_master, fmpy_master, tmp_path):
    scenario = SCENARIOS[key]
    h_rust, d_rust, csv_rust, sum_rust = _run_rust(rust_master, scenario, tmp_path)
    h_fmpy, d_fmpy, csv_fmpy, sum_fmpy = _run_fmpy(fmpy_master, scenario, tmp_path)
    assert_same_verdict(sum_rust, sum_fmpy)

    assert h_rust == h_fmpy, (
        "headers differ: first difference at column "
        + str(next((i, a, b) for i, (a, b) in enumerate(zip(h_rust + [None] * len(h_fmpy),
                                                             h_fmpy + [None] * len(h_rust)))
                   if a != b)))
    n = round(scenario["duration"] / scenario["step"])
    every = max(1, round(scenario["output_interval"] / scenario["step"]))
    assert d_rust.shape == d_fmpy.shape == (n // every + 1, len(h_rust)), (d_rust.shape,
                                                                           d_fmpy.shape)
    t_expected = scenario.get("start_time", 0.0) + np.arange(0, n + 1, every) * scenario["step"]
    np.testing.assert_allclose(d_rust[:, 0], t_expected, rtol=0, atol=1e-12)
    assert np.isfinite(d_rust).all()

    diff = np.abs(d_rust - d_fmpy)
    bad = np.argwhere(diff > TOL)
    if len(bad):
        i, j = bad[0]
        pytest.fail(f"{key}: {len(bad)} value(s) differ by more than {TOL}; first at "
                    f"t = {d_rust[i, 0]!r} s, column {h_rust[j]}: rust {d_rust[i, j]!r}, "
                    f"fmpy {d_fmpy[i, j]!r} (max difference {diff.max():.3g} in "
                    f"{h_rust[int(np.argmax(diff.max(axis=0)))]})", pytrace=False)
    # the vehicle flew: off the ground and moving (a check that the runs are not both trivial)
    z = d_rust[:, h_rust.index("plant.z")]
    assert z.max() > 0.05, f"{key}: the vehicle never lifted off (max z = {z.max()})"


def test_csv_text_identical(fmus, rust_master, fmpy_master, tmp_path):
    """Both write %.17g: on the same doubles the files are the same text (a stricter check than
    1e-9, kept separate so a last-digit difference shows as this test alone)."""
    scenario = _variant("agree_text", duration=1.0)
    *_, csv_rust, _ = _run_rust(rust_master, scenario, tmp_path)
    *_, csv_fmpy, _ = _run_fmpy(fmpy_master, scenario, tmp_path)
    a = csv_rust.read_text().splitlines()
    b = csv_fmpy.read_text().splitlines()
    assert len(a) == len(b)
    for k, (la, lb) in enumerate(zip(a, b)):
        if la != lb:
            fa, fb = la.split(","), lb.split(",")
            j = next(j for j, (x, y) in enumerate(zip(fa, fb)) if x != y)
            pytest.fail(f"line {k + 1} differs first in column {a[0].split(',')[j]}: "
                        f"rust {fa[j]!r}, fmpy {fb[j]!r}", pytrace=False)


# ---- summary.json: one layout, written by both masters (docs/scenario-format.md) -------------
# the keys only the Rust master writes (its own facts, timings and files: docs/scenario-format.md
# "summary.json"); each component's FMU file is also under the component's name
RUST_ONLY_KEYS = {"status", "failure", "start_time", "output_every", "steps", "columns",
                  "reference", "load_time_s", "write_time_s", "system", "fmus", "master",
                  "plant", "controller", "wind"}
# measured times: differ from run to run
TIMING_KEYS = {"wall_time_s", "results_write_s"}
# texts of a failed run that each master words its own way (the structured fields beside them
# are compared): the error's message and log lines, the call's arguments, the reasons' messages
FAILED_RUN_TEXTS = {"/error/message", "/error/log", "/error/call", "/verdict/reasons/0/message",
                    "/verdict/reasons/0/call"}
SUMMARY_REL = 1e-12
# the fmi crate does not pass an FMI 2.0 message's category on: the Rust master's first_warnings
# are the messages' texts, the fmpy master's ``[fmi2Warning] <category>: <text>`` lines
WARNING_PREFIX = re.compile(r"^\[fmi[23]Warning\] [^:]*: ")


def _from_file(name, new_name, **changes):
    """scenarios/<name>.json with ``changes`` (its system file made absolute: the copy flies
    from a temporary folder)."""
    s = json.loads((ROOT / "scenarios" / name).read_text())
    s["name"] = new_name
    if "system" in s:
        s["system"] = str((ROOT / s["system"]).resolve())
    s.update(changes)
    return s


SUMMARY_SCENARIOS = {
    "paper_15s": _from_file("paper_mission.json", "sum_paper", duration=15.0),
    # over the disturbance jump at 50 s: the DO window's exclusion [50, 52) s
    "paper_jump": _from_file("paper_mission.json", "sum_paper_jump", start_time=38.0,
                             duration=16.0),
    "jacobi_12s": _from_file("paper_mission_jacobi.json", "sum_jacobi", duration=12.0),
    "pid_12s": _from_file("pid.json", "sum_pid", duration=12.0),
    "no_do_12s": _from_file("no_disturbance_observer.json", "sum_no_do", duration=12.0),
    "wind_12s": _from_file("wind_moderate.json", "sum_wind", duration=12.0),
    # ends early (the plant discards a step: exit 1) as tests/test_first_hour.py's DIVERGING
    "diverging": {"name": "sum_diverging", "duration": 2.0,
                  "plant": {"parameters": {"dist_gain_phi": 1e5, "ground_contact": False,
                                           "z0": 1.0}},
                  "controller": {"parameters": {"hover_x": 0.0, "hover_y": 2.0,
                                                "hover_z": 1.0}},
                  "reference": {"kind": "hover"}},
    # flown from its own file: the system named relative to it
    "wind_calm_file": ROOT / "scenarios" / "wind_calm.json",
    # completes and fails its limits (exit 3)
    "tight_limits": _variant("sum_tight", duration=4.0, limits={
        "after": 1.0, "max_position_error": 0.05, "max_rmse": 0.01,
        "max_saturation_fraction": 0.001}),
}


def _summary_of(out: Path, name: str) -> dict:
    folder = out / name
    if not folder.is_dir():
        folder = out / f"{name}.failed"
    return json.loads((folder / "summary.json").read_text())


def _compare(rust, fmpy, path, diffs, skip):
    if path in skip:
        return
    if isinstance(fmpy, dict) and isinstance(rust, dict):
        if set(rust) != set(fmpy):
            diffs.append(f"{path or '/'}: keys only rust {sorted(set(rust) - set(fmpy))}, "
                         f"only fmpy {sorted(set(fmpy) - set(rust))}")
        for k in sorted(set(rust) & set(fmpy)):
            _compare(rust[k], fmpy[k], f"{path}/{k}", diffs, skip)
    elif isinstance(fmpy, list) and isinstance(rust, list):
        if len(rust) != len(fmpy):
            diffs.append(f"{path}: {len(rust)} items (rust), {len(fmpy)} (fmpy)")
        for i, (a, b) in enumerate(zip(rust, fmpy)):
            _compare(a, b, f"{path}/{i}", diffs, skip)
    elif (isinstance(fmpy, (int, float)) and not isinstance(fmpy, bool)
          and isinstance(rust, (int, float)) and not isinstance(rust, bool)):
        if rust != pytest.approx(fmpy, rel=SUMMARY_REL, abs=0):
            diffs.append(f"{path}: rust {rust!r}, fmpy {fmpy!r}")
    elif type(rust) is not type(fmpy) or rust != fmpy:
        diffs.append(f"{path}: rust {rust!r}, fmpy {fmpy!r}")


@pytest.mark.parametrize("key", list(SUMMARY_SCENARIOS))
def test_summaries_agree(key, fmus, rust_master, fmpy_master, tmp_path):
    """Both masters write one summary.json layout (python/quadsim/master.py ``flight_summary``
    is the reference): the same keys, every number to 1e-12 relative (both compute them from the
    same doubles), strings and booleans exactly; apart from TIMING_KEYS, the Rust master's own
    RUST_ONLY_KEYS, and (a failed run) FAILED_RUN_TEXTS."""
    scenario = SUMMARY_SCENARIOS[key]
    if isinstance(scenario, Path):
        sc_path, scenario = scenario, json.loads(scenario.read_text())
        flown = sc_path
    else:
        sc_path = tmp_path / f"{scenario['name']}.json"
        sc_path.write_text(json.dumps(scenario))
        flown = copy.deepcopy(scenario)
    r = subprocess.run([str(rust_master), "--quiet", "--out", str(tmp_path / "rust"),
                        str(sc_path)], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode in (0, 1, 3), r.stderr
    rust = _summary_of(tmp_path / "rust", scenario["name"])
    fmpy_master.run_scenario(flown, out_dir=tmp_path / "fmpy", progress=False,
                             figures=False, engine="fmpy")
    fmpy = _summary_of(tmp_path / "fmpy", scenario["name"])
    want = 1 if not fmpy["ok"] else (0 if fmpy["verdict"]["status"] == "tracked" else 3)
    assert r.returncode == want, (r.returncode, want, r.stderr)
    if key == "diverging":
        assert not fmpy["ok"] and fmpy["error"]["status"].endswith("Discard")
    if key == "tight_limits":
        assert fmpy["ok"] and fmpy["verdict"]["status"] == "failed"

    assert RUST_ONLY_KEYS.isdisjoint(fmpy), sorted(RUST_ONLY_KEYS & set(fmpy))
    assert {"rmse", "rmse_disturbance_estimate", "control_effort", "verdict"} <= set(fmpy) \
        or not fmpy["ok"], sorted(fmpy)
    fmpy["first_warnings"] = [WARNING_PREFIX.sub("", w) for w in fmpy["first_warnings"]]
    skip = set(FAILED_RUN_TEXTS) if not fmpy["ok"] else set()
    diffs: list = []
    _compare({k: v for k, v in rust.items() if k not in RUST_ONLY_KEYS | TIMING_KEYS},
             {k: v for k, v in fmpy.items() if k not in TIMING_KEYS}, "", diffs, skip)
    assert not diffs, f"{key}: summary.json differs:\n  " + "\n  ".join(diffs)
