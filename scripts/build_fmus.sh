#!/usr/bin/env bash
# Release build and packaging of the workspace's FMUs into dist/<ModelIdentifier>.fmu.
#
#   1. fmu-tool check: the checked-in modelDescription/<id>.xml must equal the generated one;
#   2. fmu-tool docs:  target/fmu-docs/<id>/index.html;
#   3. the cdylibs with the `export` feature (LAST: building fmu-tool rebuilds the model
#      crates without it and may overwrite target/release/lib*.so), copied aside at once;
#   4. scripts/package_fmu.py zips modelDescription.xml, binaries/linux64/<id>.so and
#      documentation/index.html.
#
# Packs every FMU whose modelDescription/<id>.xml is checked in.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[build_fmus] %s\n' "$*"; }

PY="$ROOT/.venv/bin/python"
[ -x "$PY" ] || PY=python3

# model identifier -> crate (the library is target/release/lib<crate with _>.so)
declare -A CRATE=( [QuadrotorPlant]=fmu-plant [QuadrotorController]=fmu-controller )
IDS=()
for id in QuadrotorPlant QuadrotorController; do
    if [ -f "modelDescription/$id.xml" ]; then IDS+=("$id"); fi
done
if [ ${#IDS[@]} -eq 0 ]; then
    log "error: no modelDescription/<id>.xml is checked in: run scripts/gen_model_description.sh"
    exit 1
fi
log "FMUs to pack: ${IDS[*]}"

log "checking modelDescription/*.xml against the variable tables (fmu-tool check)"
if ! cargo run --release -q -p fmu-tool -- check; then
    log "error: a modelDescription/<id>.xml is out of date (see above): run scripts/gen_model_description.sh"
    exit 1
fi

log "writing target/fmu-docs/<id>/index.html (fmu-tool docs)"
cargo run --release -q -p fmu-tool -- docs

pkgs=(); feats=()
for id in "${IDS[@]}"; do
    pkgs+=(-p "${CRATE[$id]}"); feats+=("${CRATE[$id]}/export")
done
features="$(IFS=,; echo "${feats[*]}")"
log "building the shared libraries: cargo build --release ${pkgs[*]} --features $features"
cargo build --release "${pkgs[@]}" --features "$features"

STAGE="$ROOT/target/fmu-stage"
rm -rf "$STAGE"; mkdir -p "$STAGE"
for id in "${IDS[@]}"; do
    lib="target/release/lib${CRATE[$id]//-/_}.so"
    if [ ! -f "$lib" ]; then log "error: $lib was not built"; exit 1; fi
    cp "$lib" "$STAGE/$id.so"
done

mkdir -p dist
for id in "${IDS[@]}"; do
    "$PY" scripts/package_fmu.py --id "$id" --lib "$STAGE/$id.so" --crate "${CRATE[$id]}" --out dist
done
if [ -f dist/QuadrotorPlant.fmu ] && [ -f dist/QuadrotorController.fmu ]; then
    log "packing the closed loop: dist/QuadrotorClosedLoop.ssp"
    "$PY" scripts/build_ssp.py --dist dist
fi
log "done: $(cd dist && ls -1 *.fmu *.ssp 2>/dev/null | tr '\n' ' ')"
