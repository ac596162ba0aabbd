# All five criteria on the mixed-mode benchmarks, each criterion's strength fitted first on the same mode-I datum
# per material: the LEFM peak load of a centre-cracked tension plate of that material (cases/cct_*_mode1.yaml;
# P = 2 b t K_Ic / (F(a/b) sqrt(pi a)), Tada, Paris & Irwin 2000, K_Ic = sqrt(E G0) of the case's material).
#   pdfail study studies/criteria_calibrated.yaml --out results/criteria_calibrated [--resume]
# Resolutions: the paper's finest grids for its benchmarks (DLSP delta = 4 mm, m = 4, Fig. 8; PMMA beam
# delta = 3 mm, m = 5, Fig. 13; concrete beam dx = 0.67 mm, m = 5, Figs. 16-17); SCB delta = 3 mm, m = 4 and
# Kalthoff-Winkler delta = 2 mm, m = 4 (this project's choice: the paper runs neither).
# Cost on the 2-core machine: 25 fits (5 criteria x 5 resolutions) of up to 8 runs, then 35 runs; docs/results.md.
name: criteria_calibrated
description: >-
  critical stretch, critical bond energy, MNSC, Tresca and von Mises on the mixed-mode benchmarks at the paper's
  finest grids, every strength fitted on the LEFM peak load of a mode-I plate of the case's own material.
cases:
  - {case: dlsp_a30, discretization: {horizon: 0.004, m: 4}}
  - {case: dlsp_a45, discretization: {horizon: 0.004, m: 4}}
  - {case: dlsp_a62p5, discretization: {horizon: 0.004, m: 4}}
  - {case: scb_pmma_b30, discretization: {horizon: 0.003, m: 4}}
  - {case: pmma_beam_e01, discretization: {horizon: 0.003, m: 5}}
  - {case: concrete_beam_offset, discretization: {dx: 0.00067, horizon: 0.00335}}
  - {case: kalthoff_winkler, discretization: {horizon: 0.002, m: 4}}
criteria:
  - {name: critical_stretch}
  - {name: energy}
  - {name: mnsc}
  - {name: tresca}
  - {name: mises}
calibrate:
  - case: cct_pmma_nu03_mode1
    cases: [dlsp_a30, dlsp_a45, dlsp_a62p5, pmma_beam_e01]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 1.601
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 60 mm, 2a = 20 mm, t = 5 mm,
        K_Ic = sqrt(E G0) = 1.014 MPa sqrt(m) (PMMA E 2.94 GPa, G0 350 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
  - case: cct_pmma_mode1
    cases: [scb_pmma_b30]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 1.617
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 60 mm, 2a = 20 mm, t = 5 mm,
        K_Ic = sqrt(E G0) = 1.025 MPa sqrt(m) (PMMA E 3.0 GPa, G0 350 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
  - case: cct_concrete_mode1
    cases: [concrete_beam_offset]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 1.499
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 60 mm, 2a = 20 mm, t = 5 mm,
        K_Ic = sqrt(E G0) = 0.950 MPa sqrt(m) (concrete E 29 GPa, G0 31.1 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
  - case: cct_steel_mode1
    cases: [kalthoff_winkler]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 102.0
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 60 mm, 2a = 20 mm, t = 5 mm,
        K_Ic = sqrt(E G0) = 64.7 MPa sqrt(m) (maraging steel E 190 GPa, G0 2.2e4 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
outputs:
  threshold: 0.35
  rank_by: [mean_deviation_mm, hausdorff_mm, kink_angle_error_deg]
