#!/usr/bin/env python3
"""Pack dist/QuadrotorClosedLoop.ssp (quadsim.ssp.build; console command quadsim-build-ssp).

    .venv/bin/python scripts/build_ssp.py --help
"""

import sys

from quadsim.ssp.build import main

if __name__ == "__main__":
    sys.exit(main())
