"""Both masters fly the plant as Model Exchange beside the Co-Simulation controller
(``"interface": "model-exchange"``, docs/scenario-format.md "Model Exchange").

Independent results: the all-CS flight (the plant's own RK4 at 1 ms, converged there to 1e-13 m:
tests/test_model_exchange.py), and each master against the other: the fmpy master integrates
with fmpy's CVode (BDF, ``quadsim.fmu.MeSlave``), the Rust master (native engine,
``cosim::MeSlave``) with Dormand-Prince 5(4) of the ode_solvers crate: two solvers, two event
loops, one FMU binary. What is measured, per axis: max |d| and the RMSE over the 1 ms rows.

- the paper mission (120 s, scenarios/paper_mission_me.json: relative tolerance 1e-10), plant
  ME, controller CS: each master within 0.1 mm RMSE of the all-CS flight, and the two ME flights
  within 1e-6 m of each other (measured: fmpy ~5e-8 m, Rust ~2e-12 m from CS);
- the FMI 3.0 plant as ME in both masters (20 s of the mission: the same checks);
- model-exchange for the controller (no ModelExchange element) refused, with exit 2 from both
  command lines, naming the file, the component and the FMU;
- the plant alone through the fmpy master's ME slave from the ground: take-off and landing
  (the touchdown a state event) against the CS plant to 1e-6 m.
"""

from __future__ import annotations

import copy
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from quadsim import native
from quadsim import scenario as sc
from quadsim.fmu import MeSlave, Slave, fmu_info, vr_array
from quadsim.master import Session

ROOT = Path(__file__).resolve().parents[1]
POSITION = ("plant.x", "plant.y", "plant.z")
FMUS = {v: (ROOT / "dist" / ("fmi3" if v == "3.0" else "") / "QuadrotorPlant.fmu",
            ROOT / "dist" / ("fmi3" if v == "3.0" else "") / "QuadrotorController.fmu")
        for v in ("2.0", "3.0")}


def scenario(file, duration=None):
    s = json.loads((ROOT / "scenarios" / file).read_text())
    if duration is not None:
        s["duration"] = duration
    return s


def diff(a, b, names=POSITION):
    """Per column: (max |a - b|, RMSE) over the rows (the same 1 ms grid)."""
    assert np.array_equal(a.column("time"), b.column("time"))
    out = {}
    for n in names:
        d = a.column(n) - b.column(n)
        out[n] = (float(np.max(np.abs(d))), float(np.sqrt(np.mean(d * d))))
    return out


def flights(version, duration):
    """(fmpy CS, fmpy ME, native CS, native ME) of the paper mission in FMI ``version``."""
    plant, ctrl = FMUS[version]
    cs, me = scenario("paper_mission.json", duration), scenario("paper_mission_me.json", duration)
    with Session({"plant": plant, "controller": ctrl}) as f:
        f_cs, f_me = f.fly(cs), f.fly(me)
    with native.NativeSession({"plant": plant, "controller": ctrl}) as n:
        n_cs, n_me = n.fly(cs), n.fly(me)
    for r in (f_cs, f_me, n_cs, n_me):
        assert r.ok, r.error
    return f_cs, f_me, n_cs, n_me


def check(f_cs, f_me, n_cs, n_me, version):
    # the two CS flights are the same bits (tests/test_native.py): one reference
    assert np.array_equal(f_cs.data, n_cs.data)
    for name, me in (("fmpy", f_me), ("native", n_me)):
        d = diff(me, f_cs)
        assert all(rmse < 1e-4 for _, rmse in d.values()), (name, d)
    d = diff(f_me, n_me)
    assert all(mx < 1e-6 for mx, _ in d.values()), d
    # what each integrator did: every communication point an input event, the time events of
    # the disturbance profile's held samples (every 1 s)
    steps = round(f_me.scenario["duration"] / f_me.scenario["step"])
    fs, ns = f_me.me_stats["plant"], n_me.me_stats["plant"]
    assert "controller" not in f_me.me_stats and "controller" not in n_me.me_stats
    assert fs["input_events"] == ns["input_events"] == steps + 1, (fs, ns)
    assert fs["time_events"] == ns["time_events"] >= math.floor(f_me.scenario["duration"]) - 1
    assert fs["steps"] >= steps and ns["steps"] >= steps, (fs, ns)
    print(f"FMI {version}: fmpy ME - CS {diff(f_me, f_cs)}; native ME - CS {diff(n_me, f_cs)}; "
          f"fmpy ME - native ME {d}; fmpy {fs}; native {ns}")


def test_paper_mission_with_the_plant_as_me_in_both_masters():
    check(*flights("2.0", None), "2.0")


def test_the_fmi3_plant_as_me_in_both_masters():
    check(*flights("3.0", 20.0), "3.0")


def refused_scenario(tmp_path):
    p = tmp_path / "controller_me.json"
    p.write_text(json.dumps({"name": "controller_me", "duration": 0.01,
                             "controller": {"preset": "default",
                                            "interface": "model-exchange"}}))
    return p


