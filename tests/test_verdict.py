"""Flights judge themselves (docs/scenario-format.md "limits and the verdict", "Exit codes"): the
scenario's limits, the verdict in both masters' summary.json, the FMUs' warning count, and the
exit codes of `scripts/fly.py` (the fmpy master) and `quadsim` (the native Rust master).

Flights: the paper mission (tracked, exit 0), the paper mission with noisy sensors and the
controller's `paper` preset (fixed eps 1e-5: its filters pass the noise, z drifts metres off;
failed on its limits, exit 3), a roll disturbance the rotors cannot hold (the plant discards the
step: failed, divergence, exit 1), and limits tightened until the paper mission fails them.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

from quadsim import ScenarioError, load_scenario  # noqa: E402

PY = sys.executable
FLY = ROOT / "scripts" / "fly.py"
DIST = ROOT / "dist"
PLANT_FMU = DIST / "QuadrotorPlant.fmu"
CONTROLLER_FMU = DIST / "QuadrotorController.fmu"
QUADSIM_BIN = ROOT / "target" / "release" / "quadsim"

PAPER = json.loads((ROOT / "scenarios" / "paper_mission.json").read_text())


def _variant(name, duration, plant=None, controller=None, **top):
    s = copy.deepcopy(PAPER)
    s["name"] = name
    s["duration"] = duration
    s["plant"]["parameters"].update(plant or {})
    s["controller"].update(controller or {})
    s.update(top)
    return s


GOOD = _variant("verdict_good", 20.0)
NOISY = _variant("verdict_noisy_paper_preset", 30.0,
                 plant={"noise_std_pos": 0.01, "noise_std_att": 0.005},
                 controller={"preset": "paper"})
DIVERGING = {"name": "verdict_diverging", "duration": 2.0,
             # a roll disturbance of ~7e4 rad/s2, far beyond the rotors' authority, in the air
             "plant": {"parameters": {"dist_gain_phi": 1e5, "ground_contact": False, "z0": 1.0}},
             "controller": {"parameters": {"hover_x": 0.0, "hover_y": 2.0, "hover_z": 1.0}},
             "reference": {"kind": "hover"}}
TIGHT = _variant("verdict_tight_limits", 20.0,
                 limits={"max_position_error": 1e-4, "max_rmse": 1e-5, "after": 5.0})



def _files(tmp: Path, *scenarios):
    paths = []
    tmp.mkdir(parents=True, exist_ok=True)
    for s in scenarios:
        p = tmp / f"{s['name']}.json"
        p.write_text(json.dumps(s))
        paths.append(str(p))
    return paths


def _fly_fmpy(tmp: Path, *scenarios):
    out = tmp / "fmpy"
    p = subprocess.run([PY, str(FLY), "--no-figures", "--no-progress", "--out", str(out),
                        *_files(tmp, *scenarios)], cwd=ROOT, capture_output=True, text=True)
    sums = _summaries(out, scenarios)
    return p, sums


def _fly_rust(binary, tmp: Path, *scenarios):
    out = tmp / "rust"
    p = subprocess.run([str(binary), "--plant", str(PLANT_FMU), "--controller",
                        str(CONTROLLER_FMU), "--out", str(out), *_files(tmp, *scenarios)],
                       cwd=ROOT, capture_output=True, text=True)
    sums = _summaries(out, scenarios)
    return p, sums


def _summaries(out: Path, scenarios):
    """The summary.json of each flight written: OUT/<name>/, or OUT/<name>.failed/ for a run
    that ended early."""
    found = []
    for s in scenarios:
        for d in (out / s["name"], out / f"{s['name']}.failed"):
            if (d / "summary.json").is_file():
                found.append(json.loads((d / "summary.json").read_text()))
                break
    return found


def _kinds(summary):
    return [r["kind"] for r in summary["verdict"]["reasons"]]


def _same_verdict(a, b):
    va, vb = a["verdict"], b["verdict"]
    assert va["status"] == vb["status"]
    assert _kinds(a) == _kinds(b)
    assert va["window_rows"] == vb["window_rows"]
    assert va["window_start"] == pytest.approx(vb["window_start"], abs=1e-12)
    assert set(va["checks"]) == set(vb["checks"])
    for k, c in va["checks"].items():
        assert c["ok"] == vb["checks"][k]["ok"], k
        assert c["limit"] == vb["checks"][k]["limit"], k
        assert c["value"] == pytest.approx(vb["checks"][k]["value"], rel=1e-9, abs=1e-12), k
    assert a["warnings"] == b["warnings"]
    assert a["limits"] == b["limits"]


# ---- the format ---------------------------------------------------------------------------
def test_limits_defaults_and_overrides():
    s = load_scenario({"duration": 1.0}, check=False)
    assert s["limits"] == {"after": 2.0, "max_position_error": 1.0, "max_rmse": 0.5,
                           "max_saturation_fraction": 0.2}
    s = load_scenario({"duration": 1.0, "limits": {"max_rmse": None, "after": 0}},
                      check=False)
    assert s["limits"]["max_rmse"] is None and s["limits"]["after"] == 0.0
    assert s["limits"]["max_position_error"] == 1.0


@pytest.mark.parametrize("limits, words", [
    ({"max_rmse_m": 1.0}, "max_rmse_m"),
    ({"max_rmse": -1.0}, "max_rmse"),
    ({"max_saturation_fraction": 1.5}, "max_saturation_fraction"),
    ({"after": -1}, "after"),
    ({"max_position_error": "1"}, "max_position_error"),
    ([1.0], "limits"),
])
def test_bad_limits_are_refused_by_both_masters(limits, words, rust_master, tmp_path):
    s = {"name": "bad_limits", "duration": 1.0, "limits": limits}
    with pytest.raises(ScenarioError, match=words):
        load_scenario(s, check=False)
    p, _ = _fly_fmpy(tmp_path, s)
    assert p.returncode == 2 and words in p.stderr and "Traceback" not in p.stderr
    p, _ = _fly_rust(rust_master, tmp_path, s)
    assert p.returncode == 2 and words in p.stderr, p.stderr


# ---- verdicts and exit codes of both masters ----------------------------------------------
def test_good_flight_is_tracked_exit_0(rust_master, tmp_path):
    pf, (sf,) = _fly_fmpy(tmp_path, GOOD)
    pr, (sr,) = _fly_rust(rust_master, tmp_path, GOOD)
    assert pf.returncode == 0, pf.stderr
    assert pr.returncode == 0, pr.stderr
    for s in (sf, sr):
        v = s["verdict"]
        assert v["status"] == "tracked" and v["reasons"] == [], v
        assert set(v["checks"]) == {"max_position_error", "max_rmse", "max_saturation_fraction"}
        assert all(c["ok"] for c in v["checks"].values())
        assert v["window_start"] == 2.0 and v["window_rows"] == 18001
        assert s["warnings"] == {"plant": 0, "controller": 0}
    _same_verdict(sf, sr)
    assert "verdict: tracked" in pf.stderr and "| tracked | 0 |" in pf.stdout
    assert "verdict: tracked" in pr.stdout and "FMU warnings: 0" in pr.stdout


def test_noisy_paper_preset_flight_fails_its_limits_exit_3(rust_master, tmp_path):
    pf, (sf,) = _fly_fmpy(tmp_path, NOISY)
    pr, (sr,) = _fly_rust(rust_master, tmp_path, NOISY)
    assert pf.returncode == 3, pf.stderr
    assert pr.returncode == 3, pr.stdout + pr.stderr
    for s in (sf, sr):
        v = s["verdict"]
        assert s.get("steps", s.get("steps_done")) == 30000           # completed
        assert v["status"] == "failed"
        reasons = {r["kind"]: r for r in v["reasons"]}
        assert {"max_position_error", "max_rmse"} <= set(reasons), v
        r = reasons["max_rmse"]
        assert r["value"] > 1.0 and r["limit"] == 0.5
        assert f"> {r['limit']:g} m" in r["message"]
        assert reasons["max_position_error"]["value"] > 2.0
    _same_verdict(sf, sr)
    assert "verdict: FAILED" in pf.stderr and "max_rmse" in pf.stderr
    assert "FAILED (max_position_error, max_rmse" in pf.stdout
    assert "verdict: FAILED" in pr.stdout and "max_rmse: position RMSE" in pr.stdout


def test_diverging_flight_fails_with_divergence_exit_1(rust_master, tmp_path):
    pf, (sf,) = _fly_fmpy(tmp_path, DIVERGING)
    pr, (sr,) = _fly_rust(rust_master, tmp_path, DIVERGING)
    assert pf.returncode == 1, pf.stderr
    assert pr.returncode == 1, pr.stderr
    for s in (sf, sr):
        v = s["verdict"]
        assert v["status"] == "failed" and v["checks"] == {}
        (r,) = v["reasons"]
        assert r["kind"] == "divergence" and r["fmu"] == "plant"
        assert r["status"] == "fmi2Discard" and r["call"].startswith("fmi2DoStep")
        assert 0.0 < r["time"] < 2.0
    assert sf["verdict"]["reasons"][0]["time"] == pytest.approx(
        sr["verdict"]["reasons"][0]["time"], abs=1e-12)
    assert "divergence" in pf.stderr and "divergence" in pr.stdout


def test_tightened_limits_fail_the_paper_mission(rust_master, tmp_path):
    pf, (sf,) = _fly_fmpy(tmp_path, TIGHT)
    pr, (sr,) = _fly_rust(rust_master, tmp_path, TIGHT)
    assert pf.returncode == pr.returncode == 3
    for s in (sf, sr):
        assert _kinds(s) == ["max_position_error", "max_rmse"]
        assert s["verdict"]["window_start"] == 5.0
        assert s["limits"]["after"] == 5.0 and s["limits"]["max_saturation_fraction"] == 0.2
    _same_verdict(sf, sr)


def test_several_scenarios_exit_with_the_worst(rust_master, tmp_path):
    short_good = _variant("verdict_short_good", 5.0)
    short_tight = _variant("verdict_short_tight", 5.0, limits={"max_rmse": 1e-6})
    for order in ((short_good, short_tight), (short_tight, DIVERGING, short_good)):
        want = 1 if DIVERGING in order else 3
        pf, sf = _fly_fmpy(tmp_path, *order)
        pr, sr = _fly_rust(rust_master, tmp_path, *order)
        assert pf.returncode == want, pf.stderr
        assert pr.returncode == want, pr.stderr
        assert len(sf) == len(sr) == len(order)       # every flight flown
        for a, b in zip(sf, sr):
            _same_verdict(a, b)
    # a bad file anywhere: 2, nothing flown
    bad = dict(short_good, name="verdict_bad", limits={"typo": 1})
    pf, sf = _fly_fmpy(tmp_path / "b", short_good, bad)
    pr, sr = _fly_rust(rust_master, tmp_path / "b", short_good, bad)
    assert pf.returncode == pr.returncode == 2
    assert sf == sr == []


@pytest.mark.parametrize("path", sorted((ROOT / "scenarios").glob("*.json")), ids=lambda p: p.stem)
def test_every_shipped_scenario_is_tracked(path, rust_master, tmp_path):
    """The scenarios of scenarios/ fly `tracked` with their limits (the Rust master: fast; the
    masters agree on the verdict in test_masters_agree.py)."""
    p = subprocess.run([str(rust_master), "--quiet", "--out", str(tmp_path), str(path)],
                       cwd=ROOT, capture_output=True, text=True)
    s = load_scenario(path, check=False)
    (tmp_path / s["name"] / "trajectory.csv").unlink(missing_ok=True)   # (200 MB)
    assert p.returncode == 0, p.stderr
    v = json.loads((tmp_path / s["name"] / "summary.json").read_text())["verdict"]
    assert v["status"] == "tracked", v
