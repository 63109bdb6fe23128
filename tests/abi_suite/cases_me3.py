"""The Model Exchange cases of the C-ABI suite, FMI 3.0 (dist/fmi3/QuadrotorPlant.fmu): the
groups of cases_me.py built with ``Face("3")`` (fmi3InstantiateModelExchange, fmi3EnterEventMode
only from Continuous-Time Mode, fmi3UpdateDiscreteStates' six output pointers,
fmi3GetNumberOfContinuousStates / fmi3GetNumberOfEventIndicators, `time` readable as a
Float64), against spec_me.py's FMI 3.0 table. runner.py merges ``cases()`` into cases3.py's.
"""

from __future__ import annotations

import cases_me

CORE_PREFIXES = cases_me.CORE_PREFIXES


def cases() -> dict[str, tuple]:
    return cases_me.build("3")
