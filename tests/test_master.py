"""The fmpy master itself (python/quadsim): scenario validation, failing runs, the CSV of the
contract (docs/scenario-format.md), output thinning, external references, figures."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

from quadsim import ScenarioError, load_scenario, run_scenario  # noqa: E402
from quadsim.fmu import fmu_info  # noqa: E402

SCENARIOS = ROOT / "scenarios"
PLANT = ROOT / "dist" / "QuadrotorPlant.fmu"
CONTROLLER = ROOT / "dist" / "QuadrotorController.fmu"
PY = sys.executable


@pytest.fixture(scope="module", autouse=True)
def fmus():
    for f in (PLANT, CONTROLLER):
        if not f.is_file():
            pytest.fail(f"{f.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first",
                        pytrace=False)


def hover(**over):
    s = json.loads((SCENARIOS / "short_hover.json").read_text())
    s.update(over)
    return s


# ---- validation ---------------------------------------------------------------------------
def test_every_shipped_scenario_loads():
    files = sorted(SCENARIOS.glob("*.json"))
    assert len(files) >= 11
    for f in files:
        s = load_scenario(f)
        assert s["name"] == f.stem


def test_defaults():
    s = load_scenario({"name": "d"})
    assert (s["duration"], s["start_time"], s["step"], s["algorithm"], s["output_interval"]) == \
        (120.0, 0.0, 0.001, "gauss-seidel", 0.001)
    assert s["reference"] == {"kind": "paper_helix"}
    assert s["plant"] == {"parameters": {}} and s["controller"] == {"parameters": {}}


@pytest.mark.parametrize("scenario, message", [
    ({"durration": 5.0}, 'unknown key "durration" in the scenario'),
    ({"plant": {"parameter": {}}}, 'unknown key "parameter" in "plant" (did you mean parameters?)'),
    ({"controller": {"parameters": {"lamda_x": 5.0}}}, 'has no variable "lamda_x" (did you mean lambda_x'),
    ({"plant": {"parameters": {"mass_kg": 1.0}}}, 'QuadrotorPlant plant has no variable "mass_kg" (did you mean mass?)'),
    ({"plant": {"parameters": {"disturbances": 1}}}, "disturbances is a Boolean: give true or false, got 1"),
    ({"plant": {"parameters": {"mass": "heavy"}}}, 'plant.parameters: mass is a Real, got "heavy"'),
    ({"plant": {"parameters": {"x": 1.0}}}, "plant.x has causality output; only parameters and inputs take start values"),
    ({"plant": {"parameters": {"omega1": 700.0}}}, "an input the master drives every step"),
    ({"controller": {"parameters": {"control_law": "lqr"}}}, 'control_law has no item "lqr" (items: backstepping = 1, pid = 2)'),
    ({"controller": {"parameters": {"reference": 2}}}, "chosen by the scenario's \"reference\" key"),
    ({"controller": {"preset": "tabel2"}}, 'controller.preset "tabel2": no file'),
    ({"algorithm": "newton"}, 'unknown algorithm "newton": expected "gauss-seidel" or "jacobi"'),
    ({"step": 0.0}, '"step" must be > 0'),
    ({"duration": 1.0005}, "not a whole number of steps"),
    ({"reference": {"kind": "spiral"}}, 'unknown reference kind "spiral"'),
    ({"reference": {"kind": "figure_eight"}}, 'figure_eight" needs "center"'),
    ({"reference": {"kind": "figure_eight", "center": [0, 2, 1], "radius": 2}}, 'unknown key "radius" in "reference"'),
    ({"reference": {"kind": "table", "points": [[0, 0, 2, 1, 0], [0, 1, 2, 1, 0]]}}, "must have strictly increasing t"),
    ({"reference": {"kind": "table", "points": [[0, 0, 2, 1]]}}, "must be [t, x, y, z, psi]"),
])
def test_scenario_errors(scenario, message):
    with pytest.raises(ScenarioError) as e:
        load_scenario({"name": "bad", **scenario})
    assert message in str(e.value)


def test_enumeration_by_name_or_value():
    for v in ("pid", 2):
        s = load_scenario({"name": "e", "controller": {"parameters": {"control_law": v}}})
        assert s["controller"]["parameters"]["control_law"] == v


def test_run_refuses_a_bad_scenario():
    with pytest.raises(ScenarioError, match="unknown key"):
        run_scenario({"name": "bad", "stepsize": 0.001}, progress=False)


def test_cli_reports_a_user_mistake_without_a_traceback(tmp_path):
    bad = tmp_path / "typo.json"
    bad.write_text(json.dumps({"name": "typo", "controller": {"parameters": {"lamda_x": 5}}}))
    p = subprocess.run([PY, str(ROOT / "scripts" / "fly.py"), "--out", str(tmp_path), str(bad)],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "lamda_x" in p.stderr and "Traceback" not in p.stderr
    bad.write_text("{not json")
    p = subprocess.run([PY, str(ROOT / "scripts" / "fly.py"), "--out", str(tmp_path), str(bad)],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "invalid JSON" in p.stderr and "Traceback" not in p.stderr


# ---- failing runs -------------------------------------------------------------------------
DIVERGING = {"name": "diverging", "duration": 2.0,
             # a roll disturbance of ~7e4 rad/s2, far beyond the rotors' authority, in the air
             "plant": {"parameters": {"dist_gain_phi": 1e5, "ground_contact": False, "z0": 1.0}},
             "controller": {"parameters": {"hover_x": 0.0, "hover_y": 2.0, "hover_z": 1.0}},
             "reference": {"kind": "hover"}}


def test_a_run_that_fails_midway_keeps_its_rows_and_reports(tmp_path):
    res = run_scenario(DIVERGING, out_dir=tmp_path, progress=False, figures=False)
    assert not res.ok
    n = len(res.data)
    assert 10 < n < 2001
    assert np.isfinite(res.data).all()
    assert "plant (QuadrotorPlant): fmi2DoStep(currentCommunicationPoint=" in res.error
    # the roll disturbance tumbles it: the plant discards the step where |theta| reaches pi/2
    assert "fmi2Discard" in res.error and "state theta = " in res.error
    assert "max_pitch" in res.error
    assert res.summary["steps_done"] == n - 1
    t_fail = res.summary["error"]["time"]
    assert res.column("time")[-1] == pytest.approx(t_fail, abs=1e-12)
    # a run that ended early is written beside the good runs' folders, never over one
    assert res.out_dir == tmp_path / "diverging.failed" and not (tmp_path / "diverging").exists()
    summary = json.loads((res.out_dir / "summary.json").read_text())
    assert summary["ok"] is False
    assert summary["error"]["call"].startswith("fmi2DoStep")
    assert any("max_pitch" in line for line in summary["error"]["log"]["plant"])
    lines = (res.out_dir / "trajectory.csv").read_text().splitlines()
    assert len(lines) == n + 1


def test_an_initialization_failure_reports_the_fmu_message(tmp_path):
    res = run_scenario(hover(name="bad_eps", controller={"parameters": {"eps_z": 0.0}}),
                       out_dir=tmp_path, progress=False)
    assert not res.ok and len(res.data) == 0
    assert "fmi2ExitInitializationMode" in res.error and "eps_z" in res.error
    assert res.out_dir == tmp_path / "bad_eps.failed"
    lines = (res.out_dir / "trajectory.csv").read_text().splitlines()
    assert lines == [",".join(res.columns)]


# ---- the CSV of the contract ----------------------------------------------------------------
@pytest.fixture(scope="module")
def hover_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("out")
    return run_scenario(SCENARIOS / "short_hover.json", out_dir=out, progress=False), out


def test_csv_header_and_numbers(hover_run):
    res, out = hover_run
    assert res.ok, res.error
    pinfo, cinfo = fmu_info(PLANT), fmu_info(CONTROLLER)
    header = (["time"] + [f"plant.{v.name}" for v in pinfo.model_description.modelVariables
                          if v.causality == "output"]
              + [f"controller.{v.name}" for v in cinfo.model_description.modelVariables
                 if v.causality == "output"])
    text = (out / "short_hover" / "trajectory.csv").read_text()
    lines = text.split("\n")
    assert lines[-1] == "" and "\r" not in text
    assert lines[0].split(",") == header == res.columns
    body = lines[1:-1]
    assert len(body) == len(res.data) == 3001
    parsed = np.array([[float(x) for x in line.split(",")] for line in body])
    assert np.array_equal(parsed, res.data)  # %.17g round-trips every double exactly
    sample = body[1234].split(",")
    for x, v in zip(sample, res.data[1234]):
        assert x == "%.17g" % v
    # time = start_time + k * step, never accumulated
    assert np.array_equal(parsed[:, 0], 0.0 + np.arange(3001) * 0.001)
    # Booleans as 0/1
    for name in ("plant.on_ground", "controller.rotor_saturated"):
        col = [line.split(",")[header.index(name)] for line in body]
        assert set(col) <= {"0", "1"}, (name, set(col))


def test_figures_written(hover_run):
    res, out = hover_run
    figs = res.summary["figures"]
    assert len(figs) == 9
    for f in figs:
        data = (out / "short_hover" / f).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, f
    summary = json.loads((out / "short_hover" / "summary.json").read_text())
    assert summary["ok"] is True and summary["figures"] == figs


def test_output_interval_thins_the_rows(hover_run):
    full = hover_run[0]
    thin = run_scenario(hover(output_interval=0.01), progress=False)
    assert thin.ok
    assert len(thin.data) == 301
    assert np.array_equal(thin.column("time"), np.arange(301) * 10 * 0.001)
    assert np.array_equal(thin.data, full.data[::10])  # the same flight, every tenth row


def test_output_interval_rounds_to_whole_steps():
    res = run_scenario(hover(duration=0.1, output_interval=0.0015), progress=False)
    assert len(res.data) == 51  # 1.5 steps round (half away from zero) to 2


def test_jacobi_runs_and_differs_from_gauss_seidel(hover_run):
    jac = run_scenario(hover(algorithm="jacobi"), progress=False)
    assert jac.ok
    assert np.array_equal(jac.data[0], hover_run[0].data[0])  # same initialization
    assert not np.array_equal(jac.data, hover_run[0].data)
    assert abs(jac.column("plant.z")[-1] - hover_run[0].column("plant.z")[-1]) < 0.01


# ---- external references ----------------------------------------------------------------------
def test_table_reference_reaches_the_controller():
    pts = [[0, 0.0, 2.0, 1.0, 0.0], [1.0, 0.5, 2.0, 1.5, 0.1], [2.0, 0.5, 2.5, 1.5, 0.1]]
    res = run_scenario(hover(name="table", duration=3.0, reference={"kind": "table", "points": pts}),
                       progress=False)
    assert res.ok, res.error
    t = res.column("time")
    p = np.array(pts)
    for j, a in enumerate("xyz"):
        # Gauss-Seidel: the reference is set at t_k+1 and the output describes t_k+1
        np.testing.assert_allclose(res.column(f"controller.ref_{a}"), np.interp(t, p[:, 0], p[:, j + 1]),
                                   atol=1e-12)


def test_figure_eight_reference():
    ref = {"kind": "figure_eight", "center": [0.0, 2.0, 1.0], "a": 1.0, "b": 0.5, "period": 20.0,
           "climb": 0.01}
    res = run_scenario(hover(name="f8", duration=2.0, reference=ref), progress=False)
    assert res.ok, res.error
    t = res.column("time")
    w = 2 * np.pi / 20.0
    np.testing.assert_allclose(res.column("controller.ref_x"), np.sin(w * t), atol=1e-12)
    np.testing.assert_allclose(res.column("controller.ref_y"), 2.0 + 0.5 * np.sin(2 * w * t), atol=1e-12)
    np.testing.assert_allclose(res.column("controller.ref_z"), 1.0 + 0.01 * t, atol=1e-12)


# ---- one session, many flights ----------------------------------------------------------------
def test_a_session_flies_many_scenarios_as_fresh_runs(hover_run):
    """One Session, five flights: fmi2Reset between them, a fresh instance after an fmi2Error
    (not after an fmi2Discard); a flight on reset instances is the fresh run, bit for bit, and
    a subset of recorded columns holds the same numbers."""
    from fmu_helpers import bits
    from quadsim.master import Session
    fresh, _ = hover_run
    with Session({"plant": PLANT, "controller": CONTROLLER}) as s:
        a = s.fly(SCENARIOS / "short_hover.json")
        b = s.fly(DIVERGING)                                               # fmi2Discard
        c = s.fly(hover(name="bad_eps", controller={"parameters": {"eps_z": 0.0}}))  # fmi2Error
        d = s.fly(hover(name="part"), outputs=["plant.z", "controller.ref_z"])
        e = s.fly(SCENARIOS / "short_hover.json")
        with pytest.raises(ScenarioError, match="cannot record 'plant.nope'"):
            s.fly(hover(), outputs=["plant.nope"])
    assert a.ok and not a.reused
    assert not b.ok and b.reused and "fmi2Discard" in b.summary["error"]["status"]
    assert not c.ok and c.reused and c.summary["error"]["status"] == "fmi2Error"
    assert d.ok and not d.reused           # the controller was made anew after its fmi2Error
    assert e.ok and e.reused
    for r in (a, e):
        assert r.columns == fresh.columns
        assert np.array_equal(bits(r.data), bits(fresh.data))
        assert r.summary["rmse"] == fresh.summary["rmse"]
    assert d.columns == ["time", "plant.z", "controller.ref_z"]
    for col in d.columns:
        assert np.array_equal(bits(d.column(col)), bits(fresh.column(col)))
    assert "rmse" not in d.summary and d.summary["rows"] == len(fresh.data)
