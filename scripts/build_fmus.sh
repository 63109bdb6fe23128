#!/usr/bin/env bash
# Release build and packaging of the workspace's FMUs into dist/<ModelIdentifier>.fmu, each
# with binaries/linux64/<id>.so and binaries/win64/<id>.dll (docs/platforms.md).
#
#   1. fmu-tool (the model registry, fmu-tool/src/lib.rs) is built first; `fmu-tool check`:
#      the checked-in modelDescription/<id>.xml must equal the generated one; `fmu-tool docs`
#      writes target/fmu-docs/<id>/index.html; `fmu-tool list` names the crates to build;
#   2. linux64: the cdylibs with the `export` feature on the rustup toolchain (target/release),
#      copied aside at once (building fmu-tool rebuilds the model crates without `export`);
#   3. win64: the same crates cross-built for x86_64-pc-windows-gnu with Debian's rustc 1.96
#      and mingw-w64 (set up by scripts/setup.sh in .toolchains/rust-win64), std built from
#      source (-Z build-std), in target/win64 so the linux64 build is never invalidated;
#   4. `fmu-tool pack`: checks each binary's format and its 34 FMI 2.0 exports and writes the
#      deterministic archives; then scripts/build_ssp.py packs the closed loop.
#
#   FMU_SKIP_WIN64=1 bash scripts/build_fmus.sh    quick local build, linux64 only
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[build_fmus] %s\n' "$*"; }

PY="$ROOT/.venv/bin/python"
[ -x "$PY" ] || PY=python3

log "building fmu-tool"
cargo build --release -q -p fmu-tool
TOOL="$ROOT/target/release/fmu-tool"

log "checking modelDescription/*.xml against the variable tables (fmu-tool check)"
if ! "$TOOL" check; then
    log "error: a modelDescription/<id>.xml is out of date (see above): run scripts/gen_model_description.sh"
    exit 1
fi
log "writing target/fmu-docs/<id>/index.html (fmu-tool docs)"
"$TOOL" docs

pkgs=(); feats=(); libs=()
while read -r id crate; do
    pkgs+=(-p "$crate"); feats+=("$crate/export"); libs+=("${crate//-/_}")
done < <("$TOOL" list)
features="$(IFS=,; echo "${feats[*]}")"
log "FMUs: $("$TOOL" list | tr '\n' ' ')"

STAGE="$ROOT/target/fmu-stage"
rm -rf "$STAGE"; mkdir -p "$STAGE/linux64"

log "linux64: cargo build --release ${pkgs[*]} --features $features"
cargo build --release "${pkgs[@]}" --features "$features"
for l in "${libs[@]}"; do cp "target/release/lib$l.so" "$STAGE/linux64/"; done
platforms=(linux64="$STAGE/linux64")

if [ "${FMU_SKIP_WIN64:-0}" = 1 ]; then
    log "win64: skipped (FMU_SKIP_WIN64=1): the FMUs carry linux64 only"
else
    TC="$ROOT/.toolchains/rust-win64/usr"
    if [ ! -x "$TC/bin/cargo" ] || ! command -v x86_64-w64-mingw32-gcc >/dev/null; then
        log "error: the win64 toolchain is missing: run scripts/setup.sh (or FMU_SKIP_WIN64=1)"
        exit 1
    fi
    TRIPLE=x86_64-pc-windows-gnu
    log "win64: $TC/bin/cargo build --release --target $TRIPLE -Z build-std (target/win64)"
    t0=$SECONDS
    (
        export LD_LIBRARY_PATH="$TC/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
        export RUSTC="$TC/bin/rustc" RUSTDOC="$TC/bin/rustdoc"
        # -Z build-std on a stable compiler (Debian's rustc-web is a release build)
        export RUSTC_BOOTSTRAP=1
        export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc
        # bindgen (fmi-sys) parses the mingw headers; clang needs gcc's mm_malloc.h for them
        BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-isystem $(x86_64-w64-mingw32-gcc -print-file-name=include)"
        export BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu
        # the DLL without DWARF (the code is the same; 11 MB -> a third), and none generated:
        # debug info does not change the code, and not writing it for std and every
        # dependency shortens the cold build
        export CARGO_PROFILE_RELEASE_DEBUG=0 CARGO_PROFILE_RELEASE_STRIP=debuginfo
        "$TC/bin/cargo" build --release -Z build-std=std,panic_unwind --target "$TRIPLE" \
            --target-dir target/win64 "${pkgs[@]}" --features "$features"
    )
    mkdir -p "$STAGE/win64"
    for l in "${libs[@]}"; do cp "target/win64/$TRIPLE/release/$l.dll" "$STAGE/win64/"; done
    log "win64: built in $((SECONDS - t0)) s"
    platforms+=(win64="$STAGE/win64")
fi

"$TOOL" pack --out dist "${platforms[@]}"
if [ -f dist/QuadrotorPlant.fmu ] && [ -f dist/QuadrotorController.fmu ]; then
    log "packing the closed loop: dist/QuadrotorClosedLoop.ssp"
    "$PY" scripts/build_ssp.py --dist dist
fi
log "done: $(cd dist && ls -1 *.fmu *.ssp 2>/dev/null | tr '\n' ' ')"
