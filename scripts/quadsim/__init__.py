"""quadsim: the fmpy closed-loop master of QuadrotorPlant.fmu and QuadrotorController.fmu.

    from quadsim import load_scenario, run_scenario
    res = run_scenario("scenarios/paper_mission.json", out_dir="out")
    res.ok, res.error, res.summary["rmse"], res.columns, res.data

The scenario format and the loop are docs/scenario-format.md.
"""

from .master import Result, run_scenario, write_outputs
from .scenario import ScenarioError, load_scenario

__all__ = ["load_scenario", "run_scenario", "Result", "ScenarioError", "write_outputs"]
