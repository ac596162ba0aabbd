# PMMA centre-cracked tension (CCT) plate, pulled at its ends: the mode-I calibration case of the PMMA cases.
# Its peak load follows from K_Ic by linear elastic fracture mechanics (brittle, no R-curve: the peak is the
# initiation load). SI units.
# Geometry: width 2b = 60 mm, height 2h = 120 mm (h/b = 2), thickness t = 5 mm, central crack 2a = 20 mm
# (a/b = 1/3) along y = 0; the top and bottom 1.5 mm of the plate are the grips (velocity +-0.15 m/s in y,
# ramped over 0.1 ms, x free).
# LEFM: K_I = sigma sqrt(pi a) F(a/b), F(l) = (1 - 0.025 l^2 + 0.06 l^4) sqrt(sec(pi l / 2)) (the centre-cracked
# strip; Tada H., Paris P.C., Irwin G.R., The Stress Analysis of Cracks Handbook, 3rd ed., ASME Press 2000,
# p. 2.2; 0.1 % for any a/b; for an infinitely long strip under uniform end stress). F(1/3) = 1.0724.
# Peak load P = 2 b t K_Ic / (F(a/b) sqrt(pi a)).
# K_Ic = sqrt(E G0) = 1.025 MPa sqrt(m) for the catalogue's PMMA (E 3.0 GPa, G0 350 J/m^2 plane stress, as in
# scb_pmma_b30: "K_Ic ~ 1.0 MPa sqrt(m)", an assumption of the catalogue; a CT test to ASTM E399 on a PMMA of
# E 3.2 GPa gave K_Ic = 1.21 MPa sqrt(m): Seles K. et al., Procedia Struct. Integr. 42 (2022) 1721).
# -> sigma_c = 5.391 MPa, P = 1617 N (1.617 kN), the target of studies/calibrated_scb.yaml.
# Material: as scb_pmma_b30 (E 3.0 GPa, nu 0.38, rho 1190, G0 350, sigma_t 9 MPa: the first guesses of the fit).
# Loading: quasi-static by a slow ramp (the elastic grip force passes the target after ~1 ms, 13 wave transits
# of the plate's height) and mass-proportional damping 2000 1/s (its drag on the moving plate is ~2 N, 0.1 % of
# the peak); the run ends at 2 ms, where an unbroken plate carries ~2x the target, so a too-high strength shows
# as a peak above the target (the root find needs that). Finite height h/b = 2 and the grips' uniform
# displacement instead of uniform stress are left out of F (an assumption: not quantified here).
# Resolution: coarse default delta = 3 mm, m = 3 (dx = 1 mm); a study calibrates at its own resolutions.
name: cct_pmma_mode1
description: PMMA centre-cracked tension plate 60 x 120 mm, crack 2a = 20 mm; LEFM peak load 1.617 kN (K_Ic 1.025 MPa sqrt(m), Tada et al.)
material: {E: 3.0e9, nu: 0.38, rho: 1190, plane: stress, G0: 350, sigma_t: 9.0e6}
thickness: 0.005
body: {type: rectangle, min: [-0.03, -0.06], max: [0.03, 0.06]}
discretization: {horizon: 0.003, m: 3}
node_sets:
  top: {type: box, min: [-0.03, 0.0585], max: [0.03, 0.06]}
  bottom: {type: box, min: [-0.03, -0.06], max: [0.03, -0.0585]}
precracks:
  - {start: [-0.01, 0.0], end: [0.01, 0.0]}
boundary_conditions:
  - {type: velocity, set: top, component: y, value: 0.15, function: {type: ramp, t_ramp: 1.0e-4}}
  - {type: velocity, set: bottom, component: y, value: -0.15, function: {type: ramp, t_ramp: 1.0e-4}}
damping: 2000.0
time: {end_time: 2.0e-3, safety: 0.8}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 10, load: {set: top, component: y}, history_every: 5}  # peak force to ~6 N (0.4 %)
