"""Peer comparison, same machine, same run (scripts/peers/run_peers.sh runs this in
scripts/peers/.venv). Prints microseconds per simulated step and the ratios to ours:

  ours, closed loop:   plant + controller FMUs under the native master `quadsim` (C ABI,
                       dlopen; falls back to the in-process C-ABI loop `target/release/mission
                       abi` when quadsim is not built), 1 ms communication step, 1 ms internal;
  ours, plant alone:   dist/QuadrotorPlant.fmu under a plain fmpy loop (setReal omega1..4,
                       doStep, getReal of the 12 wired outputs), 1 ms internal step;
  RotorPy:             its Multirotor (scipy solve_ivp RK45 per step) and its SE3 controller
                       on the paper's helix, its Environment at sim_rate = 1000 Hz;
  pythonfmu plant:     the same plant equations as a Python FMU (pythonfmu build), under the
                       same fmpy loop as ours;
  numpy RK4:           the same equations integrated by a plain numpy RK4 at 1 ms.
"""

import argparse
import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
import quad_plant  # noqa: E402
import timing  # noqa: E402


class Helix:
    """The paper's helix as a RotorPy trajectory: x = 3 - 3 cos(t/15), y = 2 + 3 sin(t/15),
    z = 1 + t/10, yaw 0 (flat outputs and their derivatives up to snap)."""

    def update(self, t):
        w = 1.0 / 15.0
        c, s = math.cos(w * t), math.sin(w * t)
        r = 3.0
        return {
            "x": np.array([3.0 - r * c, 2.0 + r * s, 1.0 + t / 10.0]),
            "x_dot": np.array([r * w * s, r * w * c, 0.1]),
            "x_ddot": np.array([r * w**2 * c, -r * w**2 * s, 0.0]),
            "x_dddot": np.array([-r * w**3 * s, -r * w**3 * c, 0.0]),
            "x_ddddot": np.array([-r * w**4 * c, r * w**4 * s, 0.0]),
            "yaw": 0.0, "yaw_dot": 0.0, "yaw_ddot": 0.0,
        }


def rotorpy_us_per_step(t_sim):
    import io  # noqa: PLC0415
    import contextlib  # noqa: PLC0415

    from rotorpy.controllers.quadrotor_control import SE3Control  # noqa: PLC0415
    from rotorpy.environments import Environment  # noqa: PLC0415
    from rotorpy.vehicles.hummingbird_params import quad_params  # noqa: PLC0415
    from rotorpy.vehicles.multirotor import Multirotor  # noqa: PLC0415

    traj = Helix()
    x0 = {"x": traj.update(0.0)["x"], "v": np.zeros(3), "q": np.array([0, 0, 0, 1.0]),
          "w": np.zeros(3), "wind": np.zeros(3),
          "rotor_speeds": np.full(4, 1788.53)}
    env = Environment(vehicle=Multirotor(quad_params, initial_state=x0),
                      controller=SE3Control(quad_params), trajectory=traj, sim_rate=1000)
    with contextlib.redirect_stdout(io.StringIO()):
        t0 = time.perf_counter()
        res = env.run(t_final=t_sim, use_mocap=False, terminate=False, plot=False,
                      animate_bool=False, verbose=False)
        dt = time.perf_counter() - t0
    steps = len(res["time"]) - 1
    err = np.linalg.norm(res["state"]["x"][-1] - traj.update(res["time"][-1])["x"])
    return dt / steps * 1e6, steps, err


def numpy_us_per_step(t_sim, repeat=3):
    n = int(round(t_sim / 1e-3))
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        quad_plant.integrate(t_end=t_sim, h=1e-3, max_internal_step=1e-3)
        dt = time.perf_counter() - t0
        best = dt if best is None else min(best, dt)
    return best / n * 1e6


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pyfmu", default=os.path.join(HERE, "build", "QuadrotorPlantPy.fmu"))
    ap.add_argument("--plant", default=os.path.join(timing.DIST, "QuadrotorPlant.fmu"))
    ap.add_argument("--t-rotorpy", type=float, default=5.0,
                    help="simulated seconds of the RotorPy run (5 000 steps at 1 kHz, ~5 ms each)")
    ap.add_argument("--t-python", type=float, default=10.0,
                    help="simulated seconds of the pythonfmu and numpy runs")
    ap.add_argument("--t-ours", type=float, default=20.0,
                    help="simulated seconds of our plant under fmpy")
    ap.add_argument("--loop-fmus", nargs=2, metavar=("PLANT", "CONTROLLER"),
                    help="other FMUs for our closed loop under quadsim (default dist/*.fmu)")
    ap.add_argument("--skip-rotorpy", action="store_true")
    args = ap.parse_args()
    loop = dict(zip(("plant", "controller"), args.loop_fmus or (None, None)))

    rows = []
    ours_cl = timing.quadsim_us_per_step(duration=120.0, short=1.0, repeat=5,
                                         output_interval=120.0, **loop)
    ours_cl_label = "ours: closed loop, native master quadsim (CSV off: 1 row)"
    if ours_cl is None:
        ours_cl = timing.mission_us_per_step("abi", t_end=120.0, repeat=5)
        ours_cl_label = "ours: closed loop, in-process C ABI (quadsim not available)"
    rows.append((ours_cl_label, ours_cl))
    ours_plant = timing.fmpy_plant_us_per_step(args.plant, t_sim=args.t_ours, repeat=5)
    rows.append(("ours: plant FMU alone under fmpy", ours_plant))

    rp = None
    try:
        if args.skip_rotorpy:
            raise RuntimeError("skipped (--skip-rotorpy)")
        rp, rp_steps, rp_err = rotorpy_us_per_step(args.t_rotorpy)
        rows.append((f"RotorPy: SE3 + Multirotor, 1 kHz ({rp_steps} steps, end error "
                     f"{rp_err:.3f} m)", rp))
    except Exception as e:  # noqa: BLE001
        print(f"RotorPy failed: {type(e).__name__}: {e}", file=sys.stderr)
        rp = None
    try:
        py = timing.fmpy_plant_us_per_step(args.pyfmu, t_sim=args.t_python, repeat=5)
        rows.append(("pythonfmu plant alone under fmpy", py))
    except Exception as e:  # noqa: BLE001
        print(f"pythonfmu plant failed: {type(e).__name__}: {e}", file=sys.stderr)
        py = None
    npy = numpy_us_per_step(args.t_python)
    rows.append(("numpy RK4 plant alone, 1 ms", npy))

    w = max(len(r[0]) for r in rows)
    print(f"{'':<{w}}  {'us/step':>10}  {'/ ours closed loop':>18}  {'/ ours plant (fmpy)':>19}")
    for name, us in rows:
        print(f"{name:<{w}}  {us:>10.3f}  {us / ours_cl:>18.1f}  {us / ours_plant:>19.2f}")
    print()
    if rp is not None:
        print(f"target: ours closed loop >= 300x cheaper than RotorPy: {rp / ours_cl:.0f}x "
              f"-> {'met' if rp / ours_cl >= 300 else 'NOT met'}")
    if py is not None:
        print(f"target: ours closed loop >= 20x cheaper than the pythonfmu plant: "
              f"{py / ours_cl:.0f}x -> {'met' if py / ours_cl >= 20 else 'NOT met'}")


if __name__ == "__main__":
    main()
