"""The plant as a Model Exchange FMU under fmpy's CVode (FMI 2.0 and 3.0), against the same
binary's Co-Simulation at 1 ms (docs/model-exchange.md).

Independent of our code on the ME side: fmpy's own ME loop (simulate_fmu with
fmi_type="ModelExchange", CVode BDF with root finding, time events from nextEventTime and the
input table's steps). Co-Simulation at 1 ms is the reference: its RK4 is converged there to
1e-13 m (checked below against 0.1 ms), so a difference is ME's integrator error, bounded by
the relative tolerance, or an event the two interfaces place differently (said per test).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

ROOT = Path(__file__).resolve().parents[1]
FMUS = {"2.0": ROOT / "dist" / "QuadrotorPlant.fmu",
        "3.0": ROOT / "dist" / "fmi3" / "QuadrotorPlant.fmu"}
ROTORS = ("omega1", "omega2", "omega3", "omega4")
POSITION = ("x", "y", "z")
M, G, B = 0.650, 9.81, 2.980e-6          # Table 1: mass, gravity, thrust coefficient
W0 = math.sqrt(M * G / (4 * B))           # hover rotor speed


def fmu(version):
    f = FMUS[version]
    if not f.is_file():
        pytest.fail(f"{f} is missing: run scripts/build_fmus.sh first", pytrace=False)
    return str(f)


def rotor_table(rows):
    """Piecewise-constant rotor speeds: rows of (t, w1, w2, w3, w4); a repeated time is a step
    (fmpy makes it a time event in ME and applies it at that communication point in CS)."""
    return np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in ROTORS])


def roll_doublet():
    """The plant demo (scripts/demo_plant.py): hover, then omega4 +1 and omega2 -1 rad/s for
    0.5 s at t = 2 s, then the opposite for 0.5 s, then hover again."""
    def row(t, d):
        return (t, W0, W0 - d, W0, W0 + d)
    return rotor_table([row(0, 0), row(2, 0), row(2, 1), row(2.5, 1), row(2.5, -1), row(3, -1),
                        row(3, 0), row(10, 0)])


def fly(version, interface, stop, start, inputs=None, rtol=1e-8, outputs=POSITION, **kw):
    """One fmpy run; ME rows are reduced to the last one at each time (an event adds the
    pre-event row at its instant)."""
    args = dict(start_time=0.0, stop_time=stop, output_interval=1e-3, start_values=start,
                input=inputs, output=list(outputs))
    if interface == "ME":
        r = simulate_fmu(fmu(version), fmi_type="ModelExchange", solver="CVode",
                         relative_tolerance=rtol, **args, **kw)
        t = r["time"]
        return r[np.append(t[1:] != t[:-1], True)]
    return simulate_fmu(fmu(version), fmi_type="CoSimulation", **args, **kw)


def on_cs_grid(me, cs):
    """The ME rows at CS's communication points (the same 1 ms grid)."""
    i = np.searchsorted(me["time"], cs["time"] - 1e-12)
    i = np.minimum(i, len(me) - 1)
    assert np.all(np.abs(me["time"][i] - cs["time"]) < 1e-9), "the two runs' grids differ"
    return me[i]


def max_diff(me, cs, names=POSITION):
    m = on_cs_grid(me, cs)
    return {n: float(np.max(np.abs(m[n] - cs[n]))) for n in names}


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_xml_declares_model_exchange(version):
    md = read_model_description(fmu(version), validate=True)
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    states = [d.variable.derivative.name for d in md.derivatives]
    assert states[:12] == ["phi", "phi_dot", "theta", "theta_dot", "psi", "psi_dot",
                           "x", "vx", "y", "vy", "z", "vz"]
    assert states[12:] == [f"omega{i}_rotor" for i in range(1, 5)]
    assert md.numberOfEventIndicators == 3
    names = {v.name for v in md.modelVariables}
    assert {"der(z)", "event_ground", "event_pitch_up", "event_pitch_down", "sensor_period"} <= names


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_hover_and_roll_doublet_as_me_equal_cs(version):
    """The plant demo, open loop: 10 s, the roll doublet turns the thrust and the vehicle
    drifts 8.8 m toward -y; ME at rtol 1e-8 stays within 1e-6 m of CS at 1 ms."""
    start = dict(disturbances=False, x0=0.0, y0=0.0, z0=1.0)
    cs = fly(version, "CS", 10.0, start, roll_doublet())
    me = fly(version, "ME", 10.0, start, roll_doublet())
    assert cs["y"][-1] < -8.0, "the doublet must move the vehicle (the test would be void)"
    d = max_diff(me, cs)
    assert max(d.values()) < 1e-6, d
    # hover alone (before the doublet): nothing moves in either
    hover = cs["time"] < 2.0
    assert np.all(cs["z"][hover] == 1.0)
    assert np.all(on_cs_grid(me, cs)["z"][hover] == 1.0)


