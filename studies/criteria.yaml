# All five built-in criteria on the mixed-mode cases, at each case's own (coarse) resolution.
#   pdfail study studies/criteria.yaml --out results/criteria [--workers N] [--executor dask ...]
# Criterion parameters default to the case's material (G0, sigma_t): each criterion is calibrated to the same
# material data, so the comparison is of the failure rule, not of the numbers fed to it. Tresca uses
# tau_crit = sigma_t / 2 and von Mises sigma_crit = sigma_t (their uniaxial-tension equivalents).
name: criteria
description: >-
  critical stretch, critical bond energy, MNSC, Tresca and von Mises on the mixed-mode benchmarks, scored
  against each case's reference path.
cases:
  - dlsp_a30
  - dlsp_a45
  - dlsp_a62p5
  - scb_pmma_b30
  - pmma_beam_e01
  - concrete_beam_offset
  - kalthoff_winkler
criteria:
  - {name: critical_stretch}
  - {name: energy}
  - {name: mnsc}
  - {name: tresca}
  - {name: mises}
