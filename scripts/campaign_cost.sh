#!/usr/bin/env bash
# Instructions per closed-loop step of a campaign flight on the native engine (callgrind:
# deterministic, no timing noise): the paper mission flown by quadsim_native with the nine
# columns a campaign row records (quadsim.metrics.FLIGHT_COLUMNS) at every step, for 1 s and
# for 11 s; only the loop (cosim::stepping::run: the FMI calls, the FMUs, the recording) is
# counted, so Python, loading and instantiation cancel out: (I(11 s) - I(1 s)) / 10000.
#
#   bash scripts/campaign_cost.sh            the FMUs in dist/ (scripts/build_fmus.sh)
#   FMU_DIR=/some/dir bash scripts/campaign_cost.sh   another build of the pair
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
command -v valgrind >/dev/null || { echo "campaign_cost: valgrind is missing (scripts/setup.sh)" >&2; exit 2; }
DIR="${FMU_DIR:-dist}"
for f in "$DIR/QuadrotorPlant.fmu" "$DIR/QuadrotorController.fmu"; do
    [ -f "$f" ] || { echo "campaign_cost: $f is missing: run scripts/build_fmus.sh" >&2; exit 2; }
done
fly='
import json, sys
import quadsim_native
from quadsim import scenario as sc
from quadsim.metrics import FLIGHT_COLUMNS
s = sc.load_scenario("scenarios/paper_mission.json", check=False)
s = {k: v for k, v in s.items() if k != "fmi_version"}
s["duration"] = float(sys.argv[1])
d = sys.argv[2]
ns = quadsim_native.NativeSession(fmus={"plant": f"{d}/QuadrotorPlant.fmu",
                                        "controller": f"{d}/QuadrotorController.fmu"},
                                  presets_dir=str(sc.PRESETS))
r = ns.fly(json.dumps(s), list(FLIGHT_COLUMNS))
assert r["ok"] and r["rows"] == round(s["duration"] / s["step"]) + 1, (r["ok"], r["rows"])
ns.close()
'
irs() {  # irs SECONDS -> instructions inside cosim::stepping::run
    local n
    n="$(PYTHONHASHSEED=0 valgrind --tool=callgrind --callgrind-out-file=/dev/null \
            --collect-atstart=no '--toggle-collect=*cosim*stepping*run*' \
            .venv/bin/python -c "$fly" "$1" "$DIR" 2>&1 | awk '/refs:/ {gsub(",", "", $NF); print $NF}')"
    [ -n "$n" ] || { echo "campaign_cost: no callgrind total for $1 s" >&2; exit 1; }
    echo "$n"
}
a="$(irs 1)"; b="$(irs 11)"
echo "campaign flight ($DIR): $(( (b - a) / 10000 )) instructions per step (1 s: $a, 11 s: $b)"
