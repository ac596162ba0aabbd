# The atlas's SECC part: the SECC discs with an experimental crack path (Hao et al. 2023, alpha = 0-60 deg), the
# five built-in criteria fitted on the long-crack mode-I plate of the discs' PMMA (a / delta = 8 at delta = 3 mm;
# docs/calibration.md), with a band of three extra runs per (case, criterion): turned 15 and 30 deg inside the
# lattice and jittered by 0.1 dx with one seed. One seed, not three as in studies/atlas.yaml: a jittered SECC run
# leaves the grid fast path and takes 32-140 s against about 20 s for a nominal one (the study's own log: steps
# and wall time per run), so seeds 2 and 3 would add about 40 minutes on two workers to the atlas.
#   pdfail study studies/atlas_secc.yaml --out results/atlas_secc
name: atlas_secc
description: >-
  The SECC experiments (alpha = 0-60 deg) with the five built-in criteria, fitted on the discs' long-crack mode-I
  plate, with a lattice-orientation and one-seed node-jitter band for every comparison.
cases:
  - {case: secc_pmma_a00, reference: secc_pmma_a00_experiment}
  - {case: secc_pmma_a15, reference: secc_pmma_a15_experiment}
  - {case: secc_pmma_a30, reference: secc_pmma_a30_experiment}
  - {case: secc_pmma_a60, reference: secc_pmma_a60_experiment}
criteria:
  - {name: critical_stretch}
  - {name: energy}
  - {name: mnsc}
  - {name: tresca}
  - {name: mises}
band:
  rotations_deg: [0, 15, 30]
  jitter: {amplitude: 0.1, seeds: [1]}
calibrate:
  - case: cct_pmma_secc_a24_mode1
    cases: [secc_pmma_a00, secc_pmma_a15, secc_pmma_a30, secc_pmma_a60]
    observable: peak_force
    load: {set: top, component: y}
    target:
      value: 1.808
      unit: kN
      source: >-
        P = 2 b t K_Ic / (F(a/b) sqrt(pi a)) (Tada, Paris & Irwin 2000), 2b = 96 mm, 2a = 48 mm (a / delta = 8 at
        delta = 3 mm), t = 5 mm, K_Ic = sqrt(E G0) = 1.227 MPa sqrt(m) (gcrack's PMMA E 2.4476 GPa, G0 614.79 J/m^2)
    factor: 1.4
    tolerance: 0.03
    max_runs: 8
outputs:
  damage_maps: false
  damage_evolution: false
  rank_by: [mean_deviation_mm, hausdorff_mm, kink_angle_error_deg]
