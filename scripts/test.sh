#!/usr/bin/env bash
# The project's test command (CI runs it through .ci/run). Stops at the first failure.
#
#   setup -> cargo fmt --check -> clippy (default features, then --all-features)
#   -> build_fmus (release, packs dist/*.fmu) -> cargo test --workspace -> pytest tests
#
# Exits non-zero when anything fails or when pytest collected no test.
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

START=$SECONDS
STAGES=0
stage() {
    local name="$1"; shift
    local t0=$SECONDS
    printf '\n==== [test.sh] %s\n' "$name"
    "$@"
    local rc=$?
    if [ $rc -ne 0 ]; then
        printf '\n[test.sh] FAILED at "%s" (exit %d) after %d s\n' "$name" "$rc" "$((SECONDS - START))"
        exit "$rc"
    fi
    STAGES=$((STAGES + 1))
    printf '==== [test.sh] %s: ok (%d s)\n' "$name" "$((SECONDS - t0))"
}

pytest_suite() {
    .venv/bin/python -m pytest tests -q "$@"
    local rc=$?
    if [ $rc -eq 5 ]; then
        echo "[test.sh] pytest collected no test: treated as a failure"
        return 1
    fi
    return $rc
}

stage "setup" bash scripts/setup.sh
stage "cargo fmt --check" cargo fmt --all -- --check
stage "cargo clippy" cargo clippy --workspace --all-targets -- -D warnings
stage "cargo clippy --all-features" cargo clippy --workspace --all-targets --all-features -- -D warnings
stage "build_fmus" bash scripts/build_fmus.sh
stage "cargo test" cargo test --workspace
stage "pytest" pytest_suite

printf '\n[test.sh] all %d stages passed in %d s\n' "$STAGES" "$((SECONDS - START))"
