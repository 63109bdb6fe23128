"""dist/QuadrotorClosedLoop.ssp (scripts/build_ssp.py): schema validity, its contents, and the
closed loop it describes run in libcosim and in fmpy's simulate_ssp (docs/ssp.md).

The reference for libcosim is the contract's Jacobi loop (docs/scenario-format.md) flown by a
quadsim session on the SSP's own FMUs with its .ssv values (`jacobi_loop`) at libcosim's
communication points; the final states agree to 1e-6 (in fact bit for bit). With the docs' clock
(t_k = k h) they are the same bits too: the FMUs compute on their own grid, so libcosim's
one-ulp changes of h do not reach the models (fmi-cs/src/clock.rs, docs/ssp.md). `fmpy_emulation` is not the contract's loop but the one fmpy's simulate_ssp runs
(no parameters unless given, every input connector starting at 0, time accumulated), written
here on fmpy's FMU2Slave: it reproduces simulate_ssp's table to 1e-12 and shows what its zero
start does.
"""

from __future__ import annotations

import json
import math
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

ROOT = Path(__file__).resolve().parent.parent

from quadsim.ssp import build as build_ssp  # noqa: E402
from quadsim.ssp import run as run_ssp  # noqa: E402
from quadsim.master import Session  # noqa: E402
from quadsim.system import default as default_system  # noqa: E402

SYSTEM = default_system()   # systems/quadrotor.json
P2C, C2P = SYSTEM.links("plant", "controller"), SYSTEM.links("controller", "plant")

SSP = ROOT / "dist" / "QuadrotorClosedLoop.ssp"
DURATION, STEP = 20.0, 0.001
N = int(round(DURATION / STEP))
STATE = ["x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot"]
TOL = 1e-6


# --- fixtures -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ssp(tmp_path_factory) -> Path:
    """The SSP built now from dist/*.fmu (into a temporary folder: dist/ is the lead's)."""
    for f in ("QuadrotorPlant.fmu", "QuadrotorController.fmu"):
        if not (ROOT / "dist" / f).is_file():
            pytest.fail(f"dist/{f} is missing: run scripts/build_fmus.sh first", pytrace=False)
    out = tmp_path_factory.mktemp("ssp") / "QuadrotorClosedLoop.ssp"
    return build_ssp.build(ROOT / "dist", out, check=True)