def test_model_exchange_for_the_controller_is_refused(tmp_path):
    plant, ctrl = FMUS["2.0"]
    s = json.loads(refused_scenario(tmp_path).read_text())
    with Session({"plant": plant, "controller": ctrl}) as f, \
            pytest.raises(sc.ScenarioError) as e:
        f.fly(s)
    msg = str(e.value)
    assert "QuadrotorController.fmu" in msg and '"controller"' in msg \
        and "no ModelExchange" in msg, msg
    with native.NativeSession({"plant": plant, "controller": ctrl}) as n, \
            pytest.raises(sc.ScenarioError) as e:
        n.fly(s)
    msg = str(e.value)
    assert "QuadrotorController.fmu" in msg and '"controller"' in msg \
        and "no ModelExchange" in msg, msg


@pytest.mark.parametrize("engine", ["fmpy", "native"])
def test_the_command_line_refuses_it_with_exit_2(tmp_path, engine):
    p = refused_scenario(tmp_path)
    r = subprocess.run([sys.executable, "-m", "quadsim", str(p), "--engine", engine, "--out",
                        str(tmp_path / "out"), "--no-figures"],
                       capture_output=True, text=True, cwd=tmp_path,
                       env=dict(os.environ, PYTHONPATH=str(ROOT / "python")))
    assert r.returncode == 2, r.stderr
    assert str(p) in r.stderr and "controller" in r.stderr \
        and "QuadrotorController" in r.stderr and "no ModelExchange" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_take_off_and_landing_through_the_fmpy_me_slave(version):
    """The plant alone from the ground (0.9 hover speed: resting; 1.05 from 0.5 s: lift-off;
    0.95 from 2 s: touchdown near 4.96 s) stepped at 1 ms through quadsim.fmu.MeSlave (the fmpy
    master's Model Exchange step) and as Co-Simulation: the touchdown is a state event (located
    by CVode's root finding; the lift-off happens in the event iteration of the input event at
    0.5 s, where the commands jump), and the positions agree to 1e-6 m throughout (vertical
    flight: both land at z = 0)."""
    info = fmu_info(FMUS[version][0])
    w0 = math.sqrt(0.650 * 9.81 / (4 * 2.980e-6))
    cs, me = Slave(info, "plant"), MeSlave(info, "plant")
    me.tolerance = 1e-10
    var = info.variables
    start = [(var["disturbances"], False), (var["x0"], 0.0), (var["y0"], 0.0), (var["z0"], 0.0)]
    w_vr = vr_array([var[f"omega{i}"].valueReference for i in range(1, 5)])
    out_vr = vr_array([var[n].valueReference for n in ("x", "y", "z")])
    h, n = 1e-3, 6000

    def level(t):
        return w0 * (0.9 if t < 0.5 else 1.05 if t < 2.0 else 0.95)
    try:
        for s in (cs, me):
            s.instantiate()
            s.setup_experiment(0.0, n * h)
            s.set_start_values(start)
            s.enter_initialization_mode()
            s.exit_initialization_mode()
        buf = {id(s): (ctypes_doubles(3)) for s in (cs, me)}
        w = ctypes_doubles(4)
        worst, z_max, landed = 0.0, 0.0, None
        for k in range(n):
            t = k * h
            w[:] = [level(t)] * 4
            for s in (cs, me):
                s.set_real_from(w_vr, w)
                s.do_step(t, h)
                s.get_real_into(out_vr, buf[id(s)])
            a, b = list(buf[id(cs)]), list(buf[id(me)])
            worst = max(worst, *(abs(p - q) for p, q in zip(a, b)))
            z_max = max(z_max, b[2])
            if t > 2.0 and b[2] == 0.0 and landed is None:
                landed = t + h
        assert z_max > 0.5
        assert worst < 1e-6, worst
        assert landed is not None and 4.9 < landed < 5.0, landed
        assert me.me_stats()["state_events"] == 1, me.me_stats()
    finally:
        for s in (cs, me):
            s.terminate_and_free()


def ctypes_doubles(n):
    import ctypes
    return (ctypes.c_double * n)()


def test_the_interface_keys_are_checked():
    for raw, what in ((({"plant": {"interface": "me"}}), "plant.interface"),
                      ({"plant": {"interface": "model-exchange", "tolerance": 0}},
                       "plant.tolerance"),
                      ({"plant": {"interface": "model-exchange", "tolerance": 1.5}},
                       "plant.tolerance"),
                      ({"plant": {"tolerance": 1e-6}}, "plant.tolerance"),
                      ({"controller": {"interface": 2}}, "controller.interface")):
        with pytest.raises(sc.ScenarioError, match=what.replace(".", r"\.")):
            sc.load_scenario(copy.deepcopy(raw), check=False)
    s = sc.load_scenario({"plant": {"interface": "model-exchange"}}, check=False)
    assert sc.interface_of(s, "plant") == ("model-exchange", 1e-8)
    assert sc.interface_of(s, "controller") == ("co-simulation", None)
