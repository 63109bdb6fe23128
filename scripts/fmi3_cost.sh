#!/usr/bin/env bash
# Instructions per closed-loop step of the FMI 2.0 and the FMI 3.0 pair under the Rust master
# (callgrind: deterministic, no timing noise). Each pair flies the paper mission for 1 s and for
# 10 s at 1 ms with one output row per second; (I(10 s) - I(1 s)) / 9000 is the cost of one
# step, without loading, instantiation and initialization (docs/fmi3.md, docs/performance.md).
#
#   bash scripts/fmi3_cost.sh        needs target/release/quadsim and dist/, dist/fmi3/
#                                    (scripts/build_fmus.sh; cargo build --release -p master)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
QS="$ROOT/target/release/quadsim"
command -v valgrind >/dev/null || { echo "fmi3_cost: valgrind is missing (scripts/setup.sh)" >&2; exit 2; }
[ -x "$QS" ] || cargo build --release -q -p master
for f in dist/QuadrotorPlant.fmu dist/fmi3/QuadrotorPlant.fmu; do
    [ -f "$f" ] || { echo "fmi3_cost: $f is missing: run scripts/build_fmus.sh" >&2; exit 2; }
done
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
for t in 1 10; do
    printf '{"name": "cost%s", "duration": %s.0, "step": 0.001, "output_interval": 1.0}\n' "$t" "$t" \
        > "$TMP/cost$t.json"
done
irs() {  # irs VERSION SECONDS -> total instructions of the run
    # (a 1 s flight has no rows in the verdict's window: quadsim exits 3, which is fine here)
    local n
    n="$( { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$QS" -q \
              --fmi-version "$1" --out "$TMP/out" "$TMP/cost$2.json" 2>&1 || true; } \
          | awk '/refs:/ {gsub(",", "", $NF); print $NF}')"
    [ -n "$n" ] || { echo "fmi3_cost: no callgrind total for FMI $1, $2 s" >&2; exit 1; }
    echo "$n"
}
declare -A per
for v in 2.0 3.0; do
    a="$(irs "$v" 1)"; b="$(irs "$v" 10)"
    per[$v]=$(( (b - a) / 9000 ))
    echo "FMI $v: ${per[$v]} instructions per step (1 s: $a, 10 s: $b)"
done
awk -v a="${per[2.0]}" -v b="${per[3.0]}" \
    'BEGIN { printf "FMI 3.0 / FMI 2.0: %.4f (%+.2f %%)\n", b / a, 100 * (b / a - 1) }'