@pytest.fixture(scope="module")
def extracted(ssp, tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("ssp-extracted")
    with zipfile.ZipFile(ssp) as zf:
        zf.extractall(d)
    return d


@pytest.fixture(scope="module")
def libcosim_runs(ssp):
    pytest.importorskip("libcosimpy", reason="libcosimpy is in requirements.txt (# SSP)")
    run_ssp.set_log_level("error")
    return {p: run_ssp.run_libcosim(ssp, p, DURATION, STEP) for p in ("default", "table2")}


@pytest.fixture(scope="module")
def ssp_session(extracted):
    """One quadsim session on the SSP's FMUs for all the runs below (fmi2Reset between them)."""
    with Session({"plant": extracted / "resources" / "QuadrotorPlant.fmu",
                  "controller": extracted / "resources" / "QuadrotorController.fmu"}) as s:
        yield s


@pytest.fixture(scope="module")
def own_runs(ssp_session, extracted):
    return {p: jacobi_loop(ssp_session, extracted, p) for p in ("default", "table2")}


@pytest.fixture(scope="module")
def own_runs_scenario_clock(ssp_session, extracted):
    return {p: jacobi_loop(ssp_session, extracted, p, clock="scenario") for p in ("default", "table2")}


# --- our Jacobi loop (docs/scenario-format.md) ----------------------------------------------

class Fmu:
    def __init__(self, folder: Path, fmu_name: str, instance: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave
        path = folder / "resources" / fmu_name
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=instance)
        self.slave.instantiate()

    def vr(self, names):
        return [self.vars[n].valueReference for n in names]

    def set_values(self, values: dict):
        for name, v in values.items():
            var = self.vars[name]
            if var.type == "Real":
                self.slave.setReal([var.valueReference], [float(v)])
            elif var.type == "Boolean":
                self.slave.setBoolean([var.valueReference], [bool(v)])
            else:
                self.slave.setInteger([var.valueReference], [int(v)])

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def ssv(folder: Path, name: str) -> dict:
    return run_ssp.read_ssv_values(folder / "resources" / f"{name}.ssv")


def jacobi_loop(session, folder: Path, preset: str, duration=DURATION, step=STEP, t0=0.0,
                clock="libcosim"):
    """docs/scenario-format.md, algorithm jacobi, with the SSP's own .ssv values, at the
    communication points of `clock`: 'scenario' is the docs' t_k = t0 + k*step, h_k = step;
    'libcosim' is libcosim's clock, integer nanoseconds converted at each call (cosim/time.hpp),
    the scenario clock "nanoseconds": t_k = (t0_ns + k*h_ns) / 1e9, h_k = t_{k+1} - t_k, so h_k
    is 0.001 give or take one ulp of t_k.

    Returns {'plant.<state>': final value, ...} and the trajectory of x, y, z."""
    res = session.fly({"name": f"ssp_{preset}_{clock}", "duration": duration, "step": step,
                       "start_time": t0, "algorithm": "jacobi",
                       "clock": "nanoseconds" if clock == "libcosim" else "exact",
                       "plant": {"parameters": ssv(folder, "mission")},
                       "controller": {"parameters": ssv(folder, preset)}},
                      outputs=[f"plant.{s}" for s in STATE]
                      + [f"controller.ref_{a}" for a in "xyz"])
    assert res.ok, res.error
    final = {c: res.column(c)[-1] for c in res.columns[1:]}
    return final, res.data[:, 1:4]


def fmpy_emulation(folder: Path, plant_values=None, ctrl_values=None, duration=DURATION, step=STEP):
    """What fmpy 0.3.32's simulate_ssp does: setupExperiment(start) (no stop time), the given
    parameters, enter + exit initialization with nothing connected, every input connector 0 at
    the first step, then Jacobi; time accumulated (`time += step_size`), a row after each step
    labelled with the step's start time."""
    plant = Fmu(folder, "QuadrotorPlant.fmu", "plant")
    ctrl = Fmu(folder, "QuadrotorController.fmu", "controller")
    try:
        for f, vals in ((plant, plant_values), (ctrl, ctrl_values)):
            f.slave.setupExperiment(startTime=0.0)
            if vals:
                f.set_values(vals)
            f.slave.enterInitializationMode()
            f.slave.exitInitializationMode()
        p_out, c_in = plant.vr([a for a, _ in P2C]), ctrl.vr([b for _, b in P2C])
        c_out, p_in = ctrl.vr([a for a, _ in C2P]), plant.vr([b for _, b in C2P])
        to_ctrl, to_plant = [0.0] * len(c_in), [0.0] * len(p_in)
        xyz_vr = plant.vr(["x", "y", "z"])
        t, times, traj, thrust0 = 0.0, [], [], None
        while t < duration:
            plant.slave.setReal(p_in, to_plant)
            plant.slave.doStep(t, step)
            meas = plant.slave.getReal(p_out)
            if thrust0 is None:
                thrust0 = plant.slave.getReal(plant.vr(["U_p"]))[0]
            ctrl.slave.setReal(c_in, to_ctrl)
            ctrl.slave.doStep(t, step)
            to_ctrl, to_plant = meas, ctrl.slave.getReal(c_out)
            times.append(t)
            traj.append(plant.slave.getReal(xyz_vr))
            t += step
        return np.array(times), np.array(traj), thrust0
    finally:
        plant.free()
        ctrl.free()


def final_diff(a: dict, b: dict) -> float:
    return max(abs(a[k] - b[k]) for k in a)


# --- the package --------------------------------------------------------------------------

def test_schema_valid(ssp):
    assert build_ssp.validate_ssp(ssp) == []


def test_dist_ssp_valid_if_built():
    """dist/QuadrotorClosedLoop.ssp as packaged (when it was built) is valid too."""
    if not SSP.is_file():
        pytest.skip("dist/QuadrotorClosedLoop.ssp not built (python scripts/build_ssp.py)")
    assert build_ssp.validate_ssp(SSP) == []


def test_schema_rejects_a_broken_ssd(ssp):
    """The validation is real: a connection without endConnector and an ssv Real without
    value are errors."""
    with zipfile.ZipFile(ssp) as zf:
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        ssv_doc = etree.fromstring(zf.read("resources/table2.ssv"))
    conn = ssd.find(".//ssd:Connection", run_ssp.NS)
    del conn.attrib["endConnector"]
    assert build_ssp.validate(ssd, "SystemStructureDescription.xsd", "ssd")
    real = ssv_doc.find(".//ssv:Real", run_ssp.NS)
    del real.attrib["value"]
    assert build_ssp.validate(ssv_doc, "SystemStructureParameterValues.xsd", "ssv")


def test_contents(ssp):
    with zipfile.ZipFile(ssp) as zf:
        names = set(zf.namelist())
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        for fmu in ("QuadrotorPlant.fmu", "QuadrotorController.fmu"):
            assert zf.read(f"resources/{fmu}") == (ROOT / "dist" / fmu).read_bytes()
    sets = build_ssp.PRESETS
    assert names == ({"SystemStructure.ssd", "resources/QuadrotorPlant.fmu",
                      "resources/QuadrotorController.fmu", "resources/mission.ssv"}
                     | {f"resources/{p}.ssv" for p in sets} | {f"resources/plant/{p}.ssv" for p in sets})
    ns = run_ssp.NS
    comps = {c.get("name"): c for c in ssd.iterfind(".//ssd:Component", ns)}
    assert set(comps) == {"plant", "controller"}
    assert comps["plant"].get("source") == "resources/QuadrotorPlant.fmu"
    binding = {n: [b.get("source") for b in c.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", ns)]
               for n, c in comps.items()}
    # every set bound on both components; `default` first (libcosim) and last (SSP 1.0: all
    # bindings apply in order, a later one wins)
    order = sets + sets[:1]
    assert binding == {"plant": [f"resources/plant/{p}.ssv" for p in order],
                       "controller": [f"resources/{p}.ssv" for p in order]}
    assert run_ssp.parameter_sets(ssp) == {p: {"plant": f"resources/plant/{p}.ssv",
                                               "controller": f"resources/{p}.ssv"} for p in sets}
    conns = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in ssd.iterfind(".//ssd:Connection", ns)}
    want = ({("plant", a, "controller", b) for a, b in P2C}
            | {("controller", a, "plant", b) for a, b in C2P})
    assert conns == want
    de = ssd.find("ssd:DefaultExperiment", ns)
    assert (float(de.get("startTime")), float(de.get("stopTime"))) == (0.0, 120.0)
    assert run_ssp.read_experiment(ssp) == {"start": 0.0, "stop": 120.0, "step": 0.001}
    # units: every connector's unit is declared, with the FMU's base units
    units = {u.get("name") for u in ssd.iterfind("ssd:Units/ssc:Unit", ns)}
    used = {r.get("unit") for r in ssd.iterfind(".//ssd:Connector/ssc:Real", ns)}
    assert used <= units and {"m", "rad", "m/s", "rad/s", "N"} <= used


def test_parameter_sets_equal_presets(extracted):
    for p in ("default", "table2", "authors_code"):
        preset = json.loads((ROOT / "fmu-controller" / "presets" / f"{p}.json").read_text())
        assert ssv(extracted, p) == preset["parameters"], p
    for p in ("default", "table2", "authors_code"):
        assert ssv(extracted, f"plant/{p}") == ssv(extracted, "mission"), p
    mission = ssv(extracted, "mission")
    assert (mission["x0"], mission["y0"], mission["z0"]) == (0.0, 2.0, 0.0)
    assert mission["disturbances"] is True
    assert all(mission[k] == 0.0 for k in mission if k.endswith("0") and k[0] in "vpt")


def test_build_is_deterministic(ssp, tmp_path):
    again = build_ssp.build(ROOT / "dist", tmp_path / "again.ssp")
    assert again.read_bytes() == ssp.read_bytes()


# --- libcosim -----------------------------------------------------------------------------

@pytest.mark.parametrize("preset", ["default", "table2"])
def test_libcosim_applies_the_parameter_set(libcosim_runs, extracted, preset):
    run = libcosim_runs[preset]
    assert run.ok, run.error
    assert run.steps == N
    for name, value in ssv(extracted, preset).items():
        assert run.parameters[f"controller.{name}"] == value, name
    for name, value in ssv(extracted, "mission").items():
        if isinstance(value, float):
            assert run.parameters[f"plant.{name}"] == value, name


@pytest.mark.parametrize("preset", ["default", "table2"])
def test_libcosim_agrees_with_our_jacobi_loop(libcosim_runs, own_runs, preset):
    lc, (own, traj) = libcosim_runs[preset], own_runs[preset]
    diff = final_diff(own, lc.final)
    print(f"{preset}: max |libcosim - own Jacobi loop| over the final state = {diff:.3e}")
    assert diff < TOL
    # the whole trajectory, not just the end
    assert np.abs(lc.data[:, 1:4] - traj).max() < TOL
    # row 0 is the start: at rest on the ground at (0, 2, 0)
    assert list(lc.data[0, 1:4]) == [0.0, 2.0, 0.0]
    # and the flight is the paper's: on the helix after 20 s
    pos = [lc.final[f"plant.{a}"] for a in "xyz"]
    ref = [lc.final[f"controller.ref_{a}"] for a in "xyz"]
    assert math.dist(pos, ref) < 0.05


@pytest.mark.parametrize("preset", ["default", "table2"])
def test_libcosim_vs_scenario_clock(libcosim_runs, own_runs_scenario_clock, preset):
    """With the docs' clock (h = 0.001 exactly) instead of libcosim's (h = 0.001 +- 1 ulp) the
    flight is the same to the last bit: the FMUs take a step within 1e-10 of the previous one as
    that one (fmi-cs/src/clock.rs; before, the controller amplified the last bit of h to ~1e-4 m
    after 20 s). Documented in docs/ssp.md."""
    own, _ = own_runs_scenario_clock[preset]
    diff = final_diff(own, libcosim_runs[preset].final)
    print(f"{preset}: max |libcosim - own loop with t_k = k h, h = 0.001| = {diff:.3e}")
    assert diff == 0.0


def test_table2_differs_from_default(libcosim_runs):
    a, b = libcosim_runs["default"].final, libcosim_runs["table2"].final
    assert final_diff(a, b) > 1e-4


def test_quadsim_jacobi_agrees_if_available(own_runs_scenario_clock, libcosim_runs):
    """The project's fmpy master (python/quadsim) in Jacobi mode flies our loop's flight
    (same clock: t_k = k h) and so libcosim's within the clock sensitivity."""
    try:
        from quadsim import run_scenario
    except Exception as e:  # being written in parallel
        pytest.skip(f"python/quadsim not importable: {e}")
    scenario = {"name": "ssp_check", "duration": DURATION, "step": STEP, "algorithm": "jacobi",
                "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": True}},
                "controller": {"preset": "default"}}
    res = run_scenario(scenario, out_dir=None, progress=False, figures=False, csv=False)
    assert res.ok, res.error
    final = {f"plant.{s}": res.column(f"plant.{s}")[-1] for s in STATE}
    own, _ = own_runs_scenario_clock["default"]
    diff = max(abs(final[k] - own[k]) for k in final)
    diff_lc = max(abs(final[k] - libcosim_runs["default"].final[k]) for k in final)
    print(f"quadsim jacobi vs our loop (scenario clock): {diff:.3e}; vs libcosim: {diff_lc:.3e}")
    assert diff < TOL
    assert diff_lc == 0.0


