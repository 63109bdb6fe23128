"""The plant's partial derivatives in co-simulation: the Jacobian of its outputs with respect to
its inputs (fmi2GetDirectionalDerivative, fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative;
docs/interface.md "Jacobian").

Checked against central finite differences of the FMU's own outputs (set an input a little up and
down, read the outputs) at 1000 random input points per FMI version, and the non-zero pattern
against the dependencies declared in ModelStructure. The FMU computes them from the model's
equations, never by differences of its own.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException

from test_output_derivatives import FMUS, Plant

INPUTS = [f"omega{i}" for i in range(1, 5)] + [f"d_ext_{a}" for a in ("x", "y", "z", "phi", "theta", "psi")]
HOVER = 731.4


def _real_outputs(md):
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]


def _jacobian(p, unknowns, knowns):
    """The FMU's Jacobian, one column per unit seed (directional derivatives)."""
    u = [p.vr[n] for n in unknowns]
    cols = []
    for j in range(len(knowns)):
        seed = [0.0] * len(knowns)
        seed[j] = 1.0
        k = [p.vr[n] for n in knowns]
        cols.append(p.s.getDirectionalDerivative(u, k, seed))
    return np.array(cols).T


def _differences(p, unknowns, knowns, point):
    """Central differences of the outputs, each input moved by 1e-6 of its size (at least 1e-6)."""
    cols = []
    for name in knowns:
        x = point[name]
        d = 1e-6 * max(1.0, abs(x))
        p.set(**{name: x + d})
        up = p.get(unknowns)
        p.set(**{name: x - d})
        down = p.get(unknowns)
        p.set(**{name: x})
        cols.append((up - down) / (2 * d))
    return np.array(cols).T


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("motor_tau", [0.0, 0.05])
def test_jacobian_equals_central_differences_at_random_points(version, motor_tau):
    rng = np.random.default_rng(20261224)
    p = Plant(version)
    try:
        p.init(booleans={"ground_contact": False}, z0=1.0, motor_tau=motor_tau)
        outputs = _real_outputs(p.md)
        omega_max = float(p.start["omega_max"])
        worst, nonzero = 0.0, np.zeros((len(outputs), len(INPUTS)), dtype=bool)
        points = 1000 if motor_tau == 0.0 else 100
        for k in range(points):
            # a random point: rotor commands inside (0, omega_max), disturbance inputs of +-5
            point = {f"omega{i}": rng.uniform(0.05, 0.95) * omega_max for i in range(1, 5)}
            point.update({n: rng.uniform(-5, 5) for n in INPUTS[4:]})
            p.set(**point)
            if k % 100 == 0:
                p.step()    # move the state and the time now and then
            J = _jacobian(p, outputs, INPUTS)
            F = _differences(p, outputs, INPUTS, point)
            scale = np.maximum(np.abs(J), np.abs(F))
            err = np.abs(J - F) / np.maximum(scale, 1e-9)
            err[scale < 1e-12] = 0.0
            worst = max(worst, err.max())
            nonzero |= J != 0
            assert np.array_equal(J == 0, np.abs(F) < 1e-9), "zero pattern differs"
        assert worst < 1e-6, f"largest relative difference {worst:.2e}"
        # the declared dependencies on inputs (ModelStructure; the ones on continuous states
        # are Model Exchange's, tests/test_model_exchange.py) are the Jacobian's pattern
        md = read_model_description(FMUS[version])
        declared = np.zeros_like(nonzero)
        for o in md.outputs:
            if o.variable.name in outputs:
                for d in o.dependencies or []:
                    if d.causality == "input":
                        declared[outputs.index(o.variable.name), INPUTS.index(d.name)] = True
        if motor_tau == 0.0:
            assert np.array_equal(nonzero, declared), [
                (outputs[i], INPUTS[j], bool(declared[i, j]))
                for i, j in zip(*np.nonzero(nonzero != declared))]
        else:
            # with the rotors' lag the commands reach the outputs only through a step
            assert not nonzero[:, :4].any() and np.array_equal(nonzero[:, 4:], declared[:, 4:])
    finally:
        p.close()


def test_a_clamped_command_has_no_slope():
    p = Plant("2.0")
    try:
        p.init(booleans={"ground_contact": False}, z0=1.0)
        omega_max = float(p.start["omega_max"])
        p.set(omega1=omega_max + 50.0, omega2=HOVER, omega3=HOVER, omega4=HOVER)
        J = _jacobian(p, ["U_p", "f1", "omega1_applied", "f2"], ["omega1", "omega2"])
        assert J[:, 0].tolist() == [0.0, 0.0, 0.0, 0.0]
        b = float(p.start["thrust_coeff"])
        assert J[0, 1] == pytest.approx(2 * b * HOVER, rel=1e-15)
        assert J[3, 1] == pytest.approx(2 * b * HOVER, rel=1e-15)
    finally:
        p.close()


def test_directional_is_the_jacobian_times_the_seed_and_adjoint_its_transpose():
    rng = np.random.default_rng(7)
    p = Plant("3.0")
    try:
        p.init(booleans={"ground_contact": False}, z0=1.0)
        p.set(omega1=700.0, omega2=720.0, omega3=745.0, omega4=760.0, d_ext_x=0.3)
        p.step()
        outputs = _real_outputs(p.md)
        J = _jacobian(p, outputs, INPUTS)
        u, k = [p.vr[n] for n in outputs], [p.vr[n] for n in INPUTS]
        seed = rng.normal(size=len(INPUTS))
        np.testing.assert_allclose(p.s.getDirectionalDerivative(u, k, list(seed)), J @ seed,
                                   rtol=1e-14, atol=1e-18)
        wseed = rng.normal(size=len(outputs))
        # (fmpy 0.3.32 sizes the adjoint's sensitivity by the unknowns unless told)
        adj = p.s.getAdjointDerivative(u, k, list(wseed), nSensitivity=len(k))
        np.testing.assert_allclose(adj, J.T @ wseed,
                                   rtol=1e-14, atol=1e-18)
    finally:
        p.close()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("unknown, known", [("omega1", "omega2"), ("U_p", "U_p"), ("U_p", "mass"),
                                            ("x", "x0")])
def test_only_outputs_with_respect_to_inputs(version, unknown, known):
    p = Plant(version)
    try:
        p.init(z0=1.0)
        p.step()
        with pytest.raises(FMICallException):
            p.s.getDirectionalDerivative([p.vr[unknown]], [p.vr[known]], [1.0])
    finally:
        p.close()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_declared_in_the_model_description(version):
    with zipfile.ZipFile(FMUS[version]) as z:
        cs = ET.fromstring(z.read("modelDescription.xml")).find("CoSimulation")
    if version == "2.0":
        assert cs.get("providesDirectionalDerivative") == "true"
    else:
        assert cs.get("providesDirectionalDerivatives") == "true"
        assert cs.get("providesAdjointDerivatives") == "true"
