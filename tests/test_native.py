"""The native engine (``quadsim_native``, crate ``pyengine/``; ``quadsim.native``) against the
fmpy master (``quadsim.master.Session``): the same columns and the same numbers bit for bit,
the same summaries, errors and FMU log lines; reuse of a session's instances; misuse raising
clear Python exceptions; a campaign's table byte-identical between the two engines.

The extension is installed by ``scripts/setup.sh`` (``pip install ./pyengine``). Without it
the tests fail under CI (``CI=true``) and are skipped, with the reason, elsewhere."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

from quadsim import native  # noqa: E402
from quadsim import scenario as sc  # noqa: E402
from quadsim.master import Session  # noqa: E402

PAIR = sc.fmu_files({})                  # systems/quadrotor.json's files: plant, controller
PLANT, CONTROLLER = PAIR["plant"], PAIR["controller"]


@pytest.fixture(scope="module")
def sessions():
    for p in (PLANT, CONTROLLER):
        if not p.is_file():
            pytest.fail(f"{p} is missing: run scripts/build_fmus.sh first", pytrace=False)
    with native.NativeSession(PAIR) as n, Session(PAIR) as f:
        yield n, f


def _scenario(file=None, **changes):
    s = sc.load_scenario(sc.SCENARIOS / file, check=False) if file else {}
    s.update(changes)
    return sc.load_scenario(s, check=False)


def _strip(summary):
    return {k: v for k, v in summary.items() if k != "wall_time_s"}


def assert_same(a, b):
    """Two Results of the same flight: columns, data bit for bit, summary, error, log."""
    assert a.columns == b.columns
    assert a.data.dtype == b.data.dtype == np.float64
    assert a.data.shape == b.data.shape, (a.data.shape, b.data.shape)
    if a.data.tobytes() != b.data.tobytes():
        i, j = np.argwhere(~((a.data == b.data) | (np.isnan(a.data) & np.isnan(b.data))))[0]
        pytest.fail(f"data differ first at row {i}, column {a.columns[j]}: native "
                    f"{a.data[i, j]!r}, fmpy {b.data[i, j]!r}", pytrace=False)
    assert (a.ok, a.error) == (b.ok, b.error)
    assert a.log == b.log
    assert _strip(a.summary) == _strip(b.summary)


CASES = {
    "paper_20s": dict(file="paper_mission.json", duration=20.0),
    "jacobi_20s": dict(file="paper_mission_jacobi.json", duration=20.0),
    "figure_eight_20s": dict(file="figure_eight.json", duration=20.0),   # external reference
    "noise_rotor_lag_delay": dict(file="paper_mission.json", duration=10.0, plant={"parameters": {
        "y0": 2.0, "noise_std_pos": 0.002, "noise_std_att": 0.001, "noise_seed": 7,
        "motor_tau": 0.02, "sensor_delay_samples": 3}}),
    "preset_table2_every10": dict(file="preset_table2.json", duration=10.0, output_interval=0.01),
    "ns_clock_start": dict(file="paper_mission_jacobi.json", duration=5.0, clock="nanoseconds",
                           start_time=0.25),
    "accumulated_clock_start": dict(file="figure_eight.json", duration=5.0, clock="accumulated",
                                    start_time=0.25),
    "table_reference": dict(duration=3.0, reference={"kind": "table", "points": [
        [0.5, 0.0, 2.0, 0.8, 0.0], [1.5, 0.3, 2.2, 1.2, 0.05], [2.2, 0.1, 1.9, 1.0, -0.05]]}),
}


@pytest.mark.parametrize("key", list(CASES))
def test_native_equals_fmpy(key, sessions):
    n, f = sessions
    s = _scenario(**CASES[key])
    a, b = n.fly(copy.deepcopy(s)), f.fly(copy.deepcopy(s))
    assert a.ok, a.error
    assert_same(a, b)


def test_paper_mission_full(sessions):
    """The whole 120 s paper mission: every output, bit for bit; the summary equal."""
    n, f = sessions
    s = sc.load_scenario(sc.SCENARIOS / "paper_mission.json")
    a, b = n.fly(s), f.fly(s)
    assert a.ok and a.data.shape == (120001, len(a.columns))
    assert_same(a, b)


def test_outputs_subset(sessions):
    n, f = sessions
    outs = ["controller.omega1", "plant.z", "plant.x", "controller.rotor_saturated",
            "controller.ref_x", "controller.ref_y", "controller.ref_z", "plant.y"]
    assert n.columns(outs) == f.columns(outs)
    assert n.columns() == f.columns()
    s = _scenario(duration=2.0)
    a, b = n.fly(s, outputs=outs), f.fly(s, outputs=outs)
    assert a.columns[:3] == ["time", "plant.z", "plant.x"]
    assert_same(a, b)


def test_reuse_three_flights_equal_fresh_ones():
    scen = [_scenario(duration=2.0), _scenario(file="pid.json", duration=2.0),
            _scenario(duration=2.0, algorithm="jacobi", plant={"parameters": {"mass": 0.7}})]
    with native.NativeSession() as s:
        reused = [s.fly(x) for x in scen]
    assert [r.reused for r in reused] == [False, True, True]
    for x, r in zip(scen, reused):
        with native.NativeSession() as fresh:
            q = fresh.fly(x)
        assert not q.reused
        assert q.columns == r.columns and q.data.tobytes() == r.data.tobytes()
        assert _strip(q.summary) == _strip(r.summary)


def test_failed_flight_then_normal_one(sessions):
    """A pitch disturbance that makes the plant discard a step (fmi2Discard), then a normal
    flight on the same instances: unaffected; the failure itself as the fmpy master tells it."""
    n, f = sessions
    bad = _scenario(duration=3.0, plant={"parameters": {"dist_gain_theta": 1e4}})
    good = _scenario(duration=2.0)
    with native.NativeSession() as fresh:
        ref = fresh.fly(good)
    a, b = n.fly(bad), f.fly(bad)
    assert not a.ok and a.summary["error"]["status"] == "fmi2Discard"
    assert a.summary["error"]["call"].startswith("fmi2DoStep(")
    assert_same(a, b)
    after = n.fly(good)
    assert after.reused
    assert after.data.tobytes() == ref.data.tobytes()
    assert _strip(after.summary) == _strip(ref.summary)


def test_fmu_error_reinstantiates(sessions):
    """A start value the plant rejects (fmi2Error): the next flight gets a new instance."""
    n, f = sessions
    bad = _scenario(duration=1.0, plant={"parameters": {"mass": 0.0}})
    try:
        a = n.fly(bad)
    except sc.ScenarioError:
        pytest.skip("mass = 0 is refused by the modelDescription's bounds")
    b = f.fly(bad)
    assert not a.ok
    assert (a.summary["error"]["fmu"], a.summary["error"]["status"]) == \
        (b.summary["error"]["fmu"], b.summary["error"]["status"])
    assert a.summary["error"]["call"].split("(")[0] == b.summary["error"]["call"].split("(")[0]
    nxt = n.fly(_scenario(duration=1.0))
    assert nxt.ok and not nxt.reused


# ---- misuse --------------------------------------------------------------------------------
def test_missing_file():
    import quadsim_native
    with pytest.raises(ValueError, match="does not exist"):
        quadsim_native.NativeSession(fmus={"plant": "/nonexistent/plant.fmu"})
    with pytest.raises(sc.ScenarioError, match="does not exist"):
        native.NativeSession({"plant": "/nonexistent/plant.fmu"})


def test_not_an_fmu(tmp_path):
    junk = tmp_path / "junk.fmu"
    junk.write_bytes(b"this is not a zip archive")
    with pytest.raises(sc.ScenarioError, match="cannot be read as an FMU"):
        native.NativeSession({"plant": junk})
    with pytest.raises(sc.ScenarioError, match="is it the plant"):
        native.NativeSession({"plant": CONTROLLER})
    with pytest.raises(TypeError, match="fmus is a dict of FMU files by component name"):
        native.NativeSession(PLANT)   # a path alone: which component is it?


def test_unknown_output_and_bad_scenario(sessions):
    n, _ = sessions
    with pytest.raises(sc.ScenarioError, match="cannot record 'plant.nope'|cannot record \"plant.nope\""):
        n.fly(_scenario(duration=1.0), outputs=["plant.nope"])
    with pytest.raises(sc.ScenarioError, match="cannot record"):
        n.columns(["x"])
    with pytest.raises(sc.ScenarioError, match="no variable"):
        n.fly(_scenario(duration=1.0, plant={"parameters": {"no_such_parameter": 1.0}}))
    import quadsim_native
    raw = quadsim_native.NativeSession(fmus={"plant": str(PLANT), "controller": str(CONTROLLER)})
    with pytest.raises(ValueError, match="bad scenario"):
        raw.fly({"duration": -1.0})
    with pytest.raises(ValueError, match="bad scenario"):
        raw.fly("{not json")
    with pytest.raises(ValueError, match="not JSON"):
        raw.fly({"duration": object()})
    with pytest.raises(ValueError, match="not a finite number"):
        raw.fly({"duration": float("nan")})
    r = raw.fly(json.dumps({"duration": 0.5}))     # JSON text is accepted too
    assert r["ok"] and r["data"].shape == (501, len(r["columns"]))
    raw.close()


def test_closed_session():
    s = native.NativeSession()
    s.close()
    s.close()   # a second close does nothing
    with pytest.raises(RuntimeError, match="closed"):
        s.fly(_scenario(duration=1.0))
    import quadsim_native
    with quadsim_native.NativeSession() as raw:
        pass
    assert raw.closed
    with pytest.raises(RuntimeError, match="closed"):
        raw.fly({"duration": 1.0})
    with pytest.raises(RuntimeError, match="closed"):
        raw.columns()


def test_engine_choice(tmp_path):
    import quadsim
    s = _scenario(duration=1.0)
    a = quadsim.run_scenario(s, progress=False, engine="native")
    b = quadsim.run_scenario(s, progress=False, engine="fmpy")
    assert a.data.tobytes() == b.data.tobytes()
    from quadsim.master import engine_for
    default = sc.system_of({})
    assert engine_for(None, default, PAIR) == "native"
    with pytest.raises(ValueError, match="engine must be"):
        quadsim.run_scenario(s, progress=False, engine="rust")
    other = tmp_path / "other.fmu"
    import zipfile
    with zipfile.ZipFile(other, "w") as z:
        z.writestr("modelDescription.xml", '<fmiModelDescription><CoSimulation '
                   'modelIdentifier="Other"/></fmiModelDescription>')
    notes = []
    theirs = {"plant": other, "controller": CONTROLLER}
    assert engine_for(None, default, theirs, note=notes.append) == "fmpy"
    assert len(notes) == 1 and "fmpy" in notes[0]
    with pytest.raises(native.NativeUnavailable, match="this repository's models"):
        engine_for("native", default, theirs)


# ---- campaigns -----------------------------------------------------------------------------
def test_campaign_table_identical_between_engines(tmp_path):
    pytest.importorskip("distributed")
    from quadsim.campaign import engine, spec
    from test_campaign import SMALL     # (tests/ is on the path: pytest's rootdir-less import)
    p = tmp_path / "small.json"
    p.write_text(json.dumps(SMALL))
    c = spec.load_campaign(p)
    out = {}
    for eng in ("native", "fmpy"):
        d = tmp_path / eng / "small"
        s = engine.run_campaign(c, d, workers=2, progress=False, log=lambda m: None, engine=eng)
        assert s["run"]["engine"] == eng and not s.get("errors")
        out[eng] = d
    assert (out["native"] / "flights.csv").read_bytes() == (out["fmpy"] / "flights.csv").read_bytes()
    man = [json.loads((out[e] / "manifest.json").read_text()) for e in out]
    assert man[0]["key"] == man[1]["key"]     # the engine is no part of the campaign's key


def test_write_csv_writes_rows_in_order_whatever_the_memory_layout(tmp_path):
    """quadsim_native.write_csv: a C-ordered, a Fortran-ordered and a strided view of one
    table give the same file, row by row (%.17g)."""
    import quadsim_native
    data = np.arange(12, dtype=float).reshape(4, 3) / 7.0
    cols = ["time", "a.x", "a.y"]
    wide = np.empty((4, 6))
    wide[:, ::2] = data               # every other column of a wider table: a strided view
    out = {}
    for name, arr in (("c", data), ("f", np.asfortranarray(data)), ("strided", wide[:, ::2])):
        p = tmp_path / f"{name}.csv"
        quadsim_native.write_csv(str(p), cols, arr)
        out[name] = p.read_text()
    assert out["c"] == out["f"] == out["strided"]
    lines = out["c"].splitlines()
    assert lines[0] == "time,a.x,a.y"
    assert [float(x) for x in lines[2].split(",")] == list(data[1])
