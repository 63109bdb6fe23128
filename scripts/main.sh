#!/usr/bin/env bash
# From a fresh clone: the paper mission's figures first, then everything the README runs.
#
#   phase 1, the figures (a few minutes on a fresh 2-core machine):
#     setup.sh host            libclang-dev, gcc, .venv with the pinned requirements, quadsim
#                              and quadsim_native (the scenario, metrics and verdict)
#     build_fmus.sh            the FMUs with the host's binary only (linux64; FMU_SKIP_CROSS=1)
#     fly.py --engine fmpy     out/paper_mission/: trajectory.csv, summary.json, the figures
#     demo_plant.py            out/plant_demo/: plant_demo.csv, plant_demo.png
#   phase 2, the rest (skipped with QUADSIM_FIGURES_ONLY=1):
#     setup.sh                 valgrind, the cross toolchains (win64, aarch64-linux)
#     cargo build -p master    target/release/quadsim, the Rust master
#     build_fmus.sh            the same dist/ files again, now with linux64, win64 and
#                              aarch64-linux binaries (plant, controller, wind), and both SSPs
#
# Extra arguments are scenario files for scripts/fly.py (default: the paper mission).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

START=$SECONDS
TIMES=()
phase() {   # phase NAME COMMAND...: run it, keep its time for the summary
    local name="$1"; shift
    local t0=$SECONDS
    printf '\n[main] %s\n' "$name"
    "$@"
    TIMES+=("$(printf '%-44s %4d s' "$name" "$((SECONDS - t0))")")
}
times() {
    printf '[main] time per phase:\n'
    printf '  %s\n' "${TIMES[@]}"
    printf '  %-44s %4d s\n' "total" "$((SECONDS - START))"
}

phase "setup for the host (scripts/setup.sh host)" bash scripts/setup.sh host
phase "FMUs for linux64 (scripts/build_fmus.sh)" env FMU_SKIP_CROSS=1 bash scripts/build_fmus.sh
phase "the paper mission (scripts/fly.py)" .venv/bin/python scripts/fly.py --engine fmpy "$@"
phase "the plant demo (scripts/demo_plant.py)" .venv/bin/python scripts/demo_plant.py
FIGURES=$((SECONDS - START))
echo
echo "[main] figures and summary after ${FIGURES} s: out/paper_mission/ (summary.json, *.png);" \
     "plant demo: out/plant_demo/"

if [ "${QUADSIM_FIGURES_ONLY:-0}" = 1 ]; then
    echo "[main] QUADSIM_FIGURES_ONLY=1: the FMUs carry linux64 only; the Rust master and" \
         "the cross platforms are not built (run scripts/main.sh again for them)"
    times
    exit 0
fi

echo "[main] now the rest that the README runs: the Rust master" \
     "(target/release/quadsim), and win64 + aarch64-linux added to every FMU (Debian's" \
     "cross toolchains, std built from source): about 6 minutes more on a fresh 2-core" \
     "machine, seconds when built before. The figures and the linux64 FMUs are usable meanwhile."
phase "setup for everything (scripts/setup.sh)" bash scripts/setup.sh
phase "the Rust master (cargo build -p master)" cargo build --release -q -p master
phase "FMUs for every platform (scripts/build_fmus.sh)" bash scripts/build_fmus.sh
echo
echo "[main] done: dist/*.fmu and dist/fmi3/*.fmu (QuadrotorPlant, QuadrotorController," \
     "QuadrotorWind) with linux64, win64 and aarch64-linux binaries, dist/QuadrotorClosedLoop.ssp" \
     "and dist/QuadrotorClosedLoopWind.ssp, target/release/quadsim, quadsim_native in .venv"
times
