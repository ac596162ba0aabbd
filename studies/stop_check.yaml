# The stop-rule check at the finest comparison grids: SCB beta = 30 deg (delta 3 mm, m 4) and DLSP alpha = 30 deg
# (delta 4 mm, m 4, the resolutions of studies/criteria_calibrated.yaml), the five criteria fitted on their plates'
# LEFM loads as there; summary.csv's stop_reason says how each run ended (docs/calibration.md, "Runs end when the
# fracture is over"):
#   pdfail study studies/stop_check.yaml --out results/stop_check
#   python studies/scripts/stop_table.py results/stop_check --save docs/data/stop_check
name: stop_check
description: >-
  SCB beta = 30 deg and DLSP alpha = 30 deg at delta 3 and 4 mm, m 4, the five built-in criteria with fitted
  strengths: how each run ends (its stop rule, not the end time).
cases:
- case: dlsp_a30
  discretization:
    horizon: 0.004
    m: 4
- case: scb_pmma_b30
  discretization:
    horizon: 0.003
    m: 4
criteria:
- name: critical_stretch
- name: energy
- name: mnsc
- name: tresca
- name: mises
calibrate:
- case: cct_pmma_nu03_a32_mode1
  cases:
  - dlsp_a30
  observable: peak_force
  load:
    set: top
    component: y
  target:
    value: 1.726
    unit: kN
    source: P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b =
      128 mm, 2a = 64 mm (a / delta = 8 at delta = 4 mm), t = 5 mm, K_Ic = sqrt(E
      G0) = 1.014 MPa sqrt(m) (PMMA E 2.94 GPa, G0 350 J/m^2)
  factor: 1.4
  tolerance: 0.03
  max_runs: 8
- case: cct_pmma_a24_mode1
  cases:
  - scb_pmma_b30
  observable: peak_force
  load:
    set: top
    component: y
  target:
    value: 1.51
    unit: kN
    source: P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b =
      96 mm, 2a = 48 mm (a / delta = 8 at delta = 3 mm), t = 5 mm, K_Ic = sqrt(E G0)
      = 1.025 MPa sqrt(m) (PMMA E 3.0 GPa, G0 350 J/m^2)
  factor: 1.4
  tolerance: 0.03
  max_runs: 8
outputs:
  threshold: 0.35
