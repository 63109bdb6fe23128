#!/usr/bin/env bash
# Set up a fresh machine for this workspace (idempotent; a second run does nothing).
#
#   bash scripts/setup.sh         everything: what main.sh, test.sh and CI need
#   bash scripts/setup.sh host    only what building the host's FMUs (linux64) and flying them
#                                 need (quadsim_native too: quadsim's scenario and metrics are
#                                 its code): scripts/main.sh's first phase
#
#  - libclang-dev (fmi-sys runs bindgen at build time) and gcc, via apt when missing;
#    valgrind for the memory checks;
#  - the cross builds (docs/platforms.md): for win64 Debian's mingw-w64 gcc and wine64, for
#    aarch64-linux Debian's gcc-aarch64-linux-gnu (the linker and the aarch64 glibc, pinned
#    below) and qemu-user (to run the aarch64 test importer), via apt; and one Rust compiler +
#    std source for both from Debian (bookworm-security's rustc-web 1.96, pinned below) fetched
#    with `apt-get download` and unpacked into .toolchains/rust-cross (they conflict with
#    Debian's rustc, so they are not installed); FMU_SKIP_WIN64=1 / FMU_SKIP_AARCH64=1 skip a
#    platform, FMU_SKIP_CROSS=1 both;
#  - .venv at the repository root with the pinned requirements.txt (Python 3.11), and the
#    project's Python package `quadsim` (pyproject.toml, python/quadsim) installed into it in
#    editable mode, with its console commands (quadsim-fly, quadsim-compare, ...).
#  - the native engine quadsim_native (pip install ./pyengine: PyO3 + maturin) into .venv,
#    before the package: quadsim needs it (its scenario, start values, figures of merit and
#    verdict are the Rust master's code, quadsim_native), in both modes.
#
# The venv is reinstalled only when requirements.txt changed: its sha256 is kept in
# .venv/.requirements.sha256 after a successful install.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

log() { printf '[setup] %s\n' "$*"; }

MODE="${1:-all}"
case "$MODE" in
    all) ;;
    host) FMU_SKIP_WIN64=1; FMU_SKIP_AARCH64=1 ;;
    *) echo "usage: bash scripts/setup.sh [host]" >&2; exit 2 ;;
esac
if [ "${FMU_SKIP_CROSS:-0}" = 1 ]; then FMU_SKIP_WIN64=1; FMU_SKIP_AARCH64=1; fi

# --- system packages -------------------------------------------------------------------
# libclang-dev: fmi-sys runs bindgen at build time; valgrind: scripts/memcheck.sh and the
# short memcheck of tests/test_abi_suite.py; gcc builds its C driver.
WANT_PKGS=(libclang-dev gcc)
[ "$MODE" = host ] || WANT_PKGS+=(valgrind)
if [ "${FMU_SKIP_WIN64:-0}" != 1 ]; then
    # win64: the linker, and wine to run the Windows-side test (tests/test_platforms.py)
    WANT_PKGS+=(gcc-mingw-w64-x86-64 wine64)
fi
if [ "${FMU_SKIP_AARCH64:-0}" != 1 ]; then
    # aarch64-linux: the linker with the aarch64 glibc it links against (pinned: they make
    # the binary; bookworm's main archive, which point releases do not change), and qemu-user
    # to run the aarch64 test importer (tests/test_platforms.py)
    WANT_PKGS+=(gcc-aarch64-linux-gnu=4:12.2.0-3 binutils-aarch64-linux-gnu=2.40-2
                libc6-dev-arm64-cross=2.36-8cross1 qemu-user)
fi
missing=()
for want in "${WANT_PKGS[@]}"; do
    pkg="${want%%=*}"
    have="$(dpkg-query -W -f='${Status} ${Version}' "$pkg" 2>/dev/null || true)"
    if [ "$want" = "$pkg" ] && [[ "$have" == "install ok installed"* ]]; then
        log "$pkg: installed"
    elif [ "$want" != "$pkg" ] && [ "$have" = "install ok installed ${want#*=}" ]; then
        log "$pkg: installed (${want#*=})"
    else
        missing+=("$want")
    fi
