#!/usr/bin/env python3
"""Fly the paper mission with every configuration side by side (quadsim.compare; the console
command quadsim-compare does the same).

    .venv/bin/python scripts/compare.py [--out out] [--no-progress] [--write-runs]
"""

import sys

from quadsim.compare import main

if __name__ == "__main__":
    sys.exit(main())
