"""quadsim.metrics is the Rust master's code (master/src/metrics.rs, verdict.rs, columns.rs)
through quadsim_native.metrics: hand-computed figures of a synthetic table, the Python types of
what it returns (NaN where numpy gave NaN, None where there is no value), clear exceptions for
bad input, and one message when quadsim_native is missing. The figures of real flights are
compared between the masters in test_masters_agree.py, test_verdict.py and test_campaign*.py."""

from __future__ import annotations

import math
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from quadsim import load_scenario, metrics

SCENARIO = load_scenario({"name": "synthetic", "duration": 9.0, "step": 1.0}, check=False)


def _run(ex, phi=None, ok=True, error=None, columns=None):
    """A flight of len(ex) rows at t = 0, 1, ... s on the reference but x off by ex."""
    cols = ["time"] + list(metrics.FLIGHT_COLUMNS) if columns is None else columns
    n = len(ex)
    d = np.zeros((n, len(cols)))
    d[:, 0] = np.arange(n)
    get = {c: i for i, c in enumerate(cols)}
    d[:, get["controller.ref_x"]] = 0.5 * np.arange(n)
    d[:, get["plant.x"]] = 0.5 * np.arange(n) + np.asarray(ex, float)
    if phi is not None:
        d[:, get["plant.phi"]] = phi
    return SimpleNamespace(columns=cols, data=d, scenario=SCENARIO, ok=ok,
                           summary={"error": error})


def test_constants_are_the_rust_tables():
    assert metrics.SETTLE == 10.0 and metrics.JUMPS == (50.0, 100.0)
    assert metrics.FLIGHT_COLUMNS[:3] == ["plant.x", "plant.y", "plant.z"]
    assert metrics.VERDICT_COLUMNS[0] == "time"
    assert metrics.VERDICT_COLUMNS[-1] == "controller.rotor_saturated"
    assert metrics.ESTIMATES["phi_dot_hat"] == "phi_dot"
    assert metrics.LIMIT_MESSAGES["max_rmse"] == ("position RMSE", "m")


def test_flight_row_of_a_known_flight():
    # settle 4 s: rows t = 4 .. 9, x off by 3 m at t = 8 s only
    ex = [9, 9, 0, 0, 0, 0, 0, 0, 3, 0]
    res = _run(ex, phi=[0, -0.2, 0.1, 0, 0, 0, 0, 0, 0, 0])
    r = metrics.flight_row(res, 4.0)
    assert r["rmse_x"] == math.sqrt(9 / 6) and r["rmse_y"] == 0.0
    assert r["max_err"] == 3.0 and r["max_abs_roll"] == 0.2
    assert r["completed"] is True and r["failed"] is False and r["failure_kind"] == ""
    assert math.isnan(r["failure_time"])
    r = metrics.flight_row(res, 4.0, max_position_error=2.5)
    assert (r["failure_kind"], r["failure_time"]) == ("max_error", 8.0)
    assert r["failure_reason"] == "position error 3 m > 2.5 m (first at t = 8.000 s)"
    r = metrics.flight_row(res, 4.0, max_tilt=0.15)
    assert r["failure_reason"] == "tilt 0.2 rad > 0.15 rad (first at t = 1.000 s)"
    r = metrics.flight_row(res, 4.0, max_rmse=1.0)
    assert r["failure_kind"] == "rmse" and r["failure_reason"] == "position RMSE 1.225 m > 1 m"