@pytest.mark.parametrize("preset", ["default", "table2"])
def test_our_master_in_libcosims_clock_agrees_with_libcosim(libcosim_runs, preset):
    """Issue 4's criterion: libcosim and our master (python/quadsim) in the same algorithm
    (Jacobi) and on the same communication points (clock "nanoseconds") agree to 1e-6 on the
    final state of a 20 s run."""
    from quadsim import run_scenario
    scenario = {"name": f"ssp_clock_{preset}", "duration": DURATION, "step": STEP,
                "algorithm": "jacobi", "clock": "nanoseconds",
                "plant": {"parameters": {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": True}},
                "controller": {"preset": preset}}
    res = run_scenario(scenario, out_dir=None, progress=False, figures=False, csv=False)
    assert res.ok, res.error
    final = {f"plant.{s}": res.column(f"plant.{s}")[-1] for s in STATE}
    diff = max(abs(final[k] - libcosim_runs[preset].final[k]) for k in final)
    print(f"{preset}: max |quadsim (jacobi, nanoseconds clock) - libcosim| = {diff:.3e}")
    assert diff < TOL


# --- fmpy's simulate_ssp ------------------------------------------------------------------

@pytest.fixture(scope="module")
def fmpy_runs(ssp, tmp_path_factory):
    from fmpy.ssp.ssd import read_ssv
    d = tmp_path_factory.mktemp("fmpy")
    from fmpy.fmi1 import FMICallException
    t2 = run_ssp.ssp_variant(ssp, "table2", d / "table2.ssp")
    try:
        # table2 actually applied: the flight tumbles and the plant discards the step where
        # |theta| reaches pi/2; simulate_ssp raises, keeping nothing (the exception is the result)
        prefixed = run_ssp.run_fmpy(ssp, DURATION, STEP,
                                    parameter_set=run_ssp.prefixed_parameter_set(ssp, "table2"))
    except FMICallException as e:
        prefixed = e
    return {
        "default": run_ssp.run_fmpy(ssp, DURATION, STEP),
        "table2_bound": run_ssp.run_fmpy(t2, DURATION, STEP),
        "table2_raw": run_ssp.run_fmpy(t2, DURATION, STEP,
                                       parameter_set=read_ssv(str(t2), resource="resources/table2.ssv")),
        "table2_prefixed": prefixed,
    }


def test_fmpy_ignores_parameter_bindings(fmpy_runs):
    """Binding table2.ssv instead of default.ssv changes nothing in simulate_ssp, nor does
    passing the .ssv as read_ssv gives it (bare names; fmpy wants '<component>.<name>')."""
    a = fmpy_runs["default"]
    for key in ("table2_bound", "table2_raw"):
        b = fmpy_runs[key]
        assert all(np.array_equal(a[c], b[c]) for c in a.dtype.names), key
    # with the prefixed names the set is applied: that flight is another one (it even fails)
    assert not isinstance(fmpy_runs["table2_prefixed"], np.ndarray)


def test_fmpy_table_layout(fmpy_runs):
    """One row per step, none at t = 0 before the first step; each row's values are the
    outputs after the step but labelled with its start time; only connectors are columns."""
    r = fmpy_runs["default"]
    assert len(r) == N
    assert r["time"][0] == 0.0
    assert r["plant.omega1"][0] != 0.0   # already the controller's command after its step 1
    assert abs(r["time"][-1] - (DURATION - STEP)) < 1e-9
    assert "plant.x" in r.dtype.names and "controller.ref_x" in r.dtype.names
    assert "controller.p_phi" not in r.dtype.names


def test_fmpy_starts_connections_at_zero(fmpy_runs, extracted, libcosim_runs):
    """simulate_ssp == our loop with every input connector 0 at the first step: the plant
    flies its first step with omega1..4 = 0 (thrust 0, not the controller's first command nor
    the FMU's start value), the controller sees meas_y = 0 while the plant is at y = 2."""
    r = fmpy_runs["default"]
    times, traj, thrust0 = fmpy_emulation(extracted)
    assert thrust0 == 0.0 and r["plant.U_p"][0] == 0.0
    assert np.array_equal(times, r["time"])
    xyz = np.column_stack([r["plant.x"], r["plant.y"], r["plant.z"]])
    assert np.abs(xyz - traj).max() < 1e-12
    # the flight with the default gains still works (close to libcosim's), but is not the same
    lc = libcosim_runs["default"].final
    fin = {a: r[f"plant.{a}"][-1] for a in "xyz"}
    d = max(abs(fin[a] - lc[f"plant.{a}"]) for a in "xyz")
    print(f"fmpy simulate_ssp (default, bindings ignored) vs libcosim at 20 s: {d:.3e} m")
    assert 1e-6 < d < 1e-2


def test_fmpy_zero_start_with_table2_gains(fmpy_runs, extracted, libcosim_runs):
    """With table2's gains applied (prefixed parameter_set), fmpy's zero start is not harmless:
    the controller's first step sees meas_y = 0 with the plant at y = 2, saturates the rotors
    and the quadrotor tumbles; the plant discards the step where |theta| reaches pi/2 (its
    validity limit max_pitch) and simulate_ssp stops with fmi2Discard. Our emulation of
    simulate_ssp's loop fails the same way, and libcosim flies table2 onto the helix."""
    from fmpy.fmi1 import FMICallException
    r = fmpy_runs["table2_prefixed"]
    assert isinstance(r, FMICallException), "simulate_ssp flew table2 with a zero start"
    assert r.status == 2 and "fmi2DoStep" in str(r)
    with pytest.raises(FMICallException) as e:
        fmpy_emulation(extracted, ssv(extracted, "mission"), ssv(extracted, "table2"))
    assert e.value.status == 2
    lc = libcosim_runs["table2"].final
    ref = [lc[f"controller.ref_{a}"] for a in "xyz"]
    d = max(abs(lc[f"plant.{a}"] - ref[k]) for k, a in enumerate("xyz"))
    print(f"libcosim table2 at 20 s: {d:.3e} m from the reference")
    assert d < 0.2


# --- scripts/run_ssp.py as a user runs it ---------------------------------------------------

def _cli(*args, timeout=300):
    import subprocess
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "run_ssp.py"), *args],
                          capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("preset", ["default", "table2", "authors_code"])
