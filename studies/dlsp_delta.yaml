# The paper's DLSP delta-convergence (paper §4.1, Fig. 6) alone: four crack inclinations x four horizons at
# m = 4 x {critical_stretch, mnsc} = 32 runs. The same sweep is part of studies/paper.yaml; this file is the
# timed subset quoted in docs/performance.md:
#   time pdfail study studies/dlsp_delta.yaml --out results/dlsp_delta
name: dlsp_delta
description: the paper's DLSP delta-convergence (m = 4), four inclinations, both criteria
cases:
  - {case: dlsp_a00, discretization: {horizon: 0.004, m: 4}}
  - {case: dlsp_a30, discretization: {horizon: 0.004, m: 4}}
  - {case: dlsp_a45, discretization: {horizon: 0.004, m: 4}}
  - {case: dlsp_a62p5, discretization: {horizon: 0.004, m: 4}}
sweeps:
  - {type: delta, horizon: [0.008, 0.006, 0.005, 0.004], m: 4}
criteria:
  - {name: critical_stretch}
  - {name: mnsc}
