#!/usr/bin/env bash
# Set up a fresh machine for this workspace (idempotent; a second run does nothing).
#
#  - libclang-dev (fmi-sys runs bindgen at build time), via apt when missing;
#  - .venv at the repository root with the pinned requirements.txt (Python 3.11).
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
missing=()
for pkg in libclang-dev valgrind gcc; do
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

log "done"
