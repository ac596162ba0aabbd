# MNSC and critical stretch on the SCB beta = 30 deg specimen, each with its strength calibrated first on the
# same mode-I datum: the peak load of a PMMA centre-cracked tension plate from K_Ic (cases/cct_pmma_mode1.yaml).
#   pdfail study studies/calibrated_scb.yaml --out results/calibrated_scb [--resume]
# The fitted strengths (sigma_t for mnsc, s0 for critical_stretch, one per (delta, m) of the study) are in
# calibration.csv and report.md and replace the material-derived defaults in every run.
name: calibrated_scb
description: >-
  MNSC and critical stretch on the PMMA SCB specimen (beta = 30 deg) at the coarse resolution, each criterion's
  strength fitted so that a centre-cracked PMMA plate fails at its LEFM peak load.
cases:
  - scb_pmma_b30
criteria:
  - {name: mnsc}
  - {name: critical_stretch}
calibrate:
  case: cct_pmma_mode1
  observable: peak_force
  load: {set: top, component: y}
  target:
    value: 1.617
    unit: kN
    source: >-
      P = 2 b t K_Ic / (F(a/b) sqrt(pi a)), F = (1 - 0.025 l^2 + 0.06 l^4) sqrt(sec(pi l/2)) (Tada, Paris & Irwin,
      The Stress Analysis of Cracks Handbook, 3rd ed., 2000), 2b = 60 mm, 2a = 20 mm, t = 5 mm,
      K_Ic = sqrt(E G0) = 1.025 MPa sqrt(m) (the catalogue's PMMA)
  factor: 1.25
  tolerance: 0.03
  max_runs: 8
