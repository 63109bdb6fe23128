#!/usr/bin/env bash
# From a fresh clone: set up, build and pack the FMUs (and the SSP), fly the paper's mission
# with the fmpy master and draw its figures, then the open-loop plant demo.
#   out/paper_mission/   trajectory.csv, summary.json, the paper's figures (PNG)
#   out/plant_demo/      plant_demo.csv, plant_demo.png
# Extra arguments are scenario files for scripts/fly.py (default: the paper mission).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bash scripts/setup.sh
bash scripts/build_fmus.sh
.venv/bin/python scripts/fly.py "$@"
.venv/bin/python scripts/demo_plant.py
echo "[main] figures and summary: out/paper_mission/ (summary.json, *.png); plant demo: out/plant_demo/"