def test_run_ssp_fmpy_report_for_every_set(ssp, tmp_path, preset):
    """`run_ssp.py --fmpy --parameter-set <set>` ends with its report for every set of the SSP,
    never a traceback: with table2 fmpy's zero start tumbles the flight (fmi2Discard), which is
    reported as a line of the report."""
    r = _cli("--ssp", str(ssp), "--fmpy", "--parameter-set", preset, "--duration", "2",
             "--csv", str(tmp_path / "t.csv"))
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr + r.stdout
    assert "final state at t = 2 s" in r.stdout
    assert "parameter_set with 'controller.'/'plant.' names" in r.stdout
    if preset == "table2":
        assert "simulate_ssp stopped: fmi2DoStep failed with status 2 (discard)" in r.stdout


def test_run_ssp_unknown_set_lists_the_sets(ssp):
    r = _cli("--ssp", str(ssp), "--fmpy", "--parameter-set", "nope", timeout=60)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "no parameter set 'nope'" in lines[0]
    assert "its sets: default, table2, authors_code" in lines[0]
    r = _cli("--ssp", str(ssp), "--parameter-set", str(ssp.parent / "missing.ssv"), timeout=60)
    assert r.returncode == 2 and "no such .ssv file" in r.stderr and "Traceback" not in r.stderr


