# The atlas's solver band: SCB beta = 30 deg and DLSP alpha = 30 deg, the five built-in criteria fitted as in
# studies/atlas.yaml, each also run with the quasi-static solver (adr, the load steps of the cases' _adr
# variants): the band member "solver adr" beside the lattice members of the atlas. docs/results.md combines the
# two studies' bands (the larger per metric):
#   pdfail study studies/atlas_solver.yaml --out results/atlas_solver
# Only these two specimens: an adr run costs 2.6x the explicit one on the SCB and 6.4x on DLSP 30 deg (the
# side-by-side table of docs/performance.md, `python studies/scripts/ratios.py --out results/ratios`), so a solver
# band on every atlas case would multiply its wall time several times.
name: atlas_solver
description: >-
  SCB beta = 30 deg and DLSP alpha = 30 deg with the five built-in criteria, fitted as in the atlas, each also
  run with the quasi-static (adr) solver: the solver band of the atlas.
cases:
  - {case: scb_pmma_b30, reference: scb_pmma_b30_experiment_fig}
  - {case: dlsp_a30, discretization: {horizon: 0.004, m: 3}}
criteria:
  - {name: critical_stretch}
  - {name: energy}
  - {name: mnsc}
  - {name: tresca}
  - {name: mises}
band:
  rotations_deg: []
  jitter: null
  solvers:
    - {type: adr, load_steps: 200, tolerance: 1.0e-4, max_reequilibrations: 200}
calibrate:
  - case: cct_pmma_a24_mode1
    cases: [scb_pmma_b30]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 1.510
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 96 mm, 2a = 48 mm (a / delta = 8 at
        delta = 3 mm), t = 5 mm, K_Ic = sqrt(E G0) = 1.025 MPa sqrt(m) (PMMA E 3.0 GPa, G0 350 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
  - case: cct_pmma_nu03_a32_mode1
    cases: [dlsp_a30]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 1.726
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 128 mm, 2a = 64 mm (a / delta = 8 at delta = 4 mm), t = 5 mm,
        K_Ic = sqrt(E G0) = 1.014 MPa sqrt(m) (PMMA E 2.94 GPa, G0 350 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
outputs:
  damage_maps: false
  damage_evolution: false
  rank_by: [mean_deviation_mm, hausdorff_mm, kink_angle_error_deg]