def test_co_simulation_at_1_ms_is_converged():
    """The reference of the comparisons: CS at 1 ms equals CS with 0.1 ms internal steps to
    1e-12 m over the doublet (RK4's error is far below what ME is held to)."""
    start = dict(disturbances=False, x0=0.0, y0=0.0, z0=1.0)
    coarse = fly("2.0", "CS", 10.0, start, roll_doublet())
    fine = fly("2.0", "CS", 10.0, dict(start, max_internal_step=1e-4), roll_doublet())
    assert max(float(np.max(np.abs(coarse[n] - fine[n]))) for n in POSITION) < 1e-12


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_take_off_and_landing_are_state_events(version):
    """On the ground at 0.9 hover speed (resting), 1.05 from t = 0.5 s (lift-off), 0.95 from
    t = 2 s (descent, touchdown near t = 4.96 s, resting again). ME locates the touchdown as a
    state event (event_ground = z crossing 0) and resets the rates (valuesOfContinuousStates-
    Changed); CS lands at the end of the internal step that crosses. Vertical flight, so both
    land at z = 0 with no horizontal motion: the positions agree to 1e-6 m throughout."""
    def level(t, k):
        return (t,) + (k * W0,) * 4
    table = rotor_table([level(0, 0.9), level(0.5, 0.9), level(0.5, 1.05), level(2, 1.05),
                         level(2, 0.95), level(6, 0.95)])
    start = dict(disturbances=False, x0=0.0, y0=0.0, z0=0.0)
    out = POSITION + ("vz", "on_ground")
    cs = fly(version, "CS", 6.0, start, table, outputs=out)
    me = on_cs_grid(fly(version, "ME", 6.0, start, table, outputs=out), cs)
    for r in (cs, me):
        t, ground = r["time"], r["on_ground"].astype(bool)
        assert ground[t < 0.5].all(), "resting before the thrust exceeds the weight"
        assert not ground[(t > 0.51) & (t < 4.9)].any(), "flying"
        assert ground[t > 5.0].all() and np.all(r["z"][t > 5.0] == 0.0), "landed"
        assert r["z"].max() > 0.5
    d = max_diff(me, cs, POSITION + ("vz",))
    assert max(d[n] for n in POSITION) < 1e-6, d
    touch = [r["time"][np.argmax(r["on_ground"].astype(bool) & (r["time"] > 1.0))]
             for r in (cs, me)]
    assert abs(touch[0] - touch[1]) <= 1e-3 + 1e-12, touch


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_disturbance_jumps_are_time_events_and_the_pitch_limit_a_state_event(version):
    """Disturbances on (held random roll, pitch and yaw samples every 15 s, 15 s, 1 s: time
    events), open loop from 5 km up, ME at rtol 1e-10: the held pitch disturbance turns the vehicle over until
    |theta| reaches max_pitch. CS discards the step that reaches it (fmpy stops); ME's
    event_pitch_* indicator crosses 0, the event update asks to terminate. Until then the
    positions agree to 1e-6 m, and both stop within one communication step of each other.
    (The CS reference is the FMI 2.0 face of the same binary: fmpy's FMI 3.0 CS loop raises on
    the discarded step instead of ending the run.)"""
    start = dict(disturbances=True, x0=0.0, y0=0.0, z0=5000.0)
    out = POSITION + ("theta", "d_psi")
    cs = fly("2.0", "CS", 20.0, start, roll_doublet(), outputs=out)
    # the tumble toward the limit is fast: rtol 1e-10 holds it to 1e-6 m (1e-8 to 5e-6 m)
    me = fly(version, "ME", 20.0, start, roll_doublet(), outputs=out, rtol=1e-10)
    t_cs, t_me = cs["time"][-1], me["time"][-1]
    assert 1.0 < t_cs < 20.0, "the pitch limit must end the run (the test would be void)"
    assert abs(t_cs - t_me) <= 1e-3 + 1e-12, (t_cs, t_me)
    # the last output point before the event (fmpy records none at a terminating event)
    assert math.pi / 2 - abs(me["theta"][-1]) < 0.01, me["theta"][-1]
    common = cs[cs["time"] <= min(t_cs, t_me) - 1e-3]
    d = max_diff(me[me["time"] <= common["time"][-1] + 1e-12], common, POSITION + ("d_psi",))
    assert max(d[n] for n in POSITION) < 1e-6, d
    assert d["d_psi"] == 0.0, "the held yaw samples switch at the same instants"
    assert len(np.unique(common["d_psi"])) > 2, "several 1 s samples flown"


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_a_noisy_sensor_samples_every_sensor_period(version):
    """With noise, ME takes a sample every sensor_period (time events) with the same seeded
    draws as CS takes one per communication point: meas - true is the same noise sample for
    sample at 1 ms, and it is held between samples."""
    start = dict(disturbances=False, x0=0.0, y0=0.0, z0=1.0, noise_std_pos=0.01,
                 noise_std_att=0.001)
    out = ("x", "meas_x", "phi", "meas_phi")
    cs = fly(version, "CS", 0.2, start, outputs=out)
    me = on_cs_grid(fly(version, "ME", 0.2, start, outputs=out), cs)
    for n in ("x", "phi"):
        noise_cs, noise_me = cs[f"meas_{n}"] - cs[n], me[f"meas_{n}"] - me[n]
        assert np.std(noise_cs) > 0
        assert np.max(np.abs(noise_cs - noise_me)) < 1e-12
    # a 10 ms sensor period: the measurement changes only every 10 ms
    me10 = fly(version, "ME", 0.2, dict(start, sensor_period=0.01), outputs=out)
    changes = me10["time"][1:][np.diff(me10["meas_x"]) != 0.0]
    assert len(changes) > 5
    assert np.allclose(np.round(changes / 0.01) * 0.01, changes, atol=1e-12), changes


