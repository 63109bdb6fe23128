#!/usr/bin/env bash
# From a fresh clone: set up, build and pack the FMUs, and fly the plant open loop.
#   out/plant_demo/plant_demo.csv  every output at 1 ms
#   out/plant_demo/plant_demo.png  position, attitude and rotor speeds
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
bash scripts/setup.sh
bash scripts/build_fmus.sh
.venv/bin/python scripts/demo_plant.py "$@"
