"""The closed loop as SSP: :mod:`quadsim.ssp.build` packs dist/QuadrotorClosedLoop.ssp
(connections from wiring.json, every parameter set bound on both components), and
:mod:`quadsim.ssp.run` flies it in libcosim, fmpy's simulate_ssp or Ecos (docs/ssp.md)."""
