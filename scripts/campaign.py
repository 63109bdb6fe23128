#!/usr/bin/env python3
"""Monte Carlo campaigns of the quadrotor closed loop on Dask (docs/campaigns.md).

    .venv/bin/python scripts/campaign.py CAMPAIGN.json [--scheduler ADDRESS] [--workers N] [--out DIR]
    .venv/bin/python scripts/campaign.py CAMPAIGN.json --replay K
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

if __name__ == "__main__":
    from campaign.cli import main
    sys.exit(main())
