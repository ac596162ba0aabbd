# Convergence of the DLSP alpha = 30 deg crack path when delta and m are refined together (docs/metrics.md,
# "Convergence under refinement"): a delta-sweep at fixed m converges to the peridynamic solution of that m,
# not to the local one; here dx = delta / m falls 2 -> 1.25 -> 0.8 mm while delta falls 6 -> 5 -> 4 mm and m
# rises 3 -> 4 -> 5, and the strength is re-fitted at each level. convergence.csv gives the delta_m family's path
# change per pair in mm and in grid spacings, the initiation and kink changes and the observed order of the path.
#   pdfail study studies/convergence_dm.yaml --out results/convergence_dm [--resume]
# Calibration as studies/criteria_calibrated.yaml's DLSP entry: the LEFM peak load of the PMMA (nu = 0.3)
# centre-cracked plate with a = 32 mm, fitted at every level. Its a / delta is 8 only at the finest level
# (delta = 4 mm); at delta = 6 and 5 mm it is 5.3 and 6.4, closer to the size-effect regime, so the coarse
# levels' strengths carry some of the plate's own resolution error (one plate serves every level of a case).
# Levels (nodes of the DLSP plate): (6 mm, 3) 5,625; (5 mm, 4) 14,400; (4 mm, 5) 35,344. Not (5, 3), (4, 4),
# (3, 5): one mnsc run at (4 mm, 5), pdfail run --threads 1, took 195 s to its 8,284 steps (load average
# 1.3-6.1), so a run at (3 mm, 5), 62,500 nodes and 1.33x the steps, would take ~8 min (estimate), with fits on
# a ~68,000-node plate before it: past the ~15 min this study is meant to take.
# initiation_change_deg is empty here: the DLSP reference gives no notch_direction_deg (docs/metrics.md).
# Cost on the 2-core machine, measured (/usr/bin/time pdfail study studies/convergence_dm.yaml --out DIR
# --workers 2, sharing the cores with two other studies, load average 4.7-6.1): 5 min 34 s wall, 263 s of CPU;
# 6 fits of 2-3 runs each (13 calibration runs, ~3 min 50 s), then 6 runs (1 min 42 s): critical_stretch 4 s,
# 15 s, 49 s (every_tip_reaches_boundary) and mnsc 10 s, 33 s, 52 s (crack_quiet) at the three levels.
name: convergence_dm
description: >-
  DLSP alpha = 30 deg, critical stretch and MNSC, delta and m refined together (dx 2 -> 1.25 -> 0.8 mm), each
  strength fitted at each level on the LEFM peak load of a mode-I PMMA plate.
cases:
  - case: dlsp_a30
    sweeps:
      - {type: delta_m, levels: [[0.006, 3], [0.005, 4], [0.004, 5]]}
base_resolution: false
criteria:
  - {name: critical_stretch}
  - {name: mnsc}
calibrate:
  case: cct_pmma_nu03_a32_mode1
  observable: peak_force
  load: {set: top, component: y}
  target:
    value: 1.726
    unit: kN
    source: >-
      P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 128 mm, 2a = 64 mm (a / delta = 8 at
      delta = 4 mm, 6.4 at 5 mm, 5.3 at 6 mm), t = 5 mm, K_Ic = sqrt(E G0) = 1.014 MPa sqrt(m) (PMMA E 2.94 GPa,
      G0 350 J/m^2)
  factor: 1.4
  tolerance: 0.03
  max_runs: 8
outputs:
  threshold: 0.35
  rank_by: [mean_deviation_mm, hausdorff_mm, kink_angle_error_deg]
