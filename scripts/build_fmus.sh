#!/usr/bin/env bash
# Release build and packaging of the workspace's FMUs into dist/<ModelIdentifier>.fmu, each
# with binaries/linux64/<id>.so, binaries/win64/<id>.dll and binaries/aarch64-linux/<id>.so, and
# dist/fmi3/<ModelIdentifier>.fmu with the same binaries (docs/platforms.md).
#
#   1. fmu-tool (the model registry, fmu-tool/src/lib.rs) is built first; `fmu-tool check`:
#      the checked-in modelDescription/<id>.xml must equal the generated one; `fmu-tool docs`
#      writes target/fmu-docs/<id>/index.html; `fmu-tool list` names the crates to build;
#   2. linux64: the cdylibs with the `export` feature on the rustup toolchain, in the `ship`
#      profile (Cargo.toml: release with fat LTO and one codegen unit; target/ship), copied
#      aside at once;
#   3. win64 and aarch64-linux: the same crates cross-built in one cargo run for
#      x86_64-pc-windows-gnu (mingw-w64 as linker) and aarch64-unknown-linux-gnu (Debian's
#      gcc-aarch64-linux-gnu as linker) with Debian's rustc 1.96 (set up by scripts/setup.sh in
#      .toolchains/rust-cross), std built from source (-Z build-std), in target/cross so the
#      linux64 build is never invalidated;
#   4. `fmu-tool pack`: checks each binary's format, instruction set and its 34 FMI 2.0 and 75
#      FMI 3.0 exports and writes the deterministic archives; then scripts/build_ssp.py packs
#      the closed loop (QuadrotorClosedLoop.ssp) and the loop in wind (QuadrotorClosedLoopWind.ssp).
#
#   FMU_SKIP_WIN64=1 FMU_SKIP_AARCH64=1 bash scripts/build_fmus.sh    quick, linux64 only
#   FMU_SKIP_CROSS=1 bash scripts/build_fmus.sh                       the same, in one switch
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
log() { printf '[build_fmus] %s\n' "$*"; }
if [ "${FMU_SKIP_CROSS:-0}" = 1 ]; then FMU_SKIP_WIN64=1; FMU_SKIP_AARCH64=1; fi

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

log "linux64: cargo build --profile ship ${pkgs[*]} --features $features"
cargo build --profile ship "${pkgs[@]}" --features "$features"
for l in "${libs[@]}"; do cp "target/ship/lib$l.so" "$STAGE/linux64/"; done
platforms=(linux64="$STAGE/linux64")

# --- the cross platforms: win64 and aarch64-linux, one cargo run (Debian's rustc, std from source)
cross=()      # "<platform> <triple> <linker> <the switch that skips it>"
if [ "${FMU_SKIP_WIN64:-0}" = 1 ]; then
    log "win64: skipped (FMU_SKIP_WIN64=1)"
else
    cross+=("win64 x86_64-pc-windows-gnu x86_64-w64-mingw32-gcc FMU_SKIP_WIN64")
fi
if [ "${FMU_SKIP_AARCH64:-0}" = 1 ]; then
    log "aarch64-linux: skipped (FMU_SKIP_AARCH64=1)"
else
    cross+=("aarch64-linux aarch64-unknown-linux-gnu aarch64-linux-gnu-gcc FMU_SKIP_AARCH64")
fi
if [ ${#cross[@]} -gt 0 ]; then
    TC="$ROOT/.toolchains/rust-cross/usr"
    targets=(); names=(); linkers=()
    for c in "${cross[@]}"; do
        read -r plat triple linker skip <<< "$c"
        if [ ! -x "$TC/bin/cargo" ] || ! command -v "$linker" >/dev/null; then
            log "error: the $plat toolchain is missing: run scripts/setup.sh (or $skip=1)"
            exit 1
        fi
        targets+=(--target "$triple"); names+=("$plat")
        # cargo's linker variable of the target: CARGO_TARGET_<TRIPLE in capitals>_LINKER
        linkers+=("CARGO_TARGET_$(echo "$triple" | tr 'a-z-' 'A-Z_')_LINKER=$linker")
    done
    log "${names[*]}: $TC/bin/cargo build --profile ship ${targets[*]} -Z build-std (target/cross)"
    t0=$SECONDS
    (
        export LD_LIBRARY_PATH="$TC/lib/x86_64-linux-gnu${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
        export RUSTC="$TC/bin/rustc" RUSTDOC="$TC/bin/rustdoc"
        # -Z build-std on a stable compiler (Debian's rustc-web is a release build)
        export RUSTC_BOOTSTRAP=1
        export "${linkers[@]}"
        # bindgen (fmi-sys) parses the target's C headers: mingw's (clang needs gcc's
        # mm_malloc.h for them) and the aarch64 glibc's of Debian's cross libc6-dev
        if command -v x86_64-w64-mingw32-gcc >/dev/null; then
            BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu="-isystem $(x86_64-w64-mingw32-gcc -print-file-name=include)"
            export BINDGEN_EXTRA_CLANG_ARGS_x86_64_pc_windows_gnu
        fi
        export BINDGEN_EXTRA_CLANG_ARGS_aarch64_unknown_linux_gnu="--sysroot=/usr/aarch64-linux-gnu"
        # the binaries without DWARF (the code is the same; the DLL 11 MB -> a third), and none
        # generated: debug info does not change the code, and not writing it for std and
        # every dependency shortens the cold build
        export CARGO_PROFILE_SHIP_DEBUG=0 CARGO_PROFILE_SHIP_STRIP=debuginfo
        "$TC/bin/cargo" build --profile ship -Z build-std=std,panic_unwind "${targets[@]}" \
            --target-dir target/cross "${pkgs[@]}" --features "$features"
    )
    for c in "${cross[@]}"; do
        read -r plat triple _ _ <<< "$c"
        mkdir -p "$STAGE/$plat"
        for l in "${libs[@]}"; do
            if [ "$plat" = win64 ]; then f="$l.dll"; else f="lib$l.so"; fi
            cp "target/cross/$triple/ship/$f" "$STAGE/$plat/"
        done
        platforms+=("$plat=$STAGE/$plat")
    done
    log "${names[*]}: built in $((SECONDS - t0)) s"
fi

"$TOOL" pack --out dist "${platforms[@]}"
if [ -f dist/QuadrotorPlant.fmu ] && [ -f dist/QuadrotorController.fmu ]; then
    log "packing the closed loop: dist/QuadrotorClosedLoop.ssp"
    "$PY" scripts/build_ssp.py --dist dist
    if [ -f dist/QuadrotorWind.fmu ]; then
        log "packing the closed loop in wind: dist/QuadrotorClosedLoopWind.ssp"
        "$PY" scripts/build_ssp.py --dist dist --system systems/quadrotor_wind.json
    fi
fi
log "done: $(cd dist && ls -1 *.fmu *.ssp 2>/dev/null | tr '\n' ' ')"
