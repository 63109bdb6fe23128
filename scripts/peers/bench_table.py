"""The table of scripts/bench.sh (markdown on stdout): the paper mission at every level of
the stack and under both masters, the cost against the internal step count and the mission
length, and the memory per instance. See docs/performance.md."""

import json
import os
import subprocess
import sys

import timing  # noqa: E402

MISSION, MEM = timing.MISSION, os.path.join(timing.ROOT, "target", "release", "mem")
# rounds of the interleaved (a)/(b) measurement (best of them is reported)
ROUNDS = 10


def mission(*args):
    r = subprocess.run([MISSION, *map(str, args)], capture_output=True, text=True, check=True)
    return [json.loads(line) for line in r.stdout.splitlines()]


def callgrind_ir(cmd):
    """Instructions executed by `cmd` under valgrind's callgrind (deterministic: no noise)."""
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd],
                       capture_output=True, text=True, check=True)
    for line in r.stderr.splitlines():
        if "Collected :" in line:
            return int(line.split(":")[-1])
    raise RuntimeError("no callgrind total")


def instructions_table():
    """Instructions per closed-loop step: (Ir(10 s) - Ir(1 s)) / 9000."""
    import tempfile  # noqa: PLC0415
    print("## instructions per communication step (callgrind, deterministic)")
    print()
    print("| row | instructions per step | / (a) |")
    print("|---|---|---|")
    per = {}
    for level in ("models", "instance", "abi"):
        a, b = (callgrind_ir([MISSION, level, "--repeat", "1", "--t-end", str(t)]) for t in (1, 10))
        per[level] = (b - a) / 9000
    if os.access(timing.QUADSIM, os.X_OK):
        out = tempfile.mkdtemp(prefix="bench_ir_")
        irs = []
        for t in (1, 10):
            path = os.path.join(out, f"s{t}.json")
            with open(path, "w") as f:
                json.dump(timing.scenario(float(t), output_interval=float(t)), f)
            irs.append(callgrind_ir([timing.QUADSIM, "--quiet", "--out", out, path]))
        per["quadsim"] = (irs[1] - irs[0]) / 9000
    for k, v in per.items():
        print(f"| {k} | {v:.0f} | {v / per['instance']:.2f} |")
    print()
    print("| max_internal_step [s] | internal steps per 1 ms step | instructions per step (abi) | ratio |")
    print("|---|---|---|---|")
    base = None
    for n in (1, 2, 4, 10):
        m = str(1e-3 / n)
        a, b = (callgrind_ir([MISSION, "abi", "--repeat", "1", "--t-end", str(t),
                              "--max-internal-step", m]) for t in (1, 10))
        v = (b - a) / 9000
        base = base or v
        print(f"| {1e-3 / n:g} | {n} | {v:.0f} | {v / base:.2f} |")
    print()


def fmt(x, spec=".3f"):
    return "n/a" if x is None else format(x, spec)


def main():
    if "--instructions" in sys.argv:
        import shutil  # noqa: PLC0415
        if shutil.which("valgrind"):
            instructions_table()
        else:
            print("(no valgrind: apt-get install valgrind for the instruction counts)\n")
    print("## the paper mission, 120 s at a 1 ms communication step")
    print()
    print("| row | what | us per step |")
    print("|---|---|---|")
    names = {"models": "(a0) model crates only, no FMI layer",
             "instance": "(a) through fmi_cs::Instance, no FFI",
             "abi": "(a') through the C entry points fmi_cs::abi, in process"}
    # (a) and (b) interleaved, round by round, so both see the same load; best of the rounds
    best, q_off = {}, None
    for _ in range(ROUNDS):
        for d in mission("--repeat", 2):
            if d["level"] not in best or d["us_per_step_best"] < best[d["level"]]["us_per_step_best"]:
                best[d["level"]] = d
        q = timing.quadsim_us_per_step(duration=120.0, short=1.0, repeat=1,
                                       output_interval=120.0)
        if q is not None:
            q_off = q if q_off is None else min(q_off, q)
    levels = list(best.values())
    for d in levels:
        print(f"| {d['level']} | {names[d['level']]} | {d['us_per_step_best']:.3f} |")
    q_csv = timing.quadsim_us_per_step(duration=30.0, short=1.0, repeat=2)
    f = timing.fmpy_master_us_per_step(duration=20.0, short=1.0, repeat=2)
    print(f"| quadsim | (b) native master, dlopen of dist/*.fmu, no CSV rows | {fmt(q_off)} |")
    print(f"| quadsim+rows | (b) native master, an output row kept every step (the CSV is written after the loop, not timed) | {fmt(q_csv)} |")
    print(f"| fmpy | (c) fmpy master run_scenario, in memory | {fmt(f)} |")
    a = next(d["us_per_step_best"] for d in levels if d["level"] == "instance")
    if q_off is not None:
        print()
        print(f"(b) / (a) = {q_off / a:.2f} (target <= 1.2)")
    print()
    print(f"end point of every in-process level (bit-identical): {levels[0]['end']}")
    print()

    print("## cost vs internal steps (max_internal_step of both FMUs), 10 s at 1 ms, C ABI")
    print()
    print("| max_internal_step [s] | internal steps per step | us per step | ratio |")
    print("|---|---|---|---|")
    base = None
    for n in (1, 2, 4, 10):
        d = mission("abi", "--t-end", 10, "--repeat", 3, "--max-internal-step", 1e-3 / n)[0]
        us = d["us_per_step_best"]
        base = base or us
        print(f"| {1e-3 / n:g} | {n} | {us:.3f} | {us / base:.2f} |")
    print()
    print("## cost vs mission length, 1 ms, C ABI")
    print()
    print("| mission [s] | steps | total [ms] | us per step |")
    print("|---|---|---|---|")
    for t in (10, 30, 60, 120):
        d = mission("abi", "--t-end", t, "--repeat", 3)[0]
        print(f"| {t} | {d['steps']} | {d['best_s'] * 1e3:.1f} | {d['us_per_step_best']:.3f} |")
    print()

    print("## memory per instance (1000 instances, initialized and stepped once)")
    print()
    print("| FMU | heap live [B] | heap peak [B] | RSS growth [B] | allocations | "
          "size_of model [B] | variables | us per instantiate+init+step |")
    print("|---|---|---|---|---|---|---|---|")
    r = subprocess.run([MEM, "1000"], capture_output=True, text=True, check=True)
    for line in r.stdout.splitlines():
        d = json.loads(line)
        print(f"| {d['fmu']} | {d['heap_live_bytes_per_instance']} | "
              f"{d['heap_peak_bytes_per_instance']} | {d['rss_delta_bytes_per_instance']} | "
              f"{d['allocations_per_instance']} | {d['size_of_model']} | {d['variables']} | "
              f"{d['us_per_instantiate_init_step']} |")
    print()


if __name__ == "__main__":
    main()
