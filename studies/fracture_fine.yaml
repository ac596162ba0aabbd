# Kalthoff-Winkler and dynamic branching in glass at resolution, critical stretch vs MNSC.
#   pdfail study studies/fracture_fine.yaml --out results/fracture_fine --workers 1
# Kalthoff-Winkler at the case header's publication grid, delta = 2 mm, m = 4 (dx = 0.5 mm; the case default
# is delta = 3 mm, m = 3), against the experiment's ~70 deg (references/kalthoff_winkler_70.yaml), with
# delta = 3 and 1.5 mm at m = 4 beside it for the trend with resolution.
# Glass at Ha & Bobaru's 12 MPa (traction ramped over 15 us, cases/glass_branching_12mpa.yaml) at their grid,
# delta = 1 mm, m = 4 (dx = 0.25 mm): branch points, branch angle and the tip-speed flag (docs/metrics.md).
# Results, machine and wall times: docs/validation.md, "Kalthoff-Winkler and branching at resolution".
name: fracture_fine
description: >-
  Kalthoff-Winkler (two notches, edge impact) and soda-lime glass at 12 MPa (dynamic branching) at fine
  grids, with the critical-stretch and MNSC criteria: kink angle, initiation, branching and tip speed.
cases:
  - case: kalthoff_winkler
    discretization: {horizon: 0.002, m: 4}
    sweeps:                     # the kink angle's trend with delta at m = 4 (the base run is the 2 mm one)
      - {type: delta, horizon: [0.003, 0.002, 0.0015], m: 4}
  - {case: glass_branching_12mpa, discretization: {horizon: 0.001, m: 4}, sweeps: []}
criteria:
  - {name: critical_stretch}    # s0 from material.G0 (LPS formula)
  - {name: mnsc}                # sigma_t from material.sigma_t
