#!/usr/bin/env bash
# Set up a fresh machine for this workspace (idempotent; a second run does nothing).
#
#  - libclang-dev (fmi-sys runs bindgen at build time), via apt when missing;
#  - the win64 cross build (docs/platforms.md): Debian's mingw-w64 gcc and wine64 via apt, and
#    a Rust compiler + std source from Debian (bookworm-security's rustc-web 1.96, pinned
#    below) fetched with `apt-get download` and unpacked into .toolchains/rust-win64 (they
#    conflict with Debian's rustc, so they are not installed); skipped with FMU_SKIP_WIN64=1;
#  - .venv at the repository root with the pinned requirements.txt (Python 3.11), and the
#    project's Python package `quadsim` (pyproject.toml, python/quadsim) installed into it in
#    editable mode, with its console commands (quadsim-fly, quadsim-compare, ...).
#  - the native engine quadsim_native (pip install ./pyengine: PyO3 + maturin) into .venv.
#
# The venv is reinstalled only when requirements.txt changed: its sha256 is kept in
# .venv/.requirements.sha256 after a successful install.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

log() { printf '[setup] %s\n' "$*"; }

# --- system packages -------------------------------------------------------------------
# libclang-dev: fmi-sys runs bindgen at build time; valgrind: scripts/memcheck.sh and the
# short memcheck of tests/test_abi_suite.py; gcc builds its C driver.
WANT_PKGS=(libclang-dev valgrind gcc)
if [ "${FMU_SKIP_WIN64:-0}" != 1 ]; then
    # win64: the linker, and wine to run the Windows-side test (tests/test_win64.py)
    WANT_PKGS+=(gcc-mingw-w64-x86-64 wine64)
fi
missing=()
for pkg in "${WANT_PKGS[@]}"; do
    if dpkg -s "$pkg" >/dev/null 2>&1; then
        log "$pkg: installed"
    else
        missing+=("$pkg")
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
if command -v rustup >/dev/null 2>&1; then
    for comp in rustfmt clippy; do
        if ! rustup component list --installed 2>/dev/null | grep -q "^${comp}"; then
            log "rustup: adding component ${comp}"
            rustup component add "${comp}"
        fi
    done
fi

# --- win64 Rust toolchain (Debian packages, unpacked, never installed) -----------------
# Pinned: a change here is a new toolchain; .toolchains/rust-win64/.packages records what was
# unpacked, so a second run does nothing. rustc needs libLLVM and cargo libgit2 (and theirs),
# unpacked alongside. Bookworm's own libstd-rust-dev-windows is rustc 1.63: too old for our
# dependencies, so std is built from rust-web-src (-Z build-std, scripts/build_fmus.sh).
WIN64_DEBS=(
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
TC="$ROOT/.toolchains/rust-win64"
if [ "${FMU_SKIP_WIN64:-0}" = 1 ]; then
    log "win64 toolchain: skipped (FMU_SKIP_WIN64=1)"
elif [ -f "$TC/.packages" ] && [ "$(cat "$TC/.packages")" = "${WIN64_DEBS[*]}" ]; then
    log "win64 toolchain: up to date (.toolchains/rust-win64)"
else
    log "win64 toolchain: fetching ${#WIN64_DEBS[@]} Debian packages into .toolchains/rust-win64"
    rm -rf "$TC"
    mkdir -p "$TC/debs"
    chmod 777 "$TC/debs"  # apt's _apt user downloads into it
    if ! (cd "$TC/debs" && apt-get download -q "${WIN64_DEBS[@]}"); then
        # try once more after refreshing the package lists (a fresh machine has none)
        SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
        $SUDO apt-get update -q
        if ! (cd "$TC/debs" && apt-get download -q "${WIN64_DEBS[@]}"); then
            log "error: cannot fetch the pinned win64 toolchain packages (${WIN64_DEBS[*]})."
            log "       Debian may have replaced these versions: 'apt-cache policy rustc-web' shows"
            log "       what is there now; update WIN64_DEBS in scripts/setup.sh (docs/platforms.md)."
            log "       FMU_SKIP_WIN64=1 builds linux64 only."
            exit 1
        fi
    fi
    for deb in "$TC"/debs/*.deb; do dpkg-deb -x "$deb" "$TC"; done
    rm -rf "$TC/debs"
    export LD_LIBRARY_PATH="$TC/usr/lib/x86_64-linux-gnu"
    "$TC/usr/bin/rustc" --version >/dev/null && "$TC/usr/bin/cargo" --version >/dev/null || {
        log "error: the unpacked win64 toolchain does not run (see above)"; exit 1; }
    [ -f "$TC/usr/lib/rustlib/src/rust/library/Cargo.lock" ] || {
        log "error: rust-web-src did not provide library/Cargo.lock"; exit 1; }
    echo "${WIN64_DEBS[*]}" > "$TC/.packages"
    log "win64 toolchain: $("$TC/usr/bin/rustc" --version)"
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

# --- the native engine (quadsim_native, crate pyengine/) -----------------------------------
# Built by maturin (pinned in pyengine/pyproject.toml) from the Rust master's loop; rebuilt
# only when its sources changed: the sha256 of every file it is built from is kept in
# .venv/.pyengine.sha256 after a successful install. QUADSIM_SKIP_NATIVE=1 skips it.
NSTAMP="$VENV/.pyengine.sha256"
if [ "${QUADSIM_SKIP_NATIVE:-0}" = 1 ]; then
    log "native engine: skipped (QUADSIM_SKIP_NATIVE=1)"
else
    nwant="$( { find pyengine master cosim -type f \( -name '*.rs' -o -name '*.toml' \) \
                   -not -path '*/target/*' | LC_ALL=C sort | xargs sha256sum;
               sha256sum Cargo.toml Cargo.lock wiring.json; } | sha256sum | cut -d' ' -f1)"
    if [ -f "$NSTAMP" ] && [ "$(cat "$NSTAMP")" = "$nwant" ] \
            && "$VENV/bin/python" -c 'import quadsim_native' 2>/dev/null; then
        log "native engine: up to date (quadsim_native in .venv)"
    else
        log "native engine: building and installing ./pyengine into .venv (maturin, cargo --release)"
        "$VENV/bin/python" -m pip install -q --disable-pip-version-check --force-reinstall \
            --no-deps ./pyengine
        "$VENV/bin/python" -c 'import quadsim_native; quadsim_native.NativeSession'
        echo "$nwant" > "$NSTAMP"
    fi
fi

log "done"