# --- the three-component SSP: dist/QuadrotorClosedLoopWind.ssp from systems/quadrotor_wind.json

WIND_SYSTEM = ROOT / "systems" / "quadrotor_wind.json"
MISSION = {"x0": 0.0, "y0": 2.0, "z0": 0.0, "disturbances": True}


@pytest.fixture(scope="module")
def wind_ssp(tmp_path_factory) -> Path:
    if not (ROOT / "dist" / "QuadrotorWind.fmu").is_file():
        pytest.fail("dist/QuadrotorWind.fmu is missing: run scripts/build_fmus.sh first", pytrace=False)
    out = tmp_path_factory.mktemp("ssp-wind") / "QuadrotorClosedLoopWind.ssp"
    return build_ssp.build(ROOT / "dist", out, check=True, system=WIND_SYSTEM)


def test_default_ssp_is_the_system_description_of_quadrotor_json(ssp, tmp_path):
    """Built from systems/quadrotor.json (the default), the SSP is byte for byte the one the
    build made before the system descriptions (the same entries, the same SSD)."""
    again = build_ssp.build(ROOT / "dist", tmp_path / "x.ssp", system=ROOT / "systems" / "quadrotor.json")
    assert again.read_bytes() == ssp.read_bytes()
    assert build_ssp.ssp_file_name(default_system()) == "QuadrotorClosedLoop.ssp"