class MeInstance:
    """The plant as an ME instance on fmpy's low-level API (FMU2Model / FMU3Model), in
    continuous-time mode after the initial event."""

    def __init__(self, version, **start):
        from fmpy import extract
        from fmpy.fmi2 import FMU2Model
        from fmpy.fmi3 import FMU3Model
        self.version = version
        self.md = read_model_description(fmu(version))
        self.dir = extract(fmu(version))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        args = dict(guid=self.md.guid, unzipDirectory=self.dir,
                    modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName="me")
        if version == "2.0":
            self.m = FMU2Model(**args)
            self.m.instantiate()
            self.m.setupExperiment(startTime=0.0)
            self.m.enterInitializationMode()
        else:
            self.m = FMU3Model(**args)
            self.m.instantiate()
            self.m.enterInitializationMode(startTime=0.0)
        for k, x in start.items():
            if isinstance(x, bool):
                self.m.setBoolean([self.vr[k]], [x])
            else:
                self._set_real([self.vr[k]], [float(x)])
        self.m.exitInitializationMode()
        if version == "2.0":
            self.m.newDiscreteStates()
        else:
            self.m.updateDiscreteStates()
        self.m.enterContinuousTimeMode()
        self.nx = len(self.md.derivatives)
        self.states = [d.variable.derivative.name for d in self.md.derivatives]
        self.ders = [d.variable.name for d in self.md.derivatives]

    def _set_real(self, vrs, xs):
        (self.m.setReal if self.version == "2.0" else self.m.setFloat64)(vrs, xs)

    def get(self, names):
        g = self.m.getReal if self.version == "2.0" else self.m.getFloat64
        return np.array(g([self.vr[n] for n in names]))

    def x(self):
        from ctypes import POINTER, c_double
        x = np.zeros(self.nx)
        self.m.getContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)
        return x

    def set_x(self, x):
        from ctypes import POINTER, c_double
        x = np.ascontiguousarray(x, dtype=np.float64)
        self.m.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)

    def set_input(self, name, value):
        self._set_real([self.vr[name]], [value])

    def jacobian(self, unknowns, knowns):
        u, k = [self.vr[n] for n in unknowns], [self.vr[n] for n in knowns]
        cols = []
        for j in range(len(k)):
            seed = [0.0] * len(k)
            seed[j] = 1.0
            cols.append(self.m.getDirectionalDerivative(u, k, seed))
        return np.array(cols).T

    def close(self):
        import shutil
        self.m.terminate()
        self.m.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_me_jacobian_equals_central_differences_through_the_fmu(version):
    """fmi2GetDirectionalDerivative / fmi3GetDirectionalDerivative under Model Exchange: the
    Jacobian of the 16 derivatives (read as the der(...) variables) and of the position and
    attitude outputs with respect to the 16 states and the rotor, disturbance and wind inputs,
    against central differences through the FMU's own fmi2SetContinuousStates /
    fmi2GetReal, at 20 random flying points (the Rust tests take 1 000 at the model's level)."""
    rng = np.random.default_rng(20)
    me = MeInstance(version, z0=5.0, disturbances=True, Iy=8.1e-3, motor_tau=0.05)
    try:
        inputs = ["omega1", "omega2", "omega3", "omega4", "d_ext_x", "d_ext_phi", "wind_x",
                  "wind_z"]
        unknowns = me.ders + ["x", "z", "phi", "U_p", "omega3_applied"]
        for _ in range(20):
            x = me.x()
            x[:12] = np.concatenate([rng.uniform(-1, 1, 6), rng.uniform(-5, 5, 6)])
            x[10] = rng.uniform(0.5, 10)   # z: flying
            x[12:] = rng.uniform(300, 1200, 4)
            me.set_x(x)
            point = {n: rng.uniform(300, 1200) for n in inputs[:4]}
            point.update({n: rng.uniform(-1, 1) for n in inputs[4:]})
            for n, v in point.items():
                me.set_input(n, v)
            jac = me.jacobian(unknowns, me.states + inputs)
            cols = []
            for j, name in enumerate(me.states + inputs):
                if j < me.nx:
                    base = x[j]
                    d = 1e-6 * max(1.0, abs(base))
                    xp, xm = x.copy(), x.copy()
                    xp[j] += d
                    xm[j] -= d
                    me.set_x(xp)
                    up = me.get(unknowns)
                    me.set_x(xm)
                    down = me.get(unknowns)
                    me.set_x(x)
                else:
                    base = point[name]
                    d = 1e-6 * max(1.0, abs(base))
                    me.set_input(name, base + d)
                    up = me.get(unknowns)
                    me.set_input(name, base - d)
                    down = me.get(unknowns)
                    me.set_input(name, base)
                cols.append((up - down) / (2 * d))
            fd = np.array(cols).T
            scale = np.maximum(np.abs(jac), np.abs(fd))
            assert np.all(np.abs(jac - fd) <= 1e-6 * scale + 1e-7), np.max(np.abs(jac - fd))
            assert np.count_nonzero(jac) > 50
    finally:
        me.close()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_the_me_element_declares_the_jacobian(version):
    import xml.etree.ElementTree as ET
    import zipfile
    with zipfile.ZipFile(fmu(version)) as z:
        me = ET.fromstring(z.read("modelDescription.xml")).find("ModelExchange")
    if version == "2.0":
        assert me.get("providesDirectionalDerivative") == "true"
    else:
        assert me.get("providesDirectionalDerivatives") == "true"
        assert me.get("providesAdjointDerivatives") == "true"
