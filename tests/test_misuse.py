"""Calls the FMI 2.0 standard forbids: each returns fmi2Error and logs why.

Error messages must reach the logger even with loggingOn = fmi2False (FMI 2.0, 2.1.3: when a
function returns fmi2Error, "function logger was called in the FMU ... to show the prepared
information message"). The instances here are created with loggingOn = fmi2False.
"""

from __future__ import annotations

import ctypes
import math
from pathlib import Path

import pytest
from fmpy.fmi2 import fmi2Error, fmi2Real, fmi2ValueReference

from fmu_helpers import Slave, expect_error, STATUS

ROOT = Path(__file__).resolve().parent.parent
# Loggers handed to FMUs in this module (see the Model Exchange test)
_KEEP_ALIVE: list = []

W0 = math.sqrt(0.650 * 9.81 / (4 * 2.980e-6))


def _assert_error_logged(s: Slave, what: str):
    errors = s.logger.errors()
    assert errors, f"{what}: returned fmi2Error but logged no message (log: {s.logger})"
    assert all(m.message.strip() for m in errors), f"{what}: empty log message"


def _check(s, what, call, *args):
    s.logger.clear()
    status = expect_error(call, *args)
    assert status == fmi2Error, f"{what}: status {STATUS[status]}, expected Error"
    _assert_error_logged(s, what)
    return status


def test_do_step_before_initialization(plant):
    s = plant()
    _check(s, "fmi2DoStep right after fmi2Instantiate", s.fmu.doStep, 0.0, 1e-3)


def test_do_step_after_setup_but_before_initialization(plant):
    s = plant()
    s.fmu.setupExperiment(startTime=0.0)
    _check(s, "fmi2DoStep before fmi2EnterInitializationMode", s.fmu.doStep, 0.0, 1e-3)


def test_do_step_in_initialization_mode(plant):
    s = plant()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    _check(s, "fmi2DoStep in initialization mode", s.fmu.doStep, 0.0, 1e-3)


@pytest.mark.parametrize("when", ["instantiated", "step_mode"])
def test_set_an_output(plant, when):
    s = plant()
    if when == "step_mode":
        s.initialize(dict(disturbances=False, z0=1.0))
    _check(s, f"fmi2SetReal on output x ({when})", s.fmu.setReal, [s.vr("x")], [1.0])
    _check(s, f"fmi2SetReal on output d_phi ({when})", s.fmu.setReal, [s.vr("d_phi")], [0.0])


def test_set_fixed_parameter_after_initialization(plant):
    s = plant()
    s.initialize(dict(disturbances=False, z0=1.0))
    _check(s, "fmi2SetReal on fixed parameter mass in step mode", s.fmu.setReal, [s.vr("mass")], [1.0])


def test_set_fixed_boolean_and_integer_after_initialization(plant):
    s = plant()
    s.initialize(dict(disturbances=False, z0=1.0))
    _check(s, "fmi2SetBoolean on fixed parameter disturbances in step mode",
           s.fmu.setBoolean, [s.vr("disturbances")], [True])
    s2 = plant(instance_name="int")
    s2.initialize(dict(disturbances=False, z0=1.0))
    _check(s2, "fmi2SetInteger on fixed parameter disturbance_seed in step mode",
           s2.fmu.setInteger, [s2.vr("disturbance_seed")], [5])


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input(plant, value):
    s = plant()
    s.initialize(dict(disturbances=False, z0=1.0))
    _check(s, f"fmi2SetReal omega1 = {value}", s.fmu.setReal, [s.vr("omega1")], [value])


def test_nan_parameter_before_initialization(plant):
    s = plant()
    _check(s, "fmi2SetReal mass = NaN before initialization", s.fmu.setReal, [s.vr("mass")], [math.nan])


@pytest.mark.parametrize("op", ["getReal", "setReal"])
def test_unknown_value_reference(plant, plant_md, op):
    s = plant()
    s.initialize(dict(disturbances=False, z0=1.0))
    bad = max(v.valueReference for v in plant_md.modelVariables) + 1000
    if op == "getReal":
        _check(s, f"fmi2GetReal vr = {bad}", s.fmu.getReal, [bad])
    else:
        _check(s, f"fmi2SetReal vr = {bad}", s.fmu.setReal, [bad], [1.0])


def test_get_real_on_boolean_variable(plant):
    s = plant()
    s.initialize(dict(disturbances=False, z0=1.0))
    _check(s, "fmi2GetReal on Boolean disturbances", s.fmu.getReal, [s.vr("disturbances")])


def test_null_value_pointer(plant):
    s = plant()
    s.initialize(dict(disturbances=False, z0=1.0))
    vr = (fmi2ValueReference * 1)(s.vr("x"))
    s.logger.clear()
    status = s.fmu.dll.fmi2GetReal(s.fmu.component, vr, ctypes.c_size_t(1), ctypes.POINTER(fmi2Real)())
    assert status == fmi2Error, f"fmi2GetReal with value = NULL: status {status}"
    _assert_error_logged(s, "fmi2GetReal with value = NULL")


def test_wrong_guid_returns_null(plant_dir, plant_md):
    with pytest.raises(Exception, match="(?i)instantiate"):
        Slave(plant_dir, plant_md, instance_name="wrong_guid", guid="{00000000-0000-0000-0000-000000000000}")


def test_wrong_guid_is_logged(plant_dir, plant_md):
    """fmi2Instantiate returns NULL and says why through the logger it was given."""
    from fmu_helpers import Logger
    from fmpy.fmi2 import FMU2Slave
    lg = Logger()
    fmu = FMU2Slave(guid="{wrong}", unzipDirectory=plant_dir,
                    modelIdentifier=plant_md.coSimulation.modelIdentifier, instanceName="wrong")
    try:
        with pytest.raises(Exception):
            fmu.instantiate(callbacks=lg.callbacks, loggingOn=False)
    finally:
        fmu.freeLibrary()
    assert fmu.component is None
    assert lg.errors(), f"wrong GUID: no error logged ({lg})"
    assert any("guid" in m.message.lower() for m in lg.errors()), f"message does not mention the GUID: {lg}"


def test_model_exchange_is_refused_by_the_controller_and_offered_by_the_plant(plant_dir, plant_md):
    """The controller is co-simulation only: fmi2Instantiate(fmi2ModelExchange) returns NULL
    with the reason; the plant is also a Model Exchange FMU: an instance."""
    from fmpy import extract, read_model_description
    from fmu_helpers import Logger
    from fmpy.fmi2 import FMU2Slave
    ctrl = ROOT / "dist" / "QuadrotorController.fmu"
    cmd = read_model_description(str(ctrl))
    for md, d, offered in [(plant_md, plant_dir, True), (cmd, extract(str(ctrl)), False)]:
        lg = Logger()
        # fmpy's logger proxy keeps the last Python logger in one global slot: a Logger
        # collected while an FMU may still log through it would be called freed
        _KEEP_ALIVE.append(lg)
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=d,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="me")
        try:
            comp = fmu.fmi2Instantiate(b"me", 0, md.guid.encode(), b"file:///tmp",
                                       ctypes.byref(lg.callbacks), 0, 0)
            if offered:
                assert comp, f"the plant refused fmi2ModelExchange: {lg}"
                fmu.fmi2FreeInstance(comp)
            else:
                assert not comp, "the controller returned a Model Exchange instance"
                assert "supports co-simulation (fmi2CoSimulation = 1) only" in str(lg), str(lg)
        finally:
            fmu.freeLibrary()