def test_wind_ssp_contents(wind_ssp, tmp_path):
    from quadsim import system as systems
    w = systems.load(WIND_SYSTEM)
    assert wind_ssp.name == build_ssp.ssp_file_name(w) == "QuadrotorClosedLoopWind.ssp"
    assert build_ssp.validate_ssp(wind_ssp) == []
    with zipfile.ZipFile(wind_ssp) as zf:
        names = set(zf.namelist())
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        for fmu in ("QuadrotorWind.fmu", "QuadrotorPlant.fmu", "QuadrotorController.fmu"):
            assert zf.read(f"resources/{fmu}") == (ROOT / "dist" / fmu).read_bytes()
    sets = build_ssp.PRESETS
    assert names == ({"SystemStructure.ssd", "resources/mission.ssv"}
                     | {f"resources/{m}.fmu" for m in ("QuadrotorWind", "QuadrotorPlant",
                                                       "QuadrotorController")}
                     | {f"resources/{p}.ssv" for p in sets} | {f"resources/plant/{p}.ssv" for p in sets}
                     | {f"resources/wind/{p}.ssv" for p in sets})
    ns = run_ssp.NS
    assert ssd.get("name") == "QuadrotorClosedLoopWind"
    comps = [c.get("name") for c in ssd.iterfind(".//ssd:Component", ns)]
    assert comps == [c.name for c in w.components] == ["plant", "wind", "controller"]
    conns = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in ssd.iterfind(".//ssd:Connection", ns)]
    assert conns == [(a, x, b, y) for (a, x), (b, y) in w.connections]
    assert run_ssp.parameter_sets(wind_ssp) == {
        p: {"wind": f"resources/wind/{p}.ssv", "plant": f"resources/plant/{p}.ssv",
            "controller": f"resources/{p}.ssv"} for p in sets}
    with zipfile.ZipFile(wind_ssp) as zf:
        for p in sets:
            assert run_ssp.read_ssv_values(zf.read(f"resources/wind/{p}.ssv")) == build_ssp.WIND
    again = build_ssp.build(ROOT / "dist", tmp_path / "again.ssp", system=WIND_SYSTEM)
    assert again.read_bytes() == wind_ssp.read_bytes()


