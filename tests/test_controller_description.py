"""The packed controller FMU (when its modelDescription is checked in): valid, and the names of
docs/interface.md's controller table are there with the causality it gives."""

from __future__ import annotations

import pytest

from conftest import DIST, ROOT

FMU = DIST / "QuadrotorController.fmu"
CHANNELS = ("phi", "theta", "psi", "x", "y", "z")

INPUTS = ("meas_x meas_y meas_z meas_phi meas_theta meas_psi vx vy vz phi_dot theta_dot psi_dot "
          "x_ref y_ref z_ref psi_ref").split()
OUTPUTS = ("omega1 omega2 omega3 omega4 U_p U_phi U_theta U_psi U_x U_y U_z phi_des theta_des "
           "psi_des ref_x ref_y ref_z x_hat vx_hat y_hat vy_hat z_hat vz_hat phi_hat phi_dot_hat "
           "theta_hat theta_dot_hat psi_hat psi_dot_hat d_hat_x d_hat_y d_hat_z d_hat_phi "
           "d_hat_theta d_hat_psi").split()
PARAMETERS = ["tau", "omega_min", "omega_max", "psi_helix"] + [
    f"{p}_{c}" for c in CHANNELS for p in ("p", "k", "beta1", "beta2", "eps", "m1", "m2", "lambda")]
BOOLEANS = ("use_disturbance_observer", "use_state_observer", "model_drag")
ENUMS = {"control_law": {"backstepping": 1, "pid": 2},
         "reference": {"paper_helix": 1, "external": 2, "hover": 3}}


@pytest.fixture(scope="module")
def controller_md():
    if not (ROOT / "modelDescription" / "QuadrotorController.xml").is_file():
        pytest.skip("QuadrotorController has no checked-in modelDescription yet")
    if not FMU.is_file():
        pytest.fail(f"{FMU.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first", pytrace=False)
    from fmpy import read_model_description
    return read_model_description(str(FMU), validate=True)


def test_controller_validates(controller_md):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(FMU))
    assert problems == [], "\n".join(problems)
    assert controller_md.coSimulation.modelIdentifier == "QuadrotorController"


def test_controller_interface_names(controller_md):
    v = {x.name: x for x in controller_md.modelVariables}
    missing = [n for n in INPUTS + OUTPUTS + PARAMETERS + list(BOOLEANS) + list(ENUMS) if n not in v]
    assert not missing, f"docs/interface.md names missing from QuadrotorController: {missing}"
    wrong = [(n, v[n].causality, c) for c, names in (("input", INPUTS), ("output", OUTPUTS),
                                                     ("parameter", PARAMETERS))
             for n in names if v[n].causality != c]
    assert not wrong, f"(name, causality, docs/interface.md's): {wrong}"
    for n in BOOLEANS:
        assert v[n].type == "Boolean" and v[n].causality == "parameter", n
    assert v["model_drag"].start in ("true", True)
    for n in ("omega1", "omega2", "omega3", "omega4"):
        assert v[n].unit and v[n].unit.replace(" ", "") == "rad/s", n


def test_controller_enumerations(controller_md):
    v = {x.name: x for x in controller_md.modelVariables}
    for name, items in ENUMS.items():
        var = v[name]
        assert var.type == "Enumeration", f"{name} is a {var.type}, docs/interface.md says Enumeration"
        got = {it.name: int(it.value) for it in var.declaredType.items}
        assert got == items, f"{name}: items {got}, docs/interface.md gives {items}"
