"""Figures of merit of one run: quadsim's summary.json (:func:`summarize`), the campaign's
per-flight table row (:func:`flight_row`), and the flight's verdict against its scenario's
limits (:func:`verdict`, docs/scenario-format.md "limits and the verdict").

Computed once, in Rust, for both masters: crate ``master`` (``master/src/metrics.rs``,
``verdict.rs``, the columns read in ``columns.rs``) through the native engine's
``quadsim_native.metrics``; this module passes a run's columns, rows and scenario on.

Windows: tracking and DO figures over t >= start + settle (settle = 10 s, or the campaign's
``settle_time``; the whole flight when it is not longer than settle); the DO figures also leave
out the 2 s after each disturbance jump at 50 s and 100 s. Roll, pitch and tilt over the whole
flight. The verdict's window is the scenario's own (``limits.after``, 2 s by default)."""

from __future__ import annotations

try:
    from quadsim_native import metrics as _m
except ImportError as e:   # not installed, or a build from before the metrics moved to Rust
    raise ImportError(f"quadsim.metrics needs the native engine quadsim_native ({e}): run "
                      "`bash scripts/setup.sh` (it builds it from pyengine/ into .venv)") from None

SETTLE = _m.SETTLE
JUMPS = _m.JUMPS
JUMP_EXCLUDE = _m.JUMP_EXCLUDE
AXES = _m.AXES
ANGLES = _m.ANGLES
ESTIMATES = _m.ESTIMATES              # controller estimate -> plant true state
DISTURBANCES = _m.DISTURBANCES
FLIGHT_COLUMNS = _m.FLIGHT_COLUMNS    # the columns the campaign's row needs
VERDICT_COLUMNS = _m.VERDICT_COLUMNS  # the columns the verdict reads
TRACKING_COLUMNS = _m.TRACKING_COLUMNS  # the true position, the reference (the limits' columns)
LIMIT_MESSAGES = _m.LIMIT_MESSAGES


def settle_time(s, settle=SETTLE) -> float:
    """The take-off left out of the metrics: ``settle``, or 0 for a flight not longer than it."""
    return _m.settle_time(s["duration"], settle)


def tracking(res, settle=SETTLE) -> dict:
    """The true position against the reference the controller used, over t >= start + settle:
    per-axis RMSE and max |error|, and the 3-D RMSE and max of the error's norm."""
    return _m.tracking(res.columns, res.data, res.scenario, settle)


def summarize(res, start_values=None, settle=SETTLE) -> dict:
    """The figures of merit of a run that recorded every output (quadsim's summary.json);
    ``start_values``: the flight's ({component: [(variable, value)]}), whose rotor speed
    bounds the saturation is read from in a run without the saturation column."""
    params = {v.name: x for v, x in (start_values or {}).get(_m.BOUNDS_COMPONENT, ())}
    lo, hi = (params.get(n) for n in _m.OMEGA_BOUNDS)
    return _m.summarize(res.columns, res.data, res.scenario, lo, hi, settle)


def flight_row(res, settle=SETTLE, max_position_error=None, max_tilt=None, max_rmse=None) -> dict:
    """A campaign flight's table row (docs/campaigns.md) from a run that recorded at least
    :data:`FLIGHT_COLUMNS`: the tracking errors over the metric window (no value: NaN), roll,
    pitch and saturation over the whole flight, and whether the flight failed: the run itself
    failed (``failure_kind`` from quadsim's error: ``diverged`` for a step the FMU discarded,
    ``non_finite``, else ``fmu_error``), or the 3-D position error passed
    ``max_position_error`` in the window, or the tilt (max of |roll|, |pitch|) passed
    ``max_tilt``, or the 3-D position RMSE over the window passed ``max_rmse`` (None: no
    limit)."""
    return _m.flight_row(res.columns, res.data, res.scenario, res.ok, res.summary.get("error"),
                         settle, max_position_error, max_tilt, max_rmse)


def failure_of(res):
    """(kind, one-line reason, time) of a failed run, from quadsim's structured error."""
    return _m.failure_of(res.summary.get("error"))


def verdict(res, error=None) -> dict:
    """Tracked or failed, and why: the run ended early (``error``: quadsim's structured error;
    divergence or fmu_error) or the flight's limits (``scenario["limits"]``) over the window
    ``t >= start_time + after`` (all rows when the flight is not longer than ``after``)."""
    return _m.verdict(res.columns, res.data, res.scenario, res.ok, error)


def verdict_line(v: dict) -> str:
    """One line: ``tracked`` or ``FAILED: reason; reason``."""
    return _m.verdict_line(v)
