#!/usr/bin/env python3
"""Export both FMUs in the FMI Cross-Check layout (quadsim.cross_check; console command quadsim-cross-check).

    .venv/bin/python scripts/cross_check.py --help
"""

import sys

from quadsim.cross_check import main

if __name__ == "__main__":
    sys.exit(main())