done
if [ ${#missing[@]} -gt 0 ]; then
    log "installing ${missing[*]} (apt-get)"
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    export DEBIAN_FRONTEND=noninteractive
    $SUDO apt-get update -q
    $SUDO apt-get install -y -q "${missing[@]}"
fi

# --- Rust components used by scripts/test.sh --------------------------------------------
if [ "$MODE" != host ] && command -v rustup >/dev/null 2>&1; then
    for comp in rustfmt clippy; do
        if ! rustup component list --installed 2>/dev/null | grep -q "^${comp}"; then
            log "rustup: adding component ${comp}"
            rustup component add "${comp}"
        fi
    done
fi

# --- the cross Rust toolchain (Debian packages, unpacked, never installed) --------------
# One compiler for win64 and aarch64-linux: it builds std for each target from source.
# Pinned: a change here is a new toolchain; .toolchains/rust-cross/.packages records what was
# unpacked, so a second run does nothing. rustc needs libLLVM and cargo libgit2 (and theirs),
# unpacked alongside. Bookworm's own libstd-rust-dev-windows is rustc 1.63: too old for our
# dependencies, so std is built from rust-web-src (-Z build-std, scripts/build_fmus.sh).
CROSS_DEBS=(
    rustc-web=1.96.0+dfsg1-1~deb12u2
    cargo-web=1.96.0+dfsg1-1~deb12u2
    libstd-rust-web-1.96=1.96.0+dfsg1-1~deb12u2
    libstd-rust-web-dev=1.96.0+dfsg1-1~deb12u2
    rust-web-src=1.96.0+dfsg1-1~deb12u2
    libllvm22=1:22.1.8-1~deb12u1
    libgit2-1.5=1.5.1+ds-1+deb12u2
    libmbedtls14=2.28.3-1
    libmbedx509-1=2.28.3-1
    libmbedcrypto7=2.28.3-1
    libhttp-parser2.9=2.9.4-5
)
TC="$ROOT/.toolchains/rust-cross"
rm -rf "$ROOT/.toolchains/rust-win64"   # this toolchain's folder before aarch64-linux joined
if [ "${FMU_SKIP_WIN64:-0}" = 1 ] && [ "${FMU_SKIP_AARCH64:-0}" = 1 ]; then
    log "cross toolchain: skipped (FMU_SKIP_WIN64=1 FMU_SKIP_AARCH64=1)"
elif [ -f "$TC/.packages" ] && [ "$(cat "$TC/.packages")" = "${CROSS_DEBS[*]}" ]; then
    log "cross toolchain: up to date (.toolchains/rust-cross)"
else
    log "cross toolchain: fetching ${#CROSS_DEBS[@]} Debian packages into .toolchains/rust-cross"
    rm -rf "$TC"
    mkdir -p "$TC/debs"
    chmod 777 "$TC/debs"  # apt's _apt user downloads into it
    if ! (cd "$TC/debs" && apt-get download -q "${CROSS_DEBS[@]}"); then
        # try once more after refreshing the package lists (a fresh machine has none)
        SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
        $SUDO apt-get update -q
        if ! (cd "$TC/debs" && apt-get download -q "${CROSS_DEBS[@]}"); then
            log "error: cannot fetch the pinned cross toolchain packages (${CROSS_DEBS[*]})."
            log "       Debian may have replaced these versions: 'apt-cache policy rustc-web' shows"
            log "       what is there now; update CROSS_DEBS in scripts/setup.sh (docs/platforms.md)."
            log "       FMU_SKIP_CROSS=1 builds linux64 only."
            exit 1
        fi
    fi
    for deb in "$TC"/debs/*.deb; do dpkg-deb -x "$deb" "$TC"; done
    rm -rf "$TC/debs"
    export LD_LIBRARY_PATH="$TC/usr/lib/x86_64-linux-gnu"
    "$TC/usr/bin/rustc" --version >/dev/null && "$TC/usr/bin/cargo" --version >/dev/null || {
        log "error: the unpacked cross toolchain does not run (see above)"; exit 1; }
    [ -f "$TC/usr/lib/rustlib/src/rust/library/Cargo.lock" ] || {
        log "error: rust-web-src did not provide library/Cargo.lock"; exit 1; }
    echo "${CROSS_DEBS[*]}" > "$TC/.packages"
    log "cross toolchain: $("$TC/usr/bin/rustc" --version)"
fi

# --- Python venv -----------------------------------------------------------------------
PY="${PYTHON:-python3}"
VENV="$ROOT/.venv"
STAMP="$VENV/.requirements.sha256"
want="$(sha256sum requirements.txt | cut -d' ' -f1)"

pyver() { "$1" -c 'import sys; print("%d.%d" % sys.version_info[:2])' 2>/dev/null || true; }
if [ -x "$VENV/bin/python" ] && [ "$(pyver "$VENV/bin/python")" != "$(pyver "$PY")" ]; then
    log "$VENV was made with another Python: recreating it"
    rm -rf "$VENV"
fi
if [ ! -x "$VENV/bin/python" ]; then
    log "creating $VENV with $("$PY" --version 2>&1)"
    "$PY" -m venv "$VENV"
fi

if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$want" ]; then
    log "python requirements: up to date (.venv)"
else
    log "python requirements: installing requirements.txt into .venv"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check -r requirements.txt
    "$VENV/bin/python" -c 'import fmpy, numpy, scipy, matplotlib, pytest, lxml'
    echo "$want" > "$STAMP"
fi

# --- the native engine (quadsim_native, crate pyengine/) -----------------------------------
# Built by maturin (pinned in pyengine/pyproject.toml) from the Rust master's loop; rebuilt
# only when its sources changed: the sha256 of every file it is built from is kept in
# .venv/.pyengine.sha256 after a successful install. QUADSIM_SKIP_NATIVE=1 skips it (then
# `import quadsim` fails: its scenario and metrics are quadsim_native's).
NSTAMP="$VENV/.pyengine.sha256"
if [ "${QUADSIM_SKIP_NATIVE:-0}" = 1 ]; then
    log "native engine: skipped (QUADSIM_SKIP_NATIVE=1)"
else
    nwant="$( { find pyengine master cosim fmu-binary -type f \( -name '*.rs' -o -name '*.toml' \) \
                   -not -path '*/target/*' | LC_ALL=C sort | xargs sha256sum;
               sha256sum Cargo.toml Cargo.lock; } | sha256sum | cut -d' ' -f1)"
    if [ -f "$NSTAMP" ] && [ "$(cat "$NSTAMP")" = "$nwant" ] \
            && "$VENV/bin/python" -c 'import quadsim_native' 2>/dev/null; then
        log "native engine: up to date (quadsim_native in .venv)"
    else
        log "native engine: building and installing ./pyengine into .venv (maturin, cargo --profile ship)"
        "$VENV/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall \
            --no-deps ./pyengine
        "$VENV/bin/python" -c 'import quadsim_native; quadsim_native.NativeSession'
        echo "$nwant" > "$NSTAMP"
    fi
fi

# the package, editable: python/ stays the source; reinstalled when pyproject.toml changed
PKG_STAMP="$VENV/.pyproject.sha256"
pkg_want="$(cat pyproject.toml requirements.txt | sha256sum | cut -d' ' -f1)"
if [ -f "$PKG_STAMP" ] && [ "$(cat "$PKG_STAMP")" = "$pkg_want" ] \
        && (cd / && "$VENV/bin/python" -c 'import quadsim' 2>/dev/null); then
    log "python package quadsim: up to date (editable, python/quadsim)"
else
    log "python package quadsim: installing (pip install -e ., editable)"
    "$VENV/bin/python" -m pip install -q --disable-pip-version-check --no-deps \
        --no-build-isolation -e "$ROOT"
    (cd / && "$VENV/bin/python" -c 'import quadsim, quadsim.campaign')
    echo "$pkg_want" > "$PKG_STAMP"
fi

log "done"
