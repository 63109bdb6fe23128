#!/usr/bin/env bash
# Performance measurements of the quadrotor FMUs (docs/performance.md explains the table).
#
#   bash scripts/bench.sh              the quick table: mission levels, masters, scaling, memory
#   bash scripts/bench.sh --criterion  also `cargo bench -p bench` (criterion, statistics; ~4 min)
#   bash scripts/bench.sh --peers      also scripts/peers/run_peers.sh (RotorPy, pythonfmu, numpy)
#   bash scripts/bench.sh --instructions  also instructions per step under callgrind (valgrind;
#                                      deterministic, the noise-free comparison of the levels)
#
# Rows (microseconds per 1 ms communication step of the paper mission, plant + controller):
#   (a0) models    the two model crates' Model methods, no FMI layer        target/release/mission
#   (a)  instance  through fmi_cs::Instance, no FFI (tests/common wiring)  target/release/mission
#   (a') abi       through the C entry points fmi_cs::abi, in process      target/release/mission
#   (b)  quadsim   the native Rust master (fmi crate, dlopen of dist/*.fmu), CSV off / every step
#   (c)  fmpy      the fmpy master python/quadsim run_scenario (in memory, no CSV, no figures)
# Masters: (T(mission) - T(1 s mission)) / steps, so loading the FMUs cancels out.
# Timings taken while other processes compile or test are noisy: the script says when cargo
# runs; re-run on a quiet machine for the final table.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[bench] %s\n' "$*" >&2; }

CRITERION=0; PEERS=0; INSTR=()
for a in "$@"; do
    case "$a" in
        --criterion) CRITERION=1 ;;
        --peers) PEERS=1 ;;
        --instructions) INSTR=(--instructions) ;;
        -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
        *) log "unknown option $a"; exit 2 ;;
    esac
done

noise() {
    local n; n="$(pgrep -c cargo || true)"
    if [ "${n:-0}" -gt 0 ]; then log "warning: $n other cargo process(es) running: timings are noisy"; fi
    log "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
}

log "building target/release/{mission,mem} (cargo build --release -p bench)"
cargo build --release -q -p bench --bins
# always (incremental): a stale quadsim from an older tree would time old code
log "building target/release/quadsim (cargo build --release -p master)"
cargo build --release -q -p master --bin quadsim || log "quadsim does not build: row (b) is skipped"
# the FMUs from this tree (about 10 s when they are up to date): never time stale binaries
log "packing dist/*.fmu from this tree (scripts/build_fmus.sh)"
bash scripts/build_fmus.sh >&2
PY="$ROOT/.venv/bin/python"; [ -x "$PY" ] || PY=python3

echo "## machine"
echo
echo '```'
lscpu | grep -E '^(Architecture|Model name|CPU\(s\)|Thread|Core|Socket|CPU max MHz|L1d|L2|L3)' || true
free -h
echo "rustc: $(rustc --version)"
echo '```'
echo
noise

"$PY" scripts/peers/bench_table.py "${INSTR[@]}"
noise

if [ "$CRITERION" = 1 ]; then
    log "cargo bench -p bench (criterion)"
    cargo bench -q -p bench 2>&1 | grep -vE '^(Gnuplot|Benchmarking|Warning: Unable)' >&2
fi
if [ "$PEERS" = 1 ]; then
    echo "## peers"
    echo
    echo '```'
    bash scripts/peers/run_peers.sh
    echo '```'
fi
