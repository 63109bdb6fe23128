"""System descriptions (docs/system-format.md) on the fmpy engine: the N-component loop of
quadsim.master.Session with systems/quadrotor_wind.json (plant, wind, controller) against the
two-FMU loop of systems/quadrotor.json, FMI 2.0 and 3.0 mixed, the scenario keys `system` and
`<component>.parameters`, `quadsim-fly --fmu NAME=FILE`, bad system files (exit 2, one message),
and campaign inputs that name the wind's parameters (`wind.intensity`, ...).

The three-FMU flights here are the fmpy engine's; where the installed native engine
(quadsim_native) flies system descriptions, its flights of the wind system are compared with
them bit for bit (skipped, with the reason, where it does not)."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
DIST = ROOT / "dist"
WIND_SYSTEM = ROOT / "systems" / "quadrotor_wind.json"
BIN = Path(sys.executable).parent

import quadsim  # noqa: E402
from quadsim import scenario as sc  # noqa: E402
from quadsim import system as systems  # noqa: E402
from quadsim.master import Session, run_scenario  # noqa: E402

SECONDS = 5.0
BASE = {"duration": SECONDS, "step": 0.001,
        "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": True}},
        "controller": {"preset": "default", "parameters": {"use_disturbance_observer": True}},
        "reference": {"kind": "paper_helix"}}
CALM = {"turbulence": False, "mean_wind_speed": 0.0}
MODERATE = {"turbulence": True, "intensity": "moderate", "mean_wind_speed": 5.0,
            "mean_wind_direction": 0.0}


def _need(*files):
    for f in files:
        if not Path(f).is_file():
            pytest.fail(f"{f} is missing: run scripts/build_fmus.sh first", pytrace=False)


@pytest.fixture(scope="module", autouse=True)
def _fmus():
    _need(*(DIST / f"{m}.fmu" for m in ("QuadrotorPlant", "QuadrotorController", "QuadrotorWind")),
          *(DIST / "fmi3" / f"{m}.fmu" for m in ("QuadrotorPlant", "QuadrotorController",
                                                  "QuadrotorWind")))


def _scenario(wind=None, **kw):
    s = copy.deepcopy(BASE)
    s.update(kw)
    if wind is not None:
        s["system"] = str(WIND_SYSTEM)
        s["wind"] = {"parameters": dict(wind)}
    return s


def _fly(s, **session):
    res = run_scenario(s, out_dir=None, progress=False, figures=False, csv=False, engine="fmpy",
                       **session)
    assert res.ok, res.error
    return res


def _pc(res):
    """The plant.* and controller.* columns (and time) of a result."""
    keep = [i for i, c in enumerate(res.columns)
            if c == "time" or c.startswith("plant.") or c.startswith("controller.")]
    return [res.columns[i] for i in keep], res.data[:, keep]


@pytest.fixture(scope="module")
def two(request):
    """The two-FMU flights (systems/quadrotor.json), Gauss-Seidel and Jacobi."""
    return {a: _fly(_scenario(algorithm=a)) for a in ("gauss-seidel", "jacobi")}


# ---- the system file -------------------------------------------------------------------------
def test_shipped_systems_load():
    d = systems.default()
    assert d.names == ["plant", "controller"]
    assert [a for a, _ in d.links("controller", "plant")] == ["omega1", "omega2", "omega3", "omega4"]
    w = systems.load(WIND_SYSTEM)
    assert w.names == ["plant", "wind", "controller"]   # the plant first: its z reaches the wind in initialization
    assert w.links("wind", "plant") == [("wind_x", "wind_x"), ("wind_y", "wind_y"),
                                        ("wind_z", "wind_z")]
    assert w.links("plant", "wind") == [("z", "z")]
    assert w.driving_outputs("plant")[0] == "z"
    assert w.reference_inputs == d.reference_inputs and w.selector == ("controller", "reference")


def test_csv_columns_follow_the_system():
    """time, then every output of each component in the system's order as <name>.<var>; for
    the two-FMU system exactly the columns of before (plant, then controller)."""
    with Session() as s:
        cols2 = s.columns()
        pinfo, cinfo = s.infos["plant"], s.infos["controller"]
    assert cols2 == (["time"] + [f"plant.{v.name}" for v in pinfo.outputs]
                     + [f"controller.{v.name}" for v in cinfo.outputs])
    with Session(system=WIND_SYSTEM) as s:
        cols3 = s.columns()
        winfo = s.infos["wind"]
    n_plant = len(pinfo.outputs)
    assert cols3 == (cols2[:1 + n_plant] + [f"wind.{v.name}" for v in winfo.outputs]
                     + cols2[1 + n_plant:])


# ---- the three-FMU loop against the two-FMU loop ---------------------------------------------
@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_calm_wind_flies_the_two_fmu_flight_bit_for_bit(two, algorithm):
    """Wind turbulence off and mean 0: the wind FMU's outputs are exact zeros, the plant's
    wind inputs keep their start value 0, so every plant.* and controller.* column equals the
    two-FMU flight's, bit for bit (both loops, fmpy engine)."""
    res = _fly(_scenario(CALM, algorithm=algorithm))
    cols, data = _pc(res)
    assert cols == two[algorithm].columns
    assert np.array_equal(data, two[algorithm].data)
    assert not res.column("wind.wind_x").any() and not res.column("wind.wind_z").any()


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_external_reference_through_the_system(algorithm):
    """An external reference (figure eight) is set on the system's reference inputs at the
    times of the docs' loop: with the wind calm the same bits as the two-FMU flight."""
    ref = {"kind": "figure_eight", "center": [0.0, 2.0, 1.0]}
    a = _fly(_scenario(algorithm=algorithm, reference=ref))
    cols, data = _pc(_fly(_scenario(CALM, algorithm=algorithm, reference=ref)))
    assert cols == a.columns and np.array_equal(data, a.data)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_connection_order_within_a_call_changes_no_bit(tmp_path, algorithm):
    """The plant's connections to the controller interleaved with plant.z -> wind.z: the
    plant's outputs are read in one call in the new order and copied value by value into the
    controller's (no longer a contiguous run of the buffer); the flight is the same bits."""
    d = json.loads(WIND_SYSTEM.read_text())
    conns = d["connections"]
    z = conns.pop(conns.index(["plant.z", "wind.z"]))
    i = conns.index(["plant.meas_y", "controller.meas_y"])
    conns.insert(i, z)
    f = tmp_path / "interleaved.json"
    f.write_text(json.dumps(d))
    assert systems.load(f).driving_outputs("plant")[:3] == ["meas_x", "z", "meas_y"]
    a = _fly(_scenario(MODERATE, algorithm=algorithm))
    s = _scenario(MODERATE, algorithm=algorithm)
    s["system"] = str(f)
    b = _fly(s)
    assert a.columns == b.columns and np.array_equal(a.data, b.data)


