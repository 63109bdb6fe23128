#!/usr/bin/env python3
"""Fly dist/QuadrotorPlant.fmu open loop with fmpy and plot what it does.

Hover speed on all four rotors, built-in disturbances off, starting in the air (z0 = 1 m).
At t = 2 s a small roll step: omega4 up and omega2 down by the same few rad/s, so the total
thrust stays almost the same and only a roll torque appears. Open loop, a held step would spin
the vehicle over, so by default it is a doublet: the opposite step follows to stop the
rotation (--hold makes it a plain step held to the end). The tilted thrust then pushes the
vehicle toward -y (z up, ZYX Euler angles: positive roll tilts the thrust toward -y).

Writes out/plant_demo/plant_demo.csv (every output, 1 ms) and plant_demo.png.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
INPUTS = ("omega1", "omega2", "omega3", "omega4",
          "d_ext_x", "d_ext_y", "d_ext_z", "d_ext_phi", "d_ext_theta", "d_ext_psi")


def input_table(w0, dw, t_step, t_pulse, t_end, hold):
    """Piecewise-constant rotor speeds (repeated times mark the steps for fmpy)."""
    def row(t, d):
        return (t, w0, w0 - d, w0, w0 + d) + (0.0,) * 6

    if hold:
        rows = [row(0.0, 0.0), row(t_step, 0.0), row(t_step, dw), row(t_end, dw)]
    else:
        t1, t2 = t_step + t_pulse, t_step + 2 * t_pulse
        rows = [row(0.0, 0.0), row(t_step, 0.0), row(t_step, dw), row(t1, dw), row(t1, -dw),
                row(t2, -dw), row(t2, 0.0), row(t_end, 0.0)]
    dtype = [("time", np.float64)] + [(n, np.float64) for n in INPUTS]
    return np.array(rows, dtype=dtype)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", type=Path, default=ROOT / "dist" / "QuadrotorPlant.fmu",
                    help="the plant FMU (default: the repository's dist/QuadrotorPlant.fmu)")
    ap.add_argument("--out", type=Path, default=Path("out") / "plant_demo",
                    help="output folder (default: out/plant_demo of the working folder)")
    ap.add_argument("--stop", type=float, default=10.0, help="stop time [s]")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s]")
    ap.add_argument("--dw", type=float, default=1.0, help="roll step: omega4 +dw, omega2 -dw [rad/s]")
    ap.add_argument("--t-step", type=float, default=2.0, help="time of the roll step [s]")
    ap.add_argument("--pulse", type=float, default=0.5, help="length of each half of the doublet [s]")
    ap.add_argument("--hold", action="store_true", help="hold the roll step to the end (no doublet)")
    a = ap.parse_args()

    if not a.fmu.is_file():
        print(f"demo_plant: {a.fmu} not found: run scripts/build_fmus.sh first", file=sys.stderr)
        return 1

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from fmpy import read_model_description, simulate_fmu
    from fmpy.util import write_csv

    md = read_model_description(str(a.fmu))
    start = {v.name: float(v.start) for v in md.modelVariables
             if v.name in ("mass", "g", "thrust_coeff", "arm_length", "Ix")}
    w0 = math.sqrt(start["mass"] * start["g"] / (4.0 * start["thrust_coeff"]))
    roll_acc = start["arm_length"] / start["Ix"] * start["thrust_coeff"] * ((w0 + a.dw) ** 2 - (w0 - a.dw) ** 2)

    table = input_table(w0, a.dw, a.t_step, a.pulse, a.stop, a.hold)
    res = simulate_fmu(str(a.fmu), start_time=0.0, stop_time=a.stop, output_interval=a.step,
                       start_values=dict(disturbances=False, x0=0.0, y0=0.0, z0=1.0),
                       input=table,
                       output=[v.name for v in md.modelVariables if v.causality == "output"]
                       + ["omega1", "omega2", "omega3", "omega4"])

    a.out.mkdir(parents=True, exist_ok=True)
    csv = a.out / "plant_demo.csv"
    png = a.out / "plant_demo.png"
    write_csv(str(csv), res)

    t = res["time"]
    fig, ax = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    kind = "roll step held" if a.hold else f"roll doublet, {a.pulse:g} s each way"
    fig.suptitle(f"QuadrotorPlant open loop: hover, then at t = {a.t_step:g} s a {kind}\n"
                 f"(omega4 +{a.dw:g}, omega2 -{a.dw:g} rad/s; disturbances off; start z0 = 1 m)")
    for n in ("x", "y", "z"):
        ax[0].plot(t, res[n], label=n)
    ax[0].set_ylabel("position [m]")
    for n in ("vx", "vy", "vz"):
        ax[1].plot(t, res[n], label=n)
    ax[1].set_ylabel("velocity [m/s]")
    for n, lab in (("phi", "roll phi"), ("theta", "pitch theta"), ("psi", "yaw psi")):
        ax[2].plot(t, res[n], label=lab)
    ax[2].set_ylabel("attitude [rad]")
    for i in range(1, 5):
        ax[3].plot(t, res[f"omega{i}"], label=f"omega{i}", ls="--" if i in (1, 3) else "-")
    ax[3].set_ylabel("rotor speed [rad/s]")
    ax[3].set_xlabel("time [s]")
    for x in ax:
        x.grid(True, alpha=0.3)
        x.legend(loc="best", fontsize=8)
        x.axvline(a.t_step, color="k", lw=0.6, ls=":")
    fig.tight_layout()
    fig.savefig(png, dpi=110)

    k = int(round(a.t_step / a.step))
    phi_ddot = (res["phi_dot"][k + 1] - res["phi_dot"][k]) / a.step
    print(f"demo_plant: hover speed {w0:.6f} rad/s; roll step {a.dw:g} rad/s -> "
          f"phi_ddot {phi_ddot:.6f} rad/s2 (l/Ix b (w4^2 - w2^2) = {roll_acc:.6f})")
    print(f"demo_plant: at t = {t[-1]:g} s: x = {res['x'][-1]:.4f} m, y = {res['y'][-1]:.4f} m, "
          f"z = {res['z'][-1]:.4f} m, phi = {res['phi'][-1]:.4f} rad")
    print(f"demo_plant: wrote {csv.relative_to(ROOT) if csv.is_relative_to(ROOT) else csv} "
          f"({len(res)} rows, {len(res.dtype.names) - 1} outputs)")
    print(f"demo_plant: wrote {png.relative_to(ROOT) if png.is_relative_to(ROOT) else png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
