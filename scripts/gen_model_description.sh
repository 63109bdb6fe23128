#!/usr/bin/env bash
# Regenerate modelDescription/<id>.xml (checked in) and target/fmu-docs/<id>/index.html from
# the variable tables of the model crates. Commit the XML afterwards.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
cargo run --release -q -p fmu-tool -- gen