def test_build_ssp_command_builds_the_wind_ssp(tmp_path):
    import subprocess
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "build_ssp.py"), "--system",
                        "systems/quadrotor_wind.json", "--out", str(tmp_path / "w.ssp")],
                       capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert r.returncode == 0, r.stderr
    assert build_ssp.validate_ssp(tmp_path / "w.ssp") == []
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "build_ssp.py"), "--system",
                        str(tmp_path / "none.json")], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "Traceback" not in r.stderr and "does not exist" in r.stderr


def _wind_session_flight(wind, algorithm="jacobi", clock="exact", duration=DURATION,
                         system=WIND_SYSTEM):
    with Session(system=system) as s:
        res = s.fly({"name": "wind_ssp", "duration": duration, "step": STEP, "algorithm": algorithm,
                     "clock": clock, "wind": {"parameters": wind},
                     "plant": {"parameters": MISSION}, "controller": {"preset": "default"}})
    assert res.ok, res.error
    return res


def fmpy_emulation_n(ssp: Path, duration=DURATION, step=STEP):
    """simulate_ssp's loop (fmpy 0.3.32, read from its source) over every component of the
    SSD, in its order: no parameters, enter and exit initialization with nothing connected,
    every input connector 0 at the first step; each step every component sets its input
    connectors, steps and reads its output connectors, then the connections copy; time
    accumulated. Returns the plant's x, y, z after each step."""
    with zipfile.ZipFile(ssp) as zf:
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
    ns = run_ssp.NS
    with tempfile.TemporaryDirectory() as d:
        with zipfile.ZipFile(ssp) as zf:
            zf.extractall(d)
        comps = []
        for c in ssd.iterfind(".//ssd:Component", ns):
            f = Fmu(Path(d), Path(c.get("source")).name, c.get("name"))
            conns = [(k.get("name"), k.get("kind")) for k in c.iterfind("ssd:Connectors/ssd:Connector", ns)]
            comps.append((c.get("name"), f, conns))
        links = [((c.get("startElement"), c.get("startConnector")), (c.get("endElement"), c.get("endConnector")))
                 for c in ssd.iterfind(".//ssd:Connection", ns)]
        value = {(n, k): 0.0 for n, _, conns in comps for k, _ in conns}
        try:
            for _, f, _ in comps:
                f.slave.setupExperiment(startTime=0.0)
                f.slave.enterInitializationMode()
                f.slave.exitInitializationMode()
            plant = next(f for n, f, _ in comps if n == "plant")
            t, traj = 0.0, []
            while t < duration:
                for n, f, conns in comps:
                    ins = [k for k, kind in conns if kind == "input"]
                    outs = [k for k, kind in conns if kind == "output"]
                    f.slave.setReal(f.vr(ins), [value[(n, k)] for k in ins])
                    f.slave.doStep(t, step)
                    for k, x in zip(outs, f.slave.getReal(f.vr(outs))):
                        value[(n, k)] = x
                for a, b in links:
                    value[b] = value[a]
                traj.append(plant.slave.getReal(plant.vr(["x", "y", "z"])))
                t += step
        finally:
            for _, f, _ in comps:
                f.free()
    return np.array(traj)


@pytest.fixture(scope="module")
def wind_simulate_ssp(wind_ssp):
    return run_ssp.run_fmpy(wind_ssp, DURATION, STEP)


def test_simulate_ssp_flies_the_three_component_system(wind_simulate_ssp, wind_ssp):
    """fmpy's simulate_ssp flies the three-component SSP (the bindings ignored: the FMUs' start
    values, the wind's moderate turbulence on a mean wind of 0) and is the system's loop as
    simulate_ssp runs it, to 1e-12: its zero start over the SSD's components and connections
    (fmpy_emulation_n)."""
    r = wind_simulate_ssp
    assert len(r) == N and "wind.wind_x" in r.dtype.names and "plant.wind_x" in r.dtype.names
    # a row holds the connectors after the step and the copy along the connections: the
    # plant's wind inputs are the wind's outputs, the wind's altitude the plant's z
    assert np.array_equal(r["plant.wind_x"], r["wind.wind_x"])
    assert np.array_equal(r["wind.z"], r["plant.z"])
    assert r["wind.wind_x"].std() > 0.1
    xyz = np.column_stack([r["plant.x"], r["plant.y"], r["plant.z"]])
    emu = fmpy_emulation_n(wind_ssp)
    d = np.abs(xyz - emu).max()
    print(f"simulate_ssp vs its loop over the three components: {d:.3e} m")
    assert d < 1e-12


