# PMMA semi-circular bend (SCB) specimen, crack inclined beta = 20 deg from the vertical (mixed mode).
# Source: Ayatollahi M.R., Aliha M.R.M., Hassani M.M. (2006), Mater. Sci. Eng. A 417:348 (the beta = 20 deg panel of
# its crack-path figure). Everything but beta as in scb_pmma_b30.yaml (material, contact zones of the rollers, load, damping, stop rule, resolution).
# Frame: origin at the centre of the flat edge, y towards the load point (0, R), R = 50 mm.
# Edge crack a = 15 mm from the origin at 20 deg from the y axis: tip (15 sin beta, 15 cos beta) =
# (5.13, 14.10) mm; zero-width, started 0.5 mm outside the flat edge on the same line.
# References: scb_pmma_b20_experiment_fig (measured path), scb_pmma_b20_gmts_fig (GMTS prediction).
name: scb_pmma_b20
description: PMMA semi-circular bend, R = 50 mm, edge crack 15 mm at beta = 20 deg, supports at +-0.43 R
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
  - {start: [-0.00017101, -0.000469846], end: [0.0051303, 0.0140954]}
boundary_conditions:
  - {type: roller, set: support_left, component: y}
  - {type: roller, set: support_right, component: y}
  - {type: velocity, set: load, component: y, value: -0.2, function: {type: ramp, t_ramp: 2.0e-4}}
damping: 2000.0
time: {end_time: 6.0e-3, safety: 0.8, stop: {after_peak_quiet: 2.0e-4, drop_fraction: 0.5, crack_reaches_boundary: true, every_tip_reaches_boundary: true}}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 150}
