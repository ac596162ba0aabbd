# PMMA semi-circular bend (SCB) specimen, crack inclined beta = 30 deg from the vertical (mixed mode).
# Source: Ayatollahi M.R., Aliha M.R.M., Hassani M.M. (2006), Mater. Sci. Eng. A 417:348; docs/theory.md §7
# item 6; digitised paths in studies/references/data/scb-pmma-ayatollahi2006/ (studies/references/). SI units.
# Frame (the data's frame): origin at the centre of the flat edge, y towards the load point (0, R), R = 50 mm.
# Edge crack a = 0.3 R = 15 mm from the origin at 30 deg from the y axis: tip (7.5, 12.99) mm; supports on
# the flat edge at x = +-0.43 R = +-21.5 mm; load at the top.
# Assumptions: PMMA E 3.0 GPa, nu 0.38 (docs/theory.md §7: nu 0.38-0.4, an assumption), rho 1190; G0 = 350 J/m^2
# (K_Ic ~ 1.0 MPa sqrt(m)); sigma_t = 9 MPa for mnsc (K_Ic / sqrt(pi 4 mm), the same rule as the DLSP);
# thickness 5 mm; quasi-static loading with mass-proportional damping 2000 1/s. Zero-width crack started 0.5 mm
# outside the flat edge.
# Contacts (alike for every criterion): the two supports and the load are steel rollers of 10 mm diameter (the
# paper's fixture size is not in our sources: an assumption). Each acts through its contact zone, the specimen's
# nodes within the roller's radius 5 mm of its contact point ((+-21.5, 0) mm: y fixed, x free; (0, 50) mm: a
# velocity -0.2 m/s in y, ramped over 0.2 ms), and the bonds of these nodes never break (no_fail): a roller does not
# fracture, and the specimen under it is in compression, where the experiment shows no crack. Loaded on 1-2 mm of
# nodes instead (this case's earlier setup), Tresca and von Mises (blind to the sign of the stress) broke the load point at
# 0.4-0.5 ms and the notch never cracked. A 5 mm zone does not remove that for them (they still break the ring
# around the load zone first, ~2P/(pi t r) there: docs/validation.md); critical stretch, energy and mnsc are not
# affected by the compression.
# The run ends when the fracture is over (time.stop, alike for every criterion): the crack from the tip reaches the
# outline, or reaches a roller's zone (every_tip_reaches_boundary: a node next to the zone; the zone's bonds
# cannot break, so the crack can grow no further; once it is there the unbreakable bonds hold the halves, the
# force climbs again and the supports' zones tear: that is no longer the experiment; at delta 3 mm, m 4,
# MNSC's damage crept on around the zone to 6 ms at up to 0.96 of the peak force), or the load's force is below half
# its peak with no bond broken for 0.2 ms (40 um of load travel); end_time 6 ms is only an upper bound.
# Resolution: coarse default delta = 3 mm, m = 3 (dx = 1 mm), well under a minute on 2 cores.
# Publication quality (no paper resolution; this project's recommendation): delta = 2 mm, m = 4 (dx = 0.5 mm).
name: scb_pmma_b30
description: PMMA semi-circular bend, R = 50 mm, edge crack 15 mm at beta = 30 deg, supports at +-0.43 R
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
damping: 2000.0
time: {end_time: 6.0e-3, safety: 0.8, stop: {after_peak_quiet: 2.0e-4, drop_fraction: 0.5, crack_reaches_boundary: true, every_tip_reaches_boundary: true}}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 150}
