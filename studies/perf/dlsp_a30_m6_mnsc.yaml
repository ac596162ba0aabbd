# One of studies/paper.yaml's largest runs as a study of its own, timed in docs/performance.md (Per-run
# overhead in a study): DLSP alpha = 30 deg with MNSC at delta = 5 mm, m = 6 (32,400 nodes, 4.3 M bonds).
#   NUMBA_NUM_THREADS=1 pdfail study studies/perf/dlsp_a30_m6_mnsc.yaml --out results/perf/dlsp_m6 --workers 1
# The run's solver time is timing.solver_s in results/perf/dlsp_m6/runs/*/row.json.
name: dlsp_a30_m6_mnsc
cases:
  - {case: dlsp_a30, discretization: {horizon: 0.005, m: 6}, sweeps: []}
criteria:
  - {name: mnsc}
outputs: {overlay: false, damage_maps: false, convergence: false}
