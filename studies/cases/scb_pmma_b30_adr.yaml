# PMMA semi-circular bend (SCB) specimen, crack inclined beta = 30 deg from the vertical (mixed mode): quasi-static
# variant (adaptive dynamic relaxation, docs/quasi-static.md). Everything but the solver is scb_pmma_b30.yaml
# (geometry, material, grips, assumptions, resolution: see its comments). solver adr: N = 200 displacement-
# controlled load steps span the explicit run's end time T; the load point's prescribed velocity (-0.2 m/s, ramped
# over 0.2 ms) becomes its displacement at the pseudo-time k T / N (0.2 m/s x (t - 0.1 ms) after the ramp; 1.18 mm
# at T = 6 ms). No mass damping (the relaxation chooses its own); failure is evaluated at each converged state,
# re-equilibrated up to 200 times per step. time: defines T
# and keeps the explicit case's stop rules (read in pseudo-time, per load step). Pseudo-times are not physical:
# initiation times and tip speeds of the path analysis mean nothing for this variant. Compared with
# scb_pmma_b30.yaml in docs/quasi-static.md.
name: scb_pmma_b30_adr
description: PMMA semi-circular bend, R = 50 mm, edge crack 15 mm at beta = 30 deg, supports at +-0.43 R (quasi-static, adr)
material: {E: 3.0e9, nu: 0.38, rho: 1190, plane: stress, G0: 350, sigma_t: 9.0e6}
thickness: 0.005
body: {type: half_disc, center: [0, 0], radius: 0.05, angle_deg: 90}
discretization: {horizon: 0.003, m: 3}
node_sets:
  support_left: {type: circle, center: [-0.0215, 0.0], radius: 0.005}    # roller contact zones (header)
  support_right: {type: circle, center: [0.0215, 0.0], radius: 0.005}
  load: {type: circle, center: [0.0, 0.05], radius: 0.005}
no_fail: [support_left, support_right, load]   # steel rollers do not fracture
precracks:
  - {start: [-0.00025, -0.000433], end: [0.0075, 0.0129904]}
boundary_conditions:
  - {type: roller, set: support_left, component: y}
  - {type: roller, set: support_right, component: y}
  - {type: velocity, set: load, component: y, value: -0.2, function: {type: ramp, t_ramp: 2.0e-4}}
time: {end_time: 6.0e-3, safety: 0.8, stop: {after_peak_quiet: 2.0e-4, drop_fraction: 0.5, crack_reaches_boundary: true, every_tip_reaches_boundary: true}}
criterion: {name: critical_stretch, params: {}}
solver: {type: adr, load_steps: 200, tolerance: 1.0e-4, max_reequilibrations: 200}
output: {snapshots: 200}
