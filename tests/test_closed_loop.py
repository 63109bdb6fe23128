"""The paper mission through the fmpy master (python/quadsim) on the packed FMUs in dist/.

Each distinct 120 s flight runs once per session (module-scoped fixture, in memory, no files):
defaults at 1 ms Gauss-Seidel, Jacobi, 0.5 ms, and the disturbance observer switched off.
The thresholds are the acceptance criteria of the closed loop (docs/controller.md).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

from quadsim import load_scenario, run_scenario  # noqa: E402

SCENARIOS = ROOT / "scenarios"
PLANT = ROOT / "dist" / "QuadrotorPlant.fmu"
CONTROLLER = ROOT / "dist" / "QuadrotorController.fmu"


@pytest.fixture(scope="module")
def fmus():
    for f in (PLANT, CONTROLLER):
        if not f.is_file():
            pytest.fail(f"{f.relative_to(ROOT)} is missing: run scripts/build_fmus.sh first",
                        pytrace=False)
    return PLANT, CONTROLLER


class Flights:
    """Runs each scenario file at most once per module."""

    def __init__(self, fmus):
        self.fmus = fmus
        self.done = {}

    def __getitem__(self, name):
        if name not in self.done:
            fmus = dict(zip(("plant", "controller"), self.fmus))
            s = load_scenario(SCENARIOS / f"{name}.json", fmus=fmus)
            res = run_scenario(s, out_dir=None, progress=False, fmus=fmus)
            assert res.ok, f"{name} failed: {res.error}"
            self.done[name] = res
        return self.done[name]


@pytest.fixture(scope="module")
def flights(fmus):
    return Flights(fmus)


@pytest.fixture(scope="module")
def paper(flights):
    return flights["paper_mission"]


def test_paper_mission_is_the_defaults():
    s = load_scenario(SCENARIOS / "paper_mission.json")
    assert (s["duration"], s["step"], s["algorithm"], s["output_interval"]) == \
        (120.0, 0.001, "gauss-seidel", 0.001)
    assert s["reference"] == {"kind": "paper_helix"}
    assert s["controller"].get("preset", "default") == "default"


def test_no_nan_no_error(paper):
    assert paper.ok and paper.error is None
    assert paper.data.shape == (120001, len(paper.columns))
    assert np.isfinite(paper.data).all()
    assert paper.summary["non_finite_values"] == 0
    assert paper.column("time")[-1] == 120.0
    assert paper.summary["warnings"] == {"plant": 0, "controller": 0}, paper.summary["first_warnings"]


def test_starts_at_rest_on_the_ground(paper):
    row0 = {c: paper.data[0, i] for i, c in enumerate(paper.columns)}
    assert (row0["plant.x"], row0["plant.y"], row0["plant.z"]) == (0.0, 2.0, 0.0)
    for v in ("vx", "vy", "vz", "phi", "theta", "psi", "phi_dot", "theta_dot", "psi_dot"):
        assert row0[f"plant.{v}"] == 0.0, v
    assert row0["plant.on_ground"] == 1.0
    assert row0["time"] == 0.0


def test_reference_is_the_paper_helix(paper):
    t = paper.column("time")
    np.testing.assert_allclose(paper.column("controller.ref_x"), 3 - 3 * np.cos(t / 15), atol=1e-9)
    np.testing.assert_allclose(paper.column("controller.ref_y"), 2 + 3 * np.sin(t / 15), atol=1e-9)
    np.testing.assert_allclose(paper.column("controller.ref_z"), 1 + t / 10, atol=1e-9)


def test_tracking(paper):
    s = paper.summary
    for a in "xyz":
        assert s["rmse"][a] < 0.02, (a, s["rmse"])
        assert s["max_error"][a] < 0.1, (a, s["max_error"])


def test_reproduces_the_in_process_figures(paper):
    """docs/controller.md, row "defaults" (in-process loop, same algorithm)."""
    notes = {"x": 0.0069, "y": 0.0066, "z": 0.0072}
    for a, v in notes.items():
        assert paper.summary["rmse"][a] == pytest.approx(v, abs=6e-5), a


def test_no_takeoff_overshoot(paper):
    assert paper.summary["takeoff_overshoot_z"] < 0.01


def test_attitude_stays_small(paper):
    assert paper.summary["max_abs_roll"] < 0.5
    assert paper.summary["max_abs_pitch"] < 0.5


def test_no_rotor_saturation(paper):
    assert paper.summary["saturation_source"] == "controller.rotor_saturated"
    assert paper.summary["saturated_rows"] == 0


def test_disturbance_observer(paper):
    do = paper.summary["rmse_disturbance_estimate"]
    for a in "xyz":
        assert do[a] < 0.05, (a, do)
    # the x error is the DO's lag on sin(0.1 t): RMS 0.1 / sqrt(lambda^2 + 0.01) / sqrt(2)
    assert do["x"] == pytest.approx(0.1 / math.sqrt(2.0 ** 2 + 0.01) / math.sqrt(2), rel=0.1)


def test_disturbance_observer_off_raises_z_rmse_tenfold(paper, flights):
    off = flights["no_disturbance_observer"]
    assert off.summary["rmse"]["z"] >= 10 * paper.summary["rmse"]["z"], \
        (off.summary["rmse"], paper.summary["rmse"])


def _figures(res):
    s = res.summary
    out = {}
    for a in "xyz":
        out[f"rmse_{a}"] = s["rmse"][a]
        out[f"max_error_{a}"] = s["max_error"][a]
        out[f"do_rmse_{a}"] = s["rmse_disturbance_estimate"][a]
    return out


@pytest.mark.parametrize("variant", ["paper_mission_jacobi", "paper_mission_half_step"])
def test_variant_within_ten_percent(paper, flights, variant):
    ref, got = _figures(paper), _figures(flights[variant])
    for k, v in ref.items():
        assert got[k] == pytest.approx(v, rel=0.10), (variant, k, got[k], v)


def test_halving_the_step_changes_position_rmse_by_less_than_ten_percent(paper, flights):
    half = flights["paper_mission_half_step"]
    assert half.data.shape[0] == 240001
    for a in "xyz":
        r1, r2 = paper.summary["rmse"][a], half.summary["rmse"][a]
        assert abs(r2 - r1) < 0.10 * r1, (a, r1, r2)