def test_a_failed_run_and_no_rows():
    err = {"fmu": "plant", "call": "fmi2DoStep(...)", "status": "fmi2Discard", "time": 1e-5,
           "log": {"plant": ["a", "b", "c", "d"]}, "message": "m"}
    res = _run([], ok=False, error=err)
    r = metrics.flight_row(res, 4.0, max_rmse=0.1)
    assert math.isnan(r["rmse_pos"]) and r["t_end"] == 0.0 and r["completed"] is False
    assert r["failure_kind"] == "diverged" and r["failure_time"] == 1e-5
    assert r["failure_reason"] == "plant: fmi2DoStep returned fmi2Discard at t = 1e-05 s (b | c | d)"
    assert metrics.failure_of(SimpleNamespace(summary={})) == (
        "non_finite", "non-finite value", pytest.approx(math.nan, nan_ok=True))
    v = metrics.verdict(res, err)
    assert v["status"] == "failed" and v["checks"] == {}
    assert v["reasons"] == [{"kind": "divergence", "fmu": "plant", "call": "fmi2DoStep(...)",
                             "status": "fmi2Discard", "time": 1e-5, "message": "m"}]
    assert metrics.verdict_line(v) == "FAILED: divergence: m"
    t = metrics.tracking(res)
    assert t == {"rmse": {"x": None, "y": None, "z": None},
                 "max_error": {"x": None, "y": None, "z": None},
                 "rmse_pos": None, "max_error_pos": None}


def test_a_verdict_of_known_errors():
    # after 2 s: rows t = 2 .. 9, x off by 4 m at t = 5 s
    ex = [0, 0, 0, 0, 0, 4, 0, 0, 0, 0]
    v = metrics.verdict(_run(ex))
    assert (v["window_start"], v["window_rows"]) == (2.0, 8)
    assert v["checks"]["max_position_error"] == {"value": 4.0, "limit": 1.0, "ok": False}
    assert v["checks"]["max_rmse"]["value"] == math.sqrt(16 / 8)
    assert [r["kind"] for r in v["reasons"]] == ["max_position_error", "max_rmse"]
    assert v["reasons"][0]["message"] == "position error 4 m > 1 m"
    assert metrics.verdict_line(v).startswith("FAILED: max_position_error: position error 4 m")


def test_summarize_gives_none_and_nan_as_numpy_did():
    res = _run([0.0] * 10)
    s = metrics.summarize(res)
    assert s["rmse"]["x"] == 0.0 and s["rmse_attitude"]["phi"] is None   # no phi_des column
    assert s["saturated_rows"] == 0 and isinstance(s["saturated_rows"], int)
    res.data[3, 1] = np.nan
    s = metrics.summarize(res)
    assert math.isnan(s["rmse"]["x"]) and s["max_abs_roll"] == 0.0
    assert s["non_finite_values"] == 1


def test_bad_input_is_a_clear_exception():
    res = _run([0.0] * 3)
    with pytest.raises(ValueError, match="not recorded: plant.theta"):
        metrics.flight_row(SimpleNamespace(**{**vars(res), "columns": res.columns[:5],
                                              "data": res.data[:, :5]}))
    with pytest.raises(ValueError, match="columns named"):
        metrics.verdict(SimpleNamespace(**{**vars(res), "columns": res.columns[:-1]}))
    with pytest.raises(TypeError, match="2-D float64"):
        metrics.verdict(SimpleNamespace(**{**vars(res), "data": res.data.astype(int)}))
    with pytest.raises(ValueError, match="settle must be a finite number"):
        metrics.flight_row(res, math.nan)
    with pytest.raises(ValueError, match="bad scenario"):
        metrics.summarize(SimpleNamespace(**{**vars(res), "scenario": {"duration": -1.0}}))
    with pytest.raises(ValueError, match="fmu"):
        metrics.verdict(SimpleNamespace(**{**vars(res), "ok": False}), {"fmu": 3})
    # any memory order: the same figures
    f = SimpleNamespace(**{**vars(res), "data": np.asfortranarray(res.data)})
    assert metrics.tracking(f) == metrics.tracking(res)


def test_without_the_native_engine_import_says_what_to_do():
    code = "import sys; sys.modules['quadsim_native'] = None; import quadsim.metrics"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert p.returncode != 0
    assert "quadsim_native" in p.stderr and "bash scripts/setup.sh" in p.stderr
