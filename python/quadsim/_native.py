"""The native module ``quadsim_native`` (crate ``pyengine``), which holds the flight contract
written once in Rust (scenario, start values, reference, clock, metrics, verdict) and the
native engine. quadsim needs it: ``bash scripts/setup.sh`` builds and installs it."""

from __future__ import annotations

try:
    import quadsim_native as native
except ImportError as e:   # pragma: no cover (an installation without the native module)
    raise ImportError(
        "quadsim needs its native module quadsim_native (the Rust master's scenario, metrics "
        f"and loop), which is not installed ({e}): run `bash scripts/setup.sh` (or "
        "`pip install ./pyengine` into this environment)") from None

__all__ = ["native"]
