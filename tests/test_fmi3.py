"""The FMI 3.0 FMUs (dist/fmi3/<id>.fmu, packed by scripts/build_fmus.sh from the same library as
the FMI 2.0 ones) under the fmpy master: fmpy's validation finds no problem, their model
descriptions are the FMI 2.0 ones plus the independent variable ``time``, and every flight on
the FMI 3.0 pair (or a 2.0 plant with a 3.0 controller) gives the FMI 2.0 pair's columns bit for
bit, failures included (the error and the FMU log as for FMI 2.0, in FMI 3.0's names). The
scenario key ``fmi_version`` and ``quadsim-fly --fmi-version`` pick the pair; a bad value is
refused before anything flies.

Like every FMU test, these fail (they do not skip) when the FMUs were not built."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from quadsim import ScenarioError, load_scenario, native, run_scenario
from quadsim import scenario as sc
from quadsim.master import Session

ROOT = Path(__file__).resolve().parent.parent
PY = sys.executable
FMI2 = tuple(sc.fmu_files({}).values())                      # (plant, controller)
FMI3 = tuple(sc.fmu_files({"fmi_version": "3.0"}).values())
IDS = ("QuadrotorPlant", "QuadrotorController")


def pair(files) -> dict:
    """The fmus= of (plant file, controller file)."""
    return dict(zip(("plant", "controller"), files))
# the FMI 2.0 type of a variable and the FMI 3.0 type of the same variable
TYPES_3 = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean",
           "Enumeration": "Enumeration"}


@pytest.fixture(scope="module", autouse=True)
def fmus():
    for f in FMI2 + FMI3:
        if not f.is_file():
            pytest.fail(f"{f.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first "
                        "(it packs dist/<id>.fmu and dist/fmi3/<id>.fmu)", pytrace=False)


@pytest.fixture(scope="module")
def sessions():
    """An fmpy Session on the FMI 2.0 pair and one on the FMI 3.0 pair."""
    with Session(pair(FMI2)) as s2, Session(pair(FMI3)) as s3:
        yield s2, s3


def _scenario(file=None, **changes):
    s = load_scenario(sc.SCENARIOS / file, check=False) if file else {}
    s.update(changes)
    return load_scenario(s, check=False)


def assert_same_flight(a, b, versions=("2.0", "3.0")):
    """Two Results of the same flight on FMUs of two FMI versions: the same columns, the same
    numbers bit for bit, the same summary (but the wall time) and the same error and FMU log
    lines, but for the FMI version in the names of calls and statuses."""
    assert a.columns == b.columns
    assert a.data.dtype == b.data.dtype == np.float64
    assert a.data.shape == b.data.shape, (a.data.shape, b.data.shape)
    if a.data.tobytes() != b.data.tobytes():
        i, j = np.argwhere(~((a.data == b.data) | (np.isnan(a.data) & np.isnan(b.data))))[0]
        pytest.fail(f"data differ first at row {i}, column {a.columns[j]}: FMI {versions[0]} "
                    f"{a.data[i, j]!r}, FMI {versions[1]} {b.data[i, j]!r}", pytrace=False)

    def fmi2_names(x):   # the FMI 3.0 flight's texts as the FMI 2.0 flight writes them
        if isinstance(x, dict):
            return {k: fmi2_names(v) for k, v in x.items()}
        if isinstance(x, list):
            return [fmi2_names(v) for v in x]
        return x.replace("fmi3", "fmi2") if isinstance(x, str) else x

    sa = {k: v for k, v in a.summary.items() if k != "wall_time_s"}
    sb = {k: v for k, v in b.summary.items() if k != "wall_time_s"}
    assert a.ok == b.ok
    assert fmi2_names(b.error) == fmi2_names(a.error)
    assert fmi2_names(b.log) == fmi2_names(a.log)
    assert fmi2_names(sb) == fmi2_names(sa)


# ---- (a), (d): the FMUs themselves ----------------------------------------------------------
@pytest.mark.parametrize("fmu", FMI3, ids=IDS)
def test_validate_fmu_reports_no_problems(fmu):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(fmu))
    assert problems == [], "fmpy.validation.validate_fmu found problems:\n" + "\n".join(problems)


def _effective(var, attr):
    """A variable's attribute, or (unit, min, max) its declared type's when it has none."""
    x = getattr(var, attr)
    if x is None and attr in ("unit", "min", "max") and var.declaredType is not None:
        x = getattr(var.declaredType, attr, None)
    return x


@pytest.mark.parametrize("i", range(2), ids=IDS)
def test_model_description_is_the_fmi2_one_plus_time(i):
    """The same variables (names, value references, causality, variability, start, range) as
    FMI 2.0, in the same order, Real as Float64 and Integer as Int32, plus the independent
    variable ``time`` whose value reference is the number of model variables."""
    from fmpy import read_model_description
    md2 = read_model_description(str(FMI2[i]), validate=True)
    md3 = read_model_description(str(FMI3[i]), validate=True)
    assert (md2.fmiVersion, md3.fmiVersion) == ("2.0", "3.0")
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier == IDS[i]
    v3 = {v.name: v for v in md3.modelVariables}
    assert [v.name for v in md3.modelVariables if v.name != "time"] \
        == [v.name for v in md2.modelVariables]
    t = v3.pop("time")
    assert (t.type, t.causality, t.variability) == ("Float64", "independent", "continuous")
    assert t.valueReference == len(md2.modelVariables)
    assert len({v.valueReference for v in md3.modelVariables}) == len(md3.modelVariables)
    for v in md2.modelVariables:
        w = v3[v.name]
        assert w.type == TYPES_3[v.type], v.name
        for attr in ("valueReference", "causality", "variability", "initial", "start", "min",
                     "max", "unit"):
            assert str(_effective(w, attr)) == str(_effective(v, attr)), (v.name, attr)
        if v.type == "Enumeration":
            assert [(it.name, it.value) for it in w.declaredType.items] \
                == [(it.name, it.value) for it in v.declaredType.items]


# ---- (b): the same flights, bit for bit -------------------------------------------------------
def test_paper_mission_full_120s_is_the_fmi2_flight(sessions):
    """The paper mission, all 120 s at 1 ms, on both pairs: every output bit for bit (an fmpy
    flight takes about 7 s on either pair)."""
    s2, s3 = sessions
    s = load_scenario(sc.SCENARIOS / "paper_mission.json", check=False)
    t0 = time.perf_counter()
    a = s2.fly(copy.deepcopy(s))
    t1 = time.perf_counter()
    b = s3.fly(copy.deepcopy(s))
    t2 = time.perf_counter()
    print(f"paper mission under fmpy: FMI 2.0 {t1 - t0:.2f} s, FMI 3.0 {t2 - t1:.2f} s")
    assert a.ok, a.error
    assert b.ok, b.error
    assert b.data.shape == (120001, len(b.columns))
    assert b.summary["verdict"]["status"] == "tracked"
    assert_same_flight(a, b)


CASES = {
    # sensor noise, rotor lag and sensor delay (Integer parameters through fmi3SetInt32)
    "noise_rotor_lag_delay": dict(file="paper_mission.json", duration=10.0, plant={"parameters": {
        "y0": 2.0, "noise_std_pos": 0.002, "noise_std_att": 0.001, "noise_seed": 7,
        "motor_tau": 0.02, "sensor_delay_samples": 3}}),
    "jacobi": dict(file="paper_mission_jacobi.json", duration=10.0),
    "figure_eight": dict(file="figure_eight.json", duration=10.0),          # external reference
    "pid_enumeration": dict(file="pid.json", duration=5.0),                 # control_law = pid (Int64)
    "preset_table2_every10": dict(file="preset_table2.json", duration=5.0, output_interval=0.01),
    "ns_clock_start": dict(file="paper_mission_jacobi.json", duration=3.0, clock="nanoseconds",
                           start_time=0.25),
    "accumulated_clock_start": dict(file="figure_eight.json", duration=3.0, clock="accumulated",
                                    start_time=0.25),
}


@pytest.mark.parametrize("key", list(CASES))
def test_scenario_is_the_fmi2_flight(key, sessions):
    s2, s3 = sessions
    s = _scenario(**CASES[key])
    a, b = s2.fly(copy.deepcopy(s)), s3.fly(copy.deepcopy(s))
    assert a.ok, a.error
    assert_same_flight(a, b)


def test_fmi2_plant_with_fmi3_controller(sessions):
    s2, _ = sessions
    s = _scenario(file="figure_eight.json", duration=5.0)
    with Session({"plant": FMI2[0], "controller": FMI3[1]}) as mixed:
        assert (mixed.slaves["plant"].fmi_version, mixed.slaves["controller"].fmi_version) == ("2.0", "3.0")
        b = mixed.fly(copy.deepcopy(s))
    a = s2.fly(copy.deepcopy(s))
    assert b.ok, b.error
    assert_same_flight(a, b)


DIVERGING = {"name": "diverging", "duration": 2.0,
             # a roll disturbance far beyond the rotors' authority, in the air: a discarded step
             "plant": {"parameters": {"dist_gain_phi": 1e5, "ground_contact": False, "z0": 1.0}},
             "controller": {"parameters": {"hover_x": 0.0, "hover_y": 2.0, "hover_z": 1.0}},
             "reference": {"kind": "hover"}}
BAD_EPS = {"name": "bad_eps", "duration": 1.0, "reference": {"kind": "hover"},
           "controller": {"parameters": {"eps_z": 0.0}}}


def test_failures_end_the_flight_as_under_fmi2(sessions):
    """A discarded fmi3DoStep (terminateSimulation) is a divergence with the FMI 2.0 flight's
    rows, error and log lines; an fmi3Error in initialization too; the instances fly again
    afterwards (reset after the discard, made anew after the error)."""
    s2, s3 = sessions
    for bad, status, call, kind in ((DIVERGING, "Discard", "DoStep(currentCommunicationPoint=",
                                     "divergence"),
                                    (BAD_EPS, "Error", "ExitInitializationMode", "fmu_error")):
        a, b = s2.fly(copy.deepcopy(bad)), s3.fly(copy.deepcopy(bad))
        assert not b.ok
        e = b.summary["error"]
        assert sorted(e) == sorted(a.summary["error"]) \
            == ["call", "fmu", "log", "message", "phase", "status", "time"]
        assert e["status"] == f"fmi3{status}" and e["call"].startswith(f"fmi3{call}")
        assert b.summary["verdict"]["reasons"][0]["kind"] == kind
        assert f"returned fmi3{status}" in b.error and "FMU log:" in b.error
        assert any(line.startswith(f"[fmi3{status}] ") for line in b.log[e["fmu"]])
        assert_same_flight(a, b)
    after = s3.fly(_scenario(duration=1.0))
    assert after.ok and not after.reused   # (the controller was made anew after its fmi3Error)
    again = s3.fly(_scenario(duration=1.0))
    assert again.ok and again.reused
    assert again.data.tobytes() == after.data.tobytes()


# ---- fmi_version: which pair flies ------------------------------------------------------------
def test_fmi_version_picks_the_default_pair():
    def pair(s, **given):
        return tuple(sc.fmu_files(s, given).values())
    assert FMI2 == (ROOT / "dist" / "QuadrotorPlant.fmu", ROOT / "dist" / "QuadrotorController.fmu")
    assert FMI3 == tuple(ROOT / "dist" / "fmi3" / f.name for f in FMI2)
    assert pair(_scenario()) == FMI2
    assert pair(_scenario(fmi_version="2.0")) == FMI2
    assert pair(_scenario(fmi_version="3.0")) == FMI3
    assert pair(_scenario(fmi_version="3.0"), plant=FMI2[0]) == (FMI2[0], FMI3[1])
    assert "fmi_version" not in _scenario()          # kept only when given
    assert _scenario(fmi_version="3.0")["fmi_version"] == "3.0"


def test_explicit_fmus_win_over_fmi_version():
    """A 3.0 scenario flown on the FMI 2.0 files given: they fly, as FMI 2.0 (fmi2Discard)."""
    res = run_scenario({**DIVERGING, "fmi_version": "3.0"}, progress=False, fmus=pair(FMI2),
                       engine="fmpy")
    assert not res.ok and res.summary["error"]["status"] == "fmi2Discard"
    res = run_scenario({**DIVERGING, "fmi_version": "2.0"}, progress=False,
                       fmus={"plant": FMI3[0]}, engine="fmpy")
    assert not res.ok and res.summary["error"]["status"] == "fmi3Discard"


def test_run_scenario_flies_a_3_0_scenario_with_the_default_engine(sessions, capsys):
    """engine=None: the native engine when it flies FMI 3.0, else fmpy with a note; the same
    bits either way."""
    s2, _ = sessions
    s = _scenario(file="paper_mission.json", duration=3.0)
    ref = s2.fly(copy.deepcopy(s))
    res = run_scenario({**s, "fmi_version": "3.0"}, progress=False)
    assert res.ok, res.error
    assert res.scenario["fmi_version"] == "3.0"
    assert res.columns == ref.columns and res.data.tobytes() == ref.data.tobytes()
    assert native.refuses(pair(FMI3)) is None     # (the native engine flies FMI 3.0)
    assert "fmpy engine" not in capsys.readouterr().err


def test_native_engine_flies_a_scenario_that_names_fmi_2_0(sessions):
    s2, _ = sessions
    s = _scenario(duration=2.0, fmi_version="2.0")
    with native.NativeSession(pair(FMI2)) as n:
        a = n.fly(copy.deepcopy(s))
    b = s2.fly(copy.deepcopy(s))
    assert a.ok, a.error
    assert a.scenario["fmi_version"] == "2.0"
    assert a.columns == b.columns and a.data.tobytes() == b.data.tobytes()


def test_cli_fmi_version_flies_the_fmi3_pair(tmp_path):
    """quadsim-fly --fmi-version 3.0 (and the scenario key): the FMI 2.0 flight's CSV, byte for
    byte; summary.json names the version."""
    hover = json.loads((sc.SCENARIOS / "short_hover.json").read_text())
    (tmp_path / "h3.json").write_text(json.dumps({**hover, "name": "h3", "fmi_version": "3.0"}))
    csv = {}
    for name, args in (("h2", ["--fmi-version", "2.0", str(tmp_path / "h3.json")]),
                       ("h3", ["--fmi-version", "3.0", str(sc.SCENARIOS / "short_hover.json")]),
                       ("key", [str(tmp_path / "h3.json")])):
        out = tmp_path / name
        p = subprocess.run([PY, str(ROOT / "scripts" / "fly.py"), "--engine", "fmpy",
                            "--no-figures", "--no-progress", "--out", str(out), *args],
                           capture_output=True, text=True)
        assert p.returncode == 0, p.stderr
        (folder,) = out.iterdir()
        csv[name] = (folder / "trajectory.csv").read_bytes()
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["scenario"]["fmi_version"] == {"h2": "2.0"}.get(name, "3.0")
    assert csv["h2"] == csv["h3"] == csv["key"]


# ---- (c): bad values are refused ----------------------------------------------------------------
@pytest.mark.parametrize("value", ["4.0", "3", 3.0, 2, None, "fmi3", ["3.0"]])
def test_unknown_fmi_version_is_refused(value):
    with pytest.raises(ScenarioError, match=r'"fmi_version" must be (a string|"2.0" or "3.0"), got'):
        load_scenario({"name": "bad", "fmi_version": value})
    with pytest.raises(ScenarioError, match="fmi_version"):
        run_scenario({"name": "bad", "fmi_version": value}, progress=False, engine="fmpy")


def test_cli_refuses_an_unknown_fmi_version_without_a_traceback(tmp_path):
    bad = tmp_path / "bad_version.json"
    bad.write_text(json.dumps({"name": "bad_version", "duration": 1.0, "fmi_version": "4.0"}))
    fly = [PY, str(ROOT / "scripts" / "fly.py"), "--no-figures", "--out", str(tmp_path)]
    p = subprocess.run(fly + [str(bad)], capture_output=True, text=True)
    assert p.returncode == 2
    assert '"fmi_version" must be "2.0" or "3.0", got "4.0"' in p.stderr
    assert str(bad) in p.stderr and "Traceback" not in p.stderr
    p = subprocess.run(fly + ["--fmi-version", "4.0", str(sc.SCENARIOS / "short_hover.json")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--fmi-version" in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "bad_version").exists() and not (tmp_path / "short_hover").exists()


# ---- terminateSimulation after fmi3OK ---------------------------------------------------------
def test_terminate_simulation_after_ok_ends_the_flight():
    """Our FMUs set terminateSimulation only with fmi3Discard; a DoStep that returns fmi3OK
    with it set ends the flight too: the adapter reports it as TERMINATED, the loop stops
    there, keeps its rows and names it."""
    from types import SimpleNamespace

    from quadsim.fmu import TERMINATED, Fmi3Api, Logger, status_name

    def fake_step(c, t, h, no_set_prior, event, terminate, early, last):
        terminate._obj.value = t >= 0.5          # (byref(x)._obj is x)
        return 0
    fmu = SimpleNamespace(dll=SimpleNamespace(fmi3Reset=None, fmi3DoStep=fake_step),
                          fmi3Terminate=None)
    api = Fmi3Api(fmu, Logger(prefix="fmi3"), "fake")
    assert api.do_step(None, 0.0, 0.1, True) == 0
    assert api.do_step(None, 0.5, 0.1, True) == TERMINATED
    assert status_name(TERMINATED, "fmi3") == "fmi3OK with terminateSimulation"

    with Session(pair(FMI3)) as s:
        step = s.slaves["plant"].f_do_step

        def terminating_step(c, t, h, no_set_prior):   # the plant asks to stop at t = 0.1
            st = step(c, t, h, no_set_prior)
            return TERMINATED if st == 0 and t >= 0.1 - 1e-12 else st
        s.slaves["plant"].f_do_step = terminating_step
        r = s.fly(_scenario(duration=1.0))
    assert not r.ok
    e = r.summary["error"]
    assert e["status"] == "fmi3OK with terminateSimulation" and e["fmu"] == "plant"
    assert e["call"].startswith("fmi3DoStep(currentCommunicationPoint=0.1")
    assert r.summary["verdict"]["reasons"][0]["kind"] == "fmu_error"
    assert len(r.data) == 101 and r.summary["steps_done"] == 100
