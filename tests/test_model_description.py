"""The packed plant FMU is a valid FMI 2.0 co-simulation FMU and honours docs/interface.md."""

from __future__ import annotations

import math
import re
import zipfile

import pytest

# docs/interface.md's plant table: name -> (causality, type, unit or None when the note gives none).
# Units as written in the note; compared after normalization (see _norm), so "N m" == "N.m".
_IN, _OUT, _PAR = "input", "output", "parameter"
EXPECTED = {}
for n in ("omega1", "omega2", "omega3", "omega4"):
    EXPECTED[n] = (_IN, "Real", "rad/s")
for n in ("d_ext_x", "d_ext_y", "d_ext_z"):
    EXPECTED[n] = (_IN, "Real", "m/s2")
for n in ("d_ext_phi", "d_ext_theta", "d_ext_psi"):
    EXPECTED[n] = (_IN, "Real", "rad/s2")
for n, u in (("x", "m"), ("y", "m"), ("z", "m"), ("vx", "m/s"), ("vy", "m/s"), ("vz", "m/s"),
             ("phi", "rad"), ("theta", "rad"), ("psi", "rad"),
             ("phi_dot", "rad/s"), ("theta_dot", "rad/s"), ("psi_dot", "rad/s")):
    EXPECTED[n] = (_OUT, "Real", u)
for n, u in (("meas_x", "m"), ("meas_y", "m"), ("meas_z", "m"),
             ("meas_phi", "rad"), ("meas_theta", "rad"), ("meas_psi", "rad")):
    EXPECTED[n] = (_OUT, "Real", u)
for n in ("d_x", "d_y", "d_z"):
    EXPECTED[n] = (_OUT, "Real", "m/s2")
for n in ("d_phi", "d_theta", "d_psi"):
    EXPECTED[n] = (_OUT, "Real", "rad/s2")
for n, u in (("U_p", "N"), ("U_phi", "N"), ("U_theta", "N"), ("U_psi", "N m"),
             ("Omega_r", "rad/s")):
    EXPECTED[n] = (_OUT, "Real", u)
for i in range(1, 5):
    EXPECTED[f"f{i}"] = (_OUT, "Real", "N")
    EXPECTED[f"tau{i}"] = (_OUT, "Real", "N m")
# Table 1 ("SI"; the units are the ones docs/model.md gives the values in)
for n, u in (("mass", "kg"), ("arm_length", "m"), ("thrust_coeff", "N s^2"),
             ("torque_coeff", "N m s^2"), ("rotor_inertia", "kg m^2"), ("Ix", "kg m^2"),
             ("Iy", "kg m^2"), ("Iz", "kg m^2"), ("Ax", "kg/s"), ("Ay", "kg/s"),
             ("Az", "kg/s"), ("g", "m/s2")):
    EXPECTED[n] = (_PAR, "Real", u)
for n, u in (("x0", "m"), ("y0", "m"), ("z0", "m"), ("phi0", "rad"), ("theta0", "rad"),
             ("psi0", "rad")):
    EXPECTED[n] = (_PAR, "Real", u)
EXPECTED["disturbances"] = (_PAR, "Boolean", None)
for n in ("dist_gain_x", "dist_gain_y", "dist_gain_z", "dist_gain_phi", "dist_gain_theta",
          "dist_gain_psi"):
    EXPECTED[n] = (_PAR, "Real", "-")   # dimensionless: no unit, or "1"
EXPECTED["disturbance_seed"] = (_PAR, "Integer", None)
EXPECTED["noise_std_pos"] = (_PAR, "Real", "m")
EXPECTED["noise_std_att"] = (_PAR, "Real", "rad")
EXPECTED["noise_seed"] = (_PAR, "Integer", None)
EXPECTED["omega_max"] = (_PAR, "Real", "rad/s")
EXPECTED["ground_contact"] = (_PAR, "Boolean", None)
EXPECTED["max_internal_step"] = (_PAR, "Real", "s")
# (added) real actuators and sensors
for i in range(1, 5):
    EXPECTED[f"omega{i}_applied"] = (_OUT, "Real", "rad/s")
EXPECTED["motor_tau"] = (_PAR, "Real", "s")
EXPECTED["sensor_delay_samples"] = (_PAR, "Integer", None)

# The six initial rates: docs/interface.md does not name them; these are the plant's names.
INITIAL_RATES = {"vx0": "m/s", "vy0": "m/s", "vz0": "m/s", "phi_dot0": "rad/s",
                 "theta_dot0": "rad/s", "psi_dot0": "rad/s"}


