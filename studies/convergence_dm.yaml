# Convergence of the DLSP alpha = 30 deg crack path when delta and m are refined together (docs/metrics.md,
# "Convergence under refinement"): a delta-sweep at fixed m converges to the peridynamic solution of that m,
# not to the local one; here dx = delta / m falls 1.67 -> 1 -> 0.6 mm (a constant ratio 5/3) while delta falls
# 5 -> 4 -> 3 mm and m rises 3 -> 4 -> 5, and the strength is re-fitted at each level. convergence.csv gives the
# delta_m family's path change per pair in mm and in grid spacings, the initiation and kink changes and the
# observed order of the path.
#   pdfail study studies/convergence_dm.yaml --out results/convergence_dm [--resume]
# Calibration as studies/criteria_calibrated.yaml's DLSP entry: the LEFM peak load of the PMMA (nu = 0.3)
# centre-cracked plate with a = 32 mm, fitted at every level. Its a / delta is 8 only at the middle level
# (delta = 4 mm, the criteria_calibrated grid); it is 6.4 at delta = 5 mm (closer to the size-effect regime) and
# 10.7 at 3 mm, so the levels' strengths also carry the plate's own resolution error (one plate serves every
# level of a case).
# Levels (nodes of the DLSP plate): (5 mm, 3) 8,100; (4 mm, 4) 22,500; (3 mm, 5) 62,500.
# initiation_change_deg is empty here: the DLSP reference gives no notch_direction_deg (docs/metrics.md).
# Cost on the 2-core machine, measured (/usr/bin/time pdfail study studies/convergence_dm.yaml --out DIR
# --workers 2, sharing the cores with two other studies, load average 4.1-5.7): 9 min 36 s wall, 405 s of CPU;
# 6 fits of 1-2 runs each (11 calibration runs, ~5 min 10 s), then 6 runs (4 min 18 s): critical_stretch 7 s,
# 22 s, 116 s and mnsc 10 s, 43 s, 195 s at the three levels.
name: convergence_dm
description: >-
  DLSP alpha = 30 deg, critical stretch and MNSC, delta and m refined together (dx 1.67 -> 1 -> 0.6 mm), each
  strength fitted at each level on the LEFM peak load of a mode-I PMMA plate.
cases:
  - case: dlsp_a30
    sweeps:
      - {type: delta_m, levels: [[0.005, 3], [0.004, 4], [0.003, 5]]}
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
      delta = 4 mm, 6.4 at 5 mm, 10.7 at 3 mm), t = 5 mm, K_Ic = sqrt(E G0) = 1.014 MPa sqrt(m) (PMMA E 2.94 GPa,
      G0 350 J/m^2)
  factor: 1.4
  tolerance: 0.03
  max_runs: 8
outputs:
  threshold: 0.35
  rank_by: [mean_deviation_mm, hausdorff_mm, kink_angle_error_deg]
