"""Every master that steps at 1 ms gets the same bits (the FMUs' own clock, fmi-cs/src/clock.rs).

Masters compute the same grid differently: PyFMI, Ecos and the FMU Compliance Checker add
``h = 1e-3`` to ``t`` ("accumulated"), fmpy's ``simulate_fmu`` and fmusim take ``t_k = k h`` and
``h_k = t_{k+1} - t_k`` ("difference"), libcosim counts integer nanoseconds. Their points and
steps differ in the last bits; the FMUs compute on their own grid, so every output is the same
double in all of them. The checks drive each FMU alone (fmpy's own ``simulate_fmu`` against a
hand loop of each clock) and fly the closed loop on every clock of both engines.
"""

from __future__ import annotations

import copy
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

import quadsim.scenario as sc
from quadsim.master import Session
from quadsim.native import NativeSession

ROOT = Path(__file__).resolve().parents[1]
DIST = ROOT / "dist"
H = 1e-3


def _outputs(md):
    return [v for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def _hand_loop(fmu: Path, clock: str, n: int, start: dict):
    """Drive one FMU alone for n steps of 1 ms on the given clock; the outputs after each step."""
    md = read_model_description(fmu)
    unzipdir = extract(fmu)
    try:
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="clock")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        by_name = {v.name: v for v in md.modelVariables}
        for name, value in start.items():
            s.setReal([by_name[name].valueReference], [value])
        s.enterInitializationMode()
        s.exitInitializationMode()
        vrs = [v.valueReference for v in _outputs(md)]
        rows = [s.getReal(vrs)]
        t = 0.0
        for k in range(n):
            if clock == "exact":
                t, h = k * H, H
            elif clock == "accumulated":
                h = H
            else:  # difference
                t, h = k * H, (k + 1) * H - k * H
            s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            if clock == "accumulated":
                t += h
            rows.append(s.getReal(vrs))
        s.terminate()
        s.freeInstance()
        return np.array(rows)
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)


# the plant lifting off under a constant hover-plus command; the controller on the paper's helix
# from its start values (open loop: the first place the clock round-off showed, in its noise
# estimate and high-gain observer)
ALONE = {
    "QuadrotorPlant": (2.0, {"omega1": 240.0, "omega2": 241.0, "omega3": 240.0, "omega4": 239.5}),
    "QuadrotorController": (2.0, {"meas_z": 0.05, "meas_phi": 0.01}),
}


@pytest.mark.parametrize("model", list(ALONE))
def test_one_fmu_alone_is_the_same_on_every_clock(model):
    fmu = DIST / f"{model}.fmu"
    duration, start = ALONE[model]
    n = round(duration / H)
    exact = _hand_loop(fmu, "exact", n, start)
    assert np.isfinite(exact).all()
    # the run must move: a constant output would pass any comparison
    assert np.ptp(exact, axis=0).max() > 1e-3
    for clock in ("accumulated", "difference"):
        other = _hand_loop(fmu, clock, n, start)
        assert other.tobytes() == exact.tobytes(), f"{model}: the {clock} clock differs"
    # fmpy's own simulate_fmu (the difference clock, its own start-up sequence)
    md = read_model_description(fmu)
    names = [v.name for v in _outputs(md)]
    res = simulate_fmu(str(fmu), start_time=0.0, stop_time=duration, step_size=H,
                       output_interval=H, output=names, start_values=start,
                       fmi_type="CoSimulation")
    got = np.column_stack([res[name] for name in names])
    assert got.shape == exact.shape
    assert got.tobytes() == exact.tobytes(), f"{model}: fmpy's simulate_fmu differs"


def _fly_columns(engine, clock, duration, file="paper_mission.json"):
    s = sc.load_scenario(sc.SCENARIOS / file, check=False)
    s.update(clock=clock, duration=duration)
    s = sc.load_scenario(s, check=False)
    r = engine.fly(copy.deepcopy(s))
    assert r.ok, r.error
    return r


@pytest.fixture(scope="module")
def engines():
    native = NativeSession()   # (systems/quadrotor.json, the FMUs of dist/)
    py = Session()
    yield native, py
    native.close()
    py.close()


def _same_outputs(a, b, what):
    """Every FMU output column bit for bit; the time column (the master's own points) to 1e-9."""
    assert a.columns == b.columns and a.columns[0] == "time"
    assert a.data.shape == b.data.shape
    assert np.abs(a.data[:, 0] - b.data[:, 0]).max() <= 1e-9 * max(1.0, a.data[-1, 0])
    assert a.data[:, 1:].tobytes() == b.data[:, 1:].tobytes(), what
    assert a.summary["rmse"] == b.summary["rmse"], what


def test_paper_mission_120s_same_bits_on_every_clock_native(engines):
    native, _ = engines
    exact = _fly_columns(native, "exact", 120.0)
    assert exact.data.shape[0] == 120001
    for clock in ("accumulated", "nanoseconds"):
        other = _fly_columns(native, clock, 120.0)
        _same_outputs(exact, other, f"native engine, {clock} clock")
    # the accumulated clock's points really differ from the exact ones
    assert (other.data[:, 0] != exact.data[:, 0]).any()


@pytest.mark.parametrize("file", ["paper_mission.json", "figure_eight.json"])
def test_every_clock_same_bits_fmpy_engine(engines, file):
    _, py = engines
    exact = _fly_columns(py, "exact", 10.0, file)
    for clock in ("accumulated", "nanoseconds"):
        _same_outputs(exact, _fly_columns(py, clock, 10.0, file), f"fmpy engine, {clock} clock")