def _norm(unit: str) -> str:
    """'N m s^2', 'N.m.s2' and 'N*m*s2' all become 'Nms2'."""
    return re.sub(r"[\s.*^\u00b7]", "", unit)


def test_validate_fmu_reports_no_problems(plant_fmu):
    from fmpy.validation import validate_fmu
    problems = validate_fmu(str(plant_fmu))
    assert problems == [], "fmpy.validation.validate_fmu found problems:\n" + "\n".join(problems)


def test_archive_layout(plant_fmu):
    with zipfile.ZipFile(plant_fmu) as zf:
        names = set(zf.namelist())
    for required in ("modelDescription.xml", "binaries/linux64/QuadrotorPlant.so",
                     "documentation/index.html"):
        assert required in names, f"{required} missing from {plant_fmu.name}: {sorted(names)}"


def test_model_description_header(plant_md):
    md = plant_md
    assert md.fmiVersion == "2.0"
    assert md.coSimulation is not None, "no CoSimulation element"
    assert md.coSimulation.modelIdentifier == "QuadrotorPlant"
    # the plant is also a Model Exchange FMU (docs/model-exchange.md), of the same binary
    assert md.modelExchange is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    assert md.coSimulation.canGetAndSetFMUstate, "canGetAndSetFMUstate must be true"
    assert md.coSimulation.canSerializeFMUstate, "canSerializeFMUstate must be true"
    assert md.guid


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_interface_variable(plant_md, name):
    variables = {v.name: v for v in plant_md.modelVariables}
    assert name in variables, f"docs/interface.md variable {name!r} is missing from the FMU"
    v = variables[name]
    causality, typ, unit = EXPECTED[name]
    assert v.causality == causality, f"{name}: causality {v.causality}, docs/interface.md says {causality}"
    assert v.type == typ, f"{name}: type {v.type}, expected {typ}"
    assert v.description, f"{name} has no description"
    if unit == "-":
        assert v.unit in (None, "", "1"), f"{name} is dimensionless but has unit {v.unit!r}"
        return
    if typ == "Real":
        assert v.unit, f"{name} has no unit"
    if unit is not None:
        assert _norm(v.unit) == _norm(unit), f"{name}: unit {v.unit!r}, docs/interface.md and docs/model.md give {unit!r}"


def test_initial_rate_parameters(plant_md):
    variables = {v.name: v for v in plant_md.modelVariables}
    for name, unit in INITIAL_RATES.items():
        assert name in variables, f"initial-rate parameter {name!r} missing"
        assert variables[name].causality == "parameter"
        assert _norm(variables[name].unit or "") == _norm(unit)


def test_every_variable_has_description_and_every_real_a_unit(plant_md):
    dimensionless = {n for n, (_, _, u) in EXPECTED.items() if u == "-"}
    no_desc = [v.name for v in plant_md.modelVariables if not v.description]
    # event_ground is z in flight and an acceleration on the ground: only its sign matters
    no_unit = [v.name for v in plant_md.modelVariables
               if v.type == "Real" and not v.unit and v.name not in dimensionless
               and v.name != "event_ground"]
    assert not no_desc, f"variables without a description: {no_desc}"
    assert not no_unit, f"Real variables without a unit: {no_unit}"


def test_defaults(plant_md, plant_defaults):
    d = plant_defaults
    table1 = dict(mass=0.650, arm_length=0.235, thrust_coeff=2.980e-6, torque_coeff=7.5e-7,
                  rotor_inertia=3.357e-5, Ix=7.5e-3, Iy=7.5e-3, Iz=1.3e-3, Ax=0.25, Ay=0.25,
                  Az=0.25, g=9.81)
    for k, val in table1.items():
        assert d[k] == pytest.approx(val, rel=1e-15), k
    hover = math.sqrt(d["mass"] * d["g"] / (4 * d["thrust_coeff"]))
    for i in range(1, 5):
        assert d[f"omega{i}"] == pytest.approx(hover, rel=1e-12), "omega start is not the hover speed"
    for n in ("d_ext_x", "d_ext_y", "d_ext_z", "d_ext_phi", "d_ext_theta", "d_ext_psi"):
        assert d[n] == 0.0
    assert d["disturbances"] is True
    assert d["ground_contact"] is True
    assert d["noise_std_pos"] == 0.0 and d["noise_std_att"] == 0.0
    for n in ("dist_gain_x", "dist_gain_y", "dist_gain_z", "dist_gain_phi", "dist_gain_theta",
              "dist_gain_psi"):
        assert d[n] == 1.0
