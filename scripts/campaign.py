#!/usr/bin/env python3
"""Monte Carlo campaigns of the quadrotor closed loop on Dask (docs/campaigns.md).

    .venv/bin/python scripts/campaign.py CAMPAIGN.json [--scheduler ADDRESS] [--workers N] [--out DIR]
    .venv/bin/python scripts/campaign.py CAMPAIGN.json --replay K
"""

import sys

from quadsim.campaign.cli import main

if __name__ == "__main__":
    sys.exit(main())
