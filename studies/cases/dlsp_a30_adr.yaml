# PMMA diagonally loaded square plate (DLSP), crack inclination alpha = 30 deg (mixed mode): quasi-static variant
# (adaptive dynamic relaxation, docs/quasi-static.md). Everything but the solver is dlsp_a30.yaml (geometry,
# material, grips, assumptions, resolution: see its comments). solver adr: N = 200 displacement-controlled load
# steps span the explicit run's end time T; each grip's prescribed velocity (0.0707 m/s per component, ramped over
# 0.5 ms) becomes its displacement at the pseudo-time k T / N (0.0707 m/s x (t - 0.25 ms) after the ramp; 0.194 mm
# at T = 3 ms). No mass damping (the relaxation chooses its own); failure is evaluated at each converged state,
# re-equilibrated up to 200 times per step. time: defines T
# and keeps the explicit case's stop rules (read in pseudo-time, per load step). Pseudo-times are not physical:
# initiation times and tip speeds of the path analysis mean nothing for this variant. Compared with dlsp_a30.yaml
# in docs/quasi-static.md.
name: dlsp_a30_adr
description: PMMA diagonally loaded square plate, 150 x 150 x 5 mm, central crack 45 mm at alpha = 30 deg (quasi-static, adr)
material: {E: 2.94e9, nu: 0.3, rho: 1190, plane: stress, G0: 350, sigma_t: 9.0e6}
thickness: 0.005
body: {type: rectangle, min: [-0.075, -0.075], max: [0.075, 0.075]}
discretization: {horizon: 0.005, m: 3}
node_sets:
  grip_ur: {type: polygon, points: [[0.08, 0.08], [0.02, 0.08], [0.08, 0.02]]}
  grip_ll: {type: polygon, points: [[-0.08, -0.08], [-0.02, -0.08], [-0.08, -0.02]]}
no_fail: [grip_ur, grip_ll]   # fixtures do not fracture (see above)
precracks:
  - {start: [-0.021633, 0.005823], end: [0.021833, -0.005823]}   # 2a = 45 mm at -15 deg from +x
boundary_conditions:
  - {type: velocity, set: grip_ur, component: both, value: 0.0707107, function: {type: ramp, t_ramp: 5.0e-4}}
  - {type: velocity, set: grip_ll, component: both, value: -0.0707107, function: {type: ramp, t_ramp: 5.0e-4}}
time: {end_time: 0.003, safety: 0.8, stop: {after_peak_quiet: 2.0e-4, drop_fraction: 0.1, every_tip_reaches_boundary: true, crack_quiet: 5.0e-4}}
criterion: {name: critical_stretch, params: {}}
solver: {type: adr, load_steps: 200, tolerance: 1.0e-4, max_reequilibrations: 200}
output: {snapshots: 200, load: {set: grip_ur, component: y}}