def test_moderate_turbulence_flies_and_differs(two):
    res = _fly(_scenario(MODERATE))
    assert res.summary["verdict"]["status"] == "tracked"
    wx = res.column("wind.wind_x")
    assert abs(wx[len(wx) // 2:].mean() - 5.0) < 3.0 and wx.std() > 0.1
    # the plant sees it: its air-relative drag moves the flight
    _, data = _pc(res)
    d = np.abs(data[:, 1:4] - two["gauss-seidel"].data[:, 1:4]).max()
    assert d > 1e-3, d
    # and the plant's z drives the wind's altitude input: sigma_u is MIL-F-8785C's at the
    # plant's altitude of each point (clamped to min_altitude = 3 m; W20 = 30 kt), row 0 too
    # (the plant's z0 reached the wind in initialization)
    h_ft = np.clip(res.column("plant.z"), 3.0, 304.8) / 0.3048
    sigma_w = 0.1 * 30.0 * 1852.0 / 3600.0
    want = sigma_w / (0.177 + 0.000823 * h_ft) ** 0.4
    assert np.allclose(res.column("wind.sigma_u"), want, rtol=1e-12, atol=0.0)


def test_fmi2_wind_with_fmi3_plant_and_controller_gives_the_same_bits():
    """The FMI 2.0 wind with the FMI 3.0 plant and controller (mixed versions in one loop) flies
    the bits of the all-FMI-2.0 loop."""
    s = _scenario(MODERATE)
    a = _fly(s)
    b = _fly(s, fmus={"wind": DIST / "QuadrotorWind.fmu",
                      "plant": DIST / "fmi3" / "QuadrotorPlant.fmu",
                      "controller": DIST / "fmi3" / "QuadrotorController.fmu"})
    with Session(system=WIND_SYSTEM, fmus={"plant": DIST / "fmi3" / "QuadrotorPlant.fmu",
                                          "controller": DIST / "fmi3" / "QuadrotorController.fmu"}) as ses:
        versions = {n: ses.slaves[n].fmi_version for n in ses.system.names}
        assert versions == {"wind": "2.0", "plant": "3.0", "controller": "3.0"}
    assert a.columns == b.columns
    assert np.array_equal(a.data, b.data)


def test_session_shorthands_and_the_fmus_mapping():
    """fmus= names any component (the others fly the system's files); a name that is no
    component is refused, a path alone too (which component is it?)."""
    p, c = DIST / "fmi3" / "QuadrotorPlant.fmu", DIST / "fmi3" / "QuadrotorController.fmu"
    with pytest.raises(TypeError, match="fmus is a dict"):
        Session(p)
    with Session({"plant": p, "controller": c}, system=WIND_SYSTEM) as s:
        assert s.files["plant"] == p and s.files["controller"] == c
        assert s.files["wind"] == DIST / "QuadrotorWind.fmu"
    with Session(system=WIND_SYSTEM, fmi_version="3.0") as s:
        assert s.files["wind"] == DIST / "fmi3" / "QuadrotorWind.fmu"
    with pytest.raises(sc.ScenarioError, match="no such component"):
        Session(fmus={"wind": DIST / "QuadrotorWind.fmu"})
    # a scenario of another system than the session's
    with Session() as s, pytest.raises(sc.ScenarioError, match="this session holds"):
        s.fly(_scenario(CALM))


def test_a_session_of_the_wind_system_flies_a_scenario_without_the_key():
    """A scenario without "system" flies on the session's system; its wind section is checked
    against the wind FMU."""
    with Session(system=WIND_SYSTEM) as s:
        res = s.fly(dict(copy.deepcopy(BASE), duration=0.5, wind={"parameters": CALM}))
        assert res.ok and "wind.wind_x" in res.columns
        with pytest.raises(sc.ScenarioError, match='QuadrotorWind wind has no variable "nope"'):
            s.fly(dict(copy.deepcopy(BASE), duration=0.5, wind={"parameters": {"nope": 1}}))


# ---- the scenario keys -----------------------------------------------------------------------
def test_scenario_system_key_and_component_sections(tmp_path):
    # relative to the scenario file's folder first, then to the repository
    (tmp_path / "sys").mkdir()
    mine = json.loads(WIND_SYSTEM.read_text())
    (tmp_path / "sys" / "mine.json").write_text(json.dumps(mine))
    f = tmp_path / "s.json"
    f.write_text(json.dumps({"system": "sys/mine.json", "duration": 1.0,
                             "wind": {"parameters": {"mean_wind_speed": 3.0}}}))
    s = sc.load_scenario(f)
    assert s["system"] == str((tmp_path / "sys" / "mine.json").absolute())
    assert s["wind"] == {"parameters": {"mean_wind_speed": 3.0}}
    f.write_text(json.dumps({"system": "systems/quadrotor_wind.json", "duration": 1.0}))
    assert sc.load_scenario(f)["system"] == str(WIND_SYSTEM)
    # unknown keys still refused; a section of a component the system does not have too
    with pytest.raises(sc.ScenarioError, match='unknown key "wind"'):
        sc.load_scenario({"wind": {"parameters": {}}})
    with pytest.raises(sc.ScenarioError, match='unknown key "gust"'):
        sc.load_scenario({"system": str(WIND_SYSTEM), "gust": {}})
    with pytest.raises(sc.ScenarioError, match=r'wind.preset: component wind \(QuadrotorWind\) has no presets'):
        sc.load_scenario({"system": str(WIND_SYSTEM), "wind": {"preset": "default"}})
    # parameters checked against the wind FMU's modelDescription, as the plant's are
    with pytest.raises(sc.ScenarioError, match="wind.parameters: mean_wind_speed = -1 is below "
                                               "its minimum 0"):
        sc.load_scenario({"system": str(WIND_SYSTEM), "wind": {"parameters": {"mean_wind_speed": -1}}})
    with pytest.raises(sc.ScenarioError, match='intensity has no item "hurricane"'):
        sc.load_scenario({"system": str(WIND_SYSTEM), "wind": {"parameters": {"intensity": "hurricane"}}})
    with pytest.raises(sc.ScenarioError, match='"z" is an input the master drives every step'):
        sc.load_scenario({"system": str(WIND_SYSTEM), "wind": {"parameters": {"z": 3.0}}})
    with pytest.raises(sc.ScenarioError, match="system: nowhere.json does not exist"):
        sc.load_scenario({"system": "nowhere.json"})


def test_shipped_wind_scenarios():
    m = sc.load_scenario(ROOT / "scenarios" / "wind_moderate.json")
    assert m["system"] == str(WIND_SYSTEM)
    assert m["wind"]["parameters"]["mean_wind_speed"] == 5.0
    assert m["wind"]["parameters"]["mean_wind_direction"] == 0.0
    assert m["wind"]["parameters"]["intensity"] == "moderate"
    assert m["wind"]["parameters"]["turbulence"] is True
    c = sc.load_scenario(ROOT / "scenarios" / "wind_calm.json")
    assert c["wind"]["parameters"] == {"turbulence": False, "mean_wind_speed": 0.0}
    p = sc.load_scenario(ROOT / "scenarios" / "paper_mission.json")
    for key in ("duration", "step", "algorithm", "plant", "controller", "reference"):
        assert m[key] == c[key] == p[key], key


# ---- the command line ------------------------------------------------------------------------
NO_LIMITS = {"max_position_error": None, "max_rmse": None}   # a short flight is all take-off


def _fly_cli(*args, cwd):
    return subprocess.run([str(BIN / "quadsim-fly"), "--no-figures", "--no-progress", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=600)


def test_cli_fmu_option_flies_three_fmus(tmp_path):
    """--fmu NAME=FILE gives a component's FMU; the CSV has the components' columns in the
    system's order (plant, wind, controller)."""
    s = tmp_path / "w.json"
    s.write_text(json.dumps(_scenario(MODERATE, duration=1.0, name="w", limits=NO_LIMITS)))
    r = _fly_cli("--fmu", f"wind={DIST / 'fmi3' / 'QuadrotorWind.fmu'}", "--out", tmp_path / "out", s,
                 cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "FMU warnings: 0 (plant 0, wind 0, controller 0)" in r.stderr
    head = (tmp_path / "out" / "w" / "trajectory.csv").read_text().split("\n", 1)[0].split(",")
    assert head[:2] == ["time", "plant.x"]
    assert head.index("plant.x") < head.index("wind.wind_x") < head.index("controller.ref_x")
    for bad, msg in ((["--fmu", "wind"], "write NAME=FILE"),
                     (["--fmu", "gust=x.fmu"], "no such component in"),
                     (["--fmu", f"plant={DIST / 'QuadrotorPlant.fmu'}", "--plant",
                       DIST / "QuadrotorPlant.fmu"], "both given"),
                     (["--fmu", f"wind={DIST / 'QuadrotorPlant.fmu'}"], "is model QuadrotorWind, but this FMU is QuadrotorPlant: is it the wind?")):
        r = _fly_cli(*bad, "--out", tmp_path / "out", s, cwd=tmp_path)
        assert r.returncode == 2, (bad, r.stderr)
        assert "Traceback" not in r.stderr and msg in r.stderr, (bad, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1, r.stderr


def _bad_system(d):
    """Broken variants of systems/quadrotor_wind.json: (kind, system JSON, what the message says)."""
    good = json.loads(WIND_SYSTEM.read_text())
    out = []
    v = copy.deepcopy(good)
    v["wires"] = []
    out.append(("unknown key", v, 'unknown key "wires"'))
    v = copy.deepcopy(good)
    v["connections"].append(["gust.wind_x", "plant.wind_x"])
    out.append(("unknown component", v, "names no component of the system"))
    v = copy.deepcopy(good)
    v["connections"].append(["controller.omega1", "plant.wind_x"])
    out.append(("input driven twice", v, "input plant.wind_x is driven twice"))
    v = copy.deepcopy(good)
    v["connections"][0] = ["wind.z", "plant.wind_x"]
    out.append(("not an output", v, "wind.z is not an output of QuadrotorWind"))
    v = copy.deepcopy(good)
    v["components"].append({"name": "plant", "model": "QuadrotorPlant"})
    out.append(("duplicate name", v, 'duplicate component name "plant"'))
    v = copy.deepcopy(good)
    v["components"][0]["kind"] = "fmu"
    out.append(("unknown component key", v, 'components[0]: unknown key "kind"'))
    v = copy.deepcopy(good)
    v["connections"][3] = ["plant.z", "wind.nope"]
    out.append(("unknown variable", v, 'QuadrotorWind has no variable "nope"'))
    return out


@pytest.mark.parametrize("kind", [k for k, _, _ in _bad_system(None)])
def test_bad_system_files_are_one_message_and_exit_2(tmp_path, kind):
    _, system, msg = next(x for x in _bad_system(None) if x[0] == kind)
    f = tmp_path / "bad_system.json"
    f.write_text(json.dumps(system, indent=1))
    s = tmp_path / "s.json"
    s.write_text(json.dumps({"name": "s", "system": "bad_system.json", "duration": 0.1}))
    r = _fly_cli("--engine", "fmpy", "--out", tmp_path / "out", s, cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr + r.stdout
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert lines[0].startswith("error: ") and str(f) in lines[0] and msg in lines[0], lines[0]
    assert not (tmp_path / "out").exists()


def test_the_default_system_named_explicitly_flies_as_without_the_key():
    """"system": "systems/quadrotor.json" is the default: the same flight on the default engine
    (native when installed: the key is no business of its loop) and on fmpy."""
    from quadsim import native
    s = _scenario(duration=1.0)
    a = run_scenario(s, out_dir=None, progress=False, figures=False, csv=False)
    b = run_scenario(dict(s, system="systems/quadrotor.json"), out_dir=None, progress=False,
                     figures=False, csv=False)
    c = _fly(dict(s, system="systems/quadrotor.json"))
    assert a.columns == b.columns == c.columns
    assert np.array_equal(a.data, b.data) and np.array_equal(a.data, c.data)
    assert b.scenario["system"] == str(ROOT / "systems" / "quadrotor.json")
    from quadsim.master import engine_for
    assert engine_for(None, systems.default(), sc.fmu_files(s)) == "native"


def _native_flies_systems():
    from quadsim import native
    return native.refuses(sc.fmu_files(_scenario(CALM)))   # (None: the wind system's are ours)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_native_engine_flies_the_three_fmu_system_as_fmpy(algorithm):
    """The native engine (quadsim.native.NativeSession(system=...), the Rust side's
    N-component loop) and this fmpy loop fly the wind system to the same bits (moderate
    turbulence); the default engine picks native for it."""
    assert _native_flies_systems() is None
    from quadsim.master import engine_for
    s = _scenario(MODERATE, algorithm=algorithm)
    a = run_scenario(s, out_dir=None, progress=False, figures=False, csv=False, engine="native")
    b = _fly(s)
    assert a.ok and a.columns == b.columns and np.array_equal(a.data, b.data)
    assert a.summary["warnings"] == b.summary["warnings"] == {"wind": 0, "plant": 0, "controller": 0}
    assert engine_for(None, systems.load(WIND_SYSTEM), sc.fmu_files(s)) == "native"


def test_engine_choice_for_a_three_fmu_system(tmp_path):
    """--engine native with the wind system flies natively when the installed native engine
    flies system descriptions, else is bad input (exit 2, one line); the default engine flies
    it either way."""
    s = tmp_path / "w.json"
    s.write_text(json.dumps(_scenario(CALM, duration=0.2, name="w", limits=NO_LIMITS)))
    r = _fly_cli("--engine", "native", "--out", tmp_path / "out", s, cwd=tmp_path)
    assert _native_flies_systems() is None
    assert r.returncode == 0, r.stderr
    r = _fly_cli("--out", tmp_path / "out2", s, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    a = (tmp_path / "out2" / "w" / "trajectory.csv").read_bytes()
    r = _fly_cli("--engine", "fmpy", "--out", tmp_path / "out3", s, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out3" / "w" / "trajectory.csv").read_bytes() == a


# ---- campaigns: the wind's parameters as inputs and grid axes ---------------------------------
pytest.importorskip("distributed")
pytest.importorskip("pyarrow")
from quadsim.campaign import spec, worker  # noqa: E402

WIND_GRID = {
    "name": "wind_grid",
    "scenario": "scenarios/wind_moderate.json",
    "duration": 2.0,
    "settle_time": 1.0,
    "inputs": {"wind.mean_wind_direction": {"dist": "uniform", "low": 0.0, "high": 1.0}},
    "grid": {"design": "full", "axes": [
        {"name": "wind.intensity", "levels": ["light", "severe"]},
        {"name": "wind.mean_wind_speed", "levels": [0.0, 5.0], "unit": "m/s"}]},
}


def test_campaign_grid_axes_name_the_wind_parameters():
    c = spec.load_campaign(copy.deepcopy(WIND_GRID))
    assert c.flights == 4 and set(c.models.paths) == {"plant", "controller", "wind"}
    rows = [spec.flight_inputs(c, k) for k in range(c.flights)]
    assert [(r["wind.intensity"], r["wind.mean_wind_speed"]) for r, _ in rows] == [
        ("light", 0.0), ("light", 5.0), ("severe", 0.0), ("severe", 5.0)]
    for r, s in rows:
        w = s["wind"]["parameters"]
        assert w["intensity"] == r["wind.intensity"] and w["mean_wind_speed"] == r["wind.mean_wind_speed"]
        assert 0.0 <= w["mean_wind_direction"] == r["wind.mean_wind_direction"] < 1.0
        assert r["grid.wind.intensity"] == r["wind.intensity"]
    # the flights fly the wind system on the fmpy engine's N-component loop; each level counts
    setup = worker.FlightSetup.from_files(
        c.models.paths["plant"], c.models.paths["controller"], {"wind": c.models.paths["wind"]},
        c.models.system)
    pair = worker.Pair(setup, "fmpy")
    try:
        out = [pair.fly(spec.worker_spec(c, k)) for k in range(c.flights)]
    finally:
        pair.close()
    assert all(o["completed"] for o in out)
    assert len({o["rmse_pos"] for o in out}) == 4
    # the worker's row is the quadsim master's flight of the replay scenario
    from quadsim.metrics import flight_row
    res = quadsim.run_scenario(spec.flight_scenario(c, 3), out_dir=None, progress=False)
    assert flight_row(res, c.settle_time, **c.failure)["rmse_pos"] == out[3]["rmse_pos"]
    # the native engine's worker flies the same rows, when it flies system descriptions
    if _native_flies_systems() is None:
        pair = worker.Pair(setup, "native")
        try:
            assert [pair.fly(spec.worker_spec(c, k)) for k in range(c.flights)][3]["rmse_pos"] \
                == out[3]["rmse_pos"]
        finally:
            pair.close()
    # --fmu wind=... (fmus=): the FMI 3.0 wind flies the same rows
    c3 = spec.load_campaign(copy.deepcopy(WIND_GRID), fmus={"wind": DIST / "fmi3" / "QuadrotorWind.fmu"})
    assert c3.models.paths["wind"] == DIST / "fmi3" / "QuadrotorWind.fmu" and c3.key() != c.key()
    setup3 = worker.FlightSetup.from_files(
        c3.models.paths["plant"], c3.models.paths["controller"], {"wind": c3.models.paths["wind"]},
        c3.models.system)
    pair = worker.Pair(setup3, "fmpy")
    try:
        assert pair.fly(spec.worker_spec(c3, 3))["rmse_pos"] == out[3]["rmse_pos"]
    finally:
        pair.close()
    # a campaign of the two-FMU system keeps its key (its old chunks stay valid)
    assert worker.FlightSetup.from_files(spec.PLANT_FMU, spec.CONTROLLER_FMU).others == {}


@pytest.mark.parametrize("change, msg", [
    ({"grid": {"axes": [{"name": "wind.intensity", "levels": ["hurricane"]}]}},
     "\"hurricane\" is not an item of Intensity"),
    ({"grid": {"axes": [{"name": "wind.nope", "levels": [1.0]}]}}, "the axis name must be an input"),
    ({"grid": {"axes": [{"name": "wind.mean_wind_speed", "levels": [-2.0]}]}}, "below its minimum 0"),
    ({"grid": {"axes": [{"name": "wind.z", "levels": [1.0]}]}}, "the axis name must be an input"),
    ({"inputs": {"wind.mean_wind_speed": {"dist": "uniform", "low": -1.0, "high": 2.0}}},
     "below its minimum 0"),
    ({"inputs": {"wind.intensity": {"dist": "uniform", "low": 1, "high": 2}}},
     "a constant or a choice of values"),
])
def test_bad_wind_inputs_are_refused(change, msg):
    d = copy.deepcopy(WIND_GRID)
    d.pop("grid")
    d["inputs"] = {}
    d["flights"] = 1
    d.update(change)
    with pytest.raises(spec.CampaignError, match=msg):
        spec.load_campaign(d)


def test_wind_inputs_need_the_wind_system():
    d = {"scenario": "scenarios/paper_mission.json", "flights": 1,
         "inputs": {"wind.intensity": "severe"}}
    with pytest.raises(spec.CampaignError, match="unknown key.*'wind.intensity'"):
        spec.load_campaign(d)


def test_a_wind_flight_draws_the_wind(tmp_path):
    """quadsim-fly of a wind system writes wind.png besides the nine figures (the two-FMU
    flight does not)."""
    s = tmp_path / "w.json"
    s.write_text(json.dumps(_scenario(MODERATE, duration=1.0, name="w", limits=NO_LIMITS)))
    r = subprocess.run([str(BIN / "quadsim-fly"), "--no-progress", "--out", str(tmp_path / "out"),
                        str(s)], capture_output=True, text=True, cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stderr
    pngs = sorted(p.name for p in (tmp_path / "out" / "w").glob("*.png"))
    assert "wind.png" in pngs and len(pngs) == 10, pngs
    assert (tmp_path / "out" / "w" / "wind.png").stat().st_size > 10_000
