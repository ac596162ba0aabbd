# Lattice invariance of the DLSP alpha = 30 deg crack (docs/validation.md, "Lattice band"): the specimen
# (plate, grips, pre-crack, grip velocities and the theory reference) turned inside the square PD lattice by
# 0, 15, 22.5, 30 and 45 deg about the plate's centre, at the paper's delta = 4 mm, m = 4 (dx = 1 mm), for
# critical stretch and mnsc. lattice_band.csv and report.md give each criterion's kink angle in the specimen's
# frame per rotation and the spread of every metric over the rotations (the "lattice band").
# Run: pdfail study studies/lattice_dlsp.yaml --out results/lattice_dlsp   (add --resume after an interruption;
# about 8 min on 2 cores with --workers 1 --threads 1)
name: lattice_dlsp
description: DLSP alpha = 30 deg turned inside the lattice (0-45 deg) at delta = 4 mm, m = 4, critical stretch and mnsc
cases:
  - case: dlsp_a30
    discretization: {horizon: 0.004, m: 4}
    sweeps:
      - {type: rotation, angles_deg: [0, 15, 22.5, 30, 45], center: [0.0, 0.0]}
criteria:
  - {name: critical_stretch}
  - {name: mnsc}
outputs: {convergence: false}
