#!/usr/bin/env python3
"""Fly dist/QuadrotorClosedLoop.ssp in libcosim, fmpy or Ecos (quadsim.ssp.run; console command quadsim-ssp).

    .venv/bin/python scripts/run_ssp.py --help
"""

import sys

from quadsim.ssp.run import main

if __name__ == "__main__":
    sys.exit(main())