def test_simulate_ssp_against_the_session_of_the_same_system(wind_simulate_ssp):
    """simulate_ssp's flight of the three-component SSP against quadsim's Session flying
    systems/quadrotor_wind.json with the same start values (the FMUs' own: simulate_ssp
    applies no binding), Jacobi. They are not the same loop: simulate_ssp starts every
    connection at 0 (the controller's first step sees the plant at y = 0 while it is at y = 2,
    the plant's first step flies omega = 0 and no wind), the docs' loop starts them from the
    FMUs' initial outputs. As in the two-FMU SSP the start is nearly forgotten after 20 s:
    measured here, and asserted to stay the size it is (docs/ssp.md)."""
    res = _wind_session_flight({})
    r = wind_simulate_ssp
    own = np.column_stack([res.column(f"plant.{a}")[1:] for a in "xyz"])
    fmpy_xyz = np.column_stack([r["plant.x"], r["plant.y"], r["plant.z"]])
    d = np.abs(own - fmpy_xyz)
    final, whole = d[-1].max(), d.max()
    print(f"simulate_ssp vs Session (wind system, Jacobi): final {final:.3e} m, "
          f"over the flight {whole:.3e} m (at t = {np.argmax(d.max(axis=1)) * STEP:.3f} s)")
    assert final < 1e-2
    assert whole > 1e-3   # the zero start: a transient, not a rounding difference


@pytest.mark.parametrize("turbulence, wind_first", [(False, False), (True, False), (True, True)])
def test_libcosim_flies_the_three_component_ssp_as_the_session(wind_ssp, tmp_path, turbulence,
                                                               wind_first):
    """libcosim flies the three-component SSP with the set `default` (the wind's 5 m/s mean wind
    toward +x, moderate turbulence; here also with turbulence off) and the fmpy Session flies
    systems/quadrotor_wind.json with the same values (Jacobi, libcosim's clock). Turbulence off:
    the same flight, bit for bit, over the whole 20 s; turbulence on: the same bits too, since the
    plant comes before the wind in the system's order (its z reaches the wind in initialization,
    as libcosim copies it). With the wind moved first, the wind's first outputs differ (the
    docs' loop reads the wind with its z still at its start value 10 m) and the flights stay
    within 1e-3 m (Jacobi steps the same in any order)."""
    pytest.importorskip("libcosimpy", reason="libcosimpy is in requirements.txt (# SSP)")
    run_ssp.set_log_level("error")
    ssp_file = wind_ssp
    wind = dict(build_ssp.WIND)
    if not turbulence:
        wind["turbulence"] = False
        ssp_file = tmp_path / "calm.ssp"
        with zipfile.ZipFile(wind_ssp) as zin, zipfile.ZipFile(ssp_file, "w", zipfile.ZIP_DEFLATED) as zout:
            for n in zin.namelist():
                data = zin.read(n)
                if n.startswith("resources/wind/"):
                    doc = etree.fromstring(data)
                    for p in doc.iterfind(".//ssv:Parameter", run_ssp.NS):
                        if p.get("name") == "turbulence":
                            p.find("ssv:Boolean", run_ssp.NS).set("value", "false")
                    data = etree.tostring(doc, xml_declaration=True, encoding="UTF-8")
                zout.writestr(n, data)
    lc = run_ssp.run_libcosim(ssp_file, "default", DURATION, STEP)
    assert lc.ok, lc.error
    system = WIND_SYSTEM
    if wind_first:
        d = json.loads(WIND_SYSTEM.read_text())
        assert [c["name"] for c in d["components"]] == ["plant", "wind", "controller"]
        d["components"] = [d["components"][1], d["components"][0], d["components"][2]]
        system = tmp_path / "wind_first.json"
        system.write_text(json.dumps(d))
    res = _wind_session_flight(wind, clock="nanoseconds", system=system)
    own = res.data[:, [res.columns.index(f"plant.{a}") for a in "xyz"]]
    whole = np.abs(own - lc.data[:, 1:4]).max()
    final = max(abs(res.column(k)[-1] - lc.final[k]) for k in lc.final
                if k.startswith("plant.") and k in res.columns)
    print(f"libcosim vs Session (wind system{', wind first' if wind_first else ''}, turbulence "
          f"{'on' if turbulence else 'off'}): final {final:.3e}, over the flight {whole:.3e} m")
    if turbulence and wind_first:
        assert 0.0 < whole < 1e-3
    else:
        assert whole == 0.0 and final == 0.0
