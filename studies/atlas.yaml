# The atlas: every SCB case with an experimental crack path (Ayatollahi et al. 2006, beta = 0-50 deg; the beta =
# 30 deg specimen also with gcrack's independent digitisation), the paper's DLSP benchmarks with their alpha = 0 null
# test and Kalthoff-Winkler, with the five built-in criteria, each criterion's strength fitted on the LEFM peak load
# of a long-crack mode-I plate of the case's material (a / delta = 8 at the cases' delta; docs/calibration.md), and
# a noise band for every (case, criterion): the specimen turned 15 and 30 deg inside the lattice and the nodes
# jittered by 0.1 dx with seeds 1-3, five extra runs each (docs/formats.md, band). The SECC experiments are
# studies/atlas_secc.yaml. docs/results.md is generated from the atlas studies' CSVs (its header has the commands):
#   pdfail study studies/atlas.yaml --out results/atlas
# Resolutions: the cases' coarse defaults (SCB delta = 3 mm, m = 3), Kalthoff-Winkler at delta = 2 mm and DLSP at
# delta = 4 mm, m = 3 (their plates are a / delta = 8 there). The measured cost is in docs/results.md.
# Glass (glass_branching_12mpa, studies/fracture_fine.yaml) is not in the atlas: its five fits on the glass plate
# at delta = 1 mm, m = 4 alone cost more than the rest of the atlas's calibration.
name: atlas
description: >-
  The SCB experiments, the DLSP benchmarks and their null test and Kalthoff-Winkler with the five built-in
  criteria, fitted on each material's long-crack mode-I plate, with a lattice-orientation and node-jitter band for
  every comparison.
cases:
  - {case: scb_pmma_b00, reference: scb_pmma_b00_experiment_fig}
  - {case: scb_pmma_b10, reference: scb_pmma_b10_experiment_fig}
  - {case: scb_pmma_b20, reference: scb_pmma_b20_experiment_fig}
  - {case: scb_pmma_b30, reference: scb_pmma_b30_experiment_fig}
  - {case: scb_pmma_b30, label: scb_pmma_b30_gcrack, reference: scb_pmma_b30_experiment}
  - {case: scb_pmma_b40, reference: scb_pmma_b40_experiment_fig}
  - {case: scb_pmma_b50, reference: scb_pmma_b50_experiment_fig}
  - {case: dlsp_a00, discretization: {horizon: 0.004, m: 3}}
  - {case: dlsp_a30, discretization: {horizon: 0.004, m: 3}}
  - {case: dlsp_a45, discretization: {horizon: 0.004, m: 3}}
  - {case: dlsp_a62p5, discretization: {horizon: 0.004, m: 3}}
  - {case: kalthoff_winkler, discretization: {horizon: 0.002, m: 3}}
criteria:
  - {name: critical_stretch}
  - {name: energy}
  - {name: mnsc}
  - {name: tresca}
  - {name: mises}
band:
  rotations_deg: [0, 15, 30]
  jitter: {amplitude: 0.1, seeds: [1, 2, 3]}
calibrate:
  - case: cct_pmma_a24_mode1
    cases: [scb_pmma_b00, scb_pmma_b10, scb_pmma_b20, scb_pmma_b30, scb_pmma_b30_gcrack, scb_pmma_b40, scb_pmma_b50]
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
    cases: [dlsp_a00, dlsp_a30, dlsp_a45, dlsp_a62p5]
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
  - case: cct_steel_a16_mode1
    cases: [kalthoff_winkler]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 77.79
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 64 mm, 2a = 32 mm (a / delta = 8 at delta = 2 mm), t = 5 mm,
        K_Ic = sqrt(E G0) = 64.65 MPa sqrt(m) (maraging steel E 190 GPa, G0 2.2e4 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
outputs:
  damage_maps: false
  damage_evolution: false
  rank_by: [mean_deviation_mm, hausdorff_mm, kink_angle_error_deg]
