"""campaign: Monte Carlo campaigns of the quadrotor closed loop on Dask (docs/campaigns.md).

    from quadsim.campaign import load_campaign, run_campaign, campaign_dir
    c = load_campaign("campaigns/paper_mission_200.json")
    summary = run_campaign(c, campaign_dir(c), workers=2)

Each flight's inputs come from its own PCG64 streams seeded by (campaign seed, flight index)
(campaign.rng); every Dask worker keeps one plant and one controller instance and resets them
between flights (campaign.worker); results are written per chunk and a rerun runs only the
missing chunks (campaign.engine).
"""

from .engine import campaign_dir, run_campaign
from .spec import Campaign, CampaignError, flight_inputs, flight_scenario, load_campaign, worker_spec

__all__ = ["Campaign", "CampaignError", "load_campaign", "run_campaign", "campaign_dir",
           "flight_inputs", "flight_scenario", "worker_spec"]
