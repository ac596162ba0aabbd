# PMMA diagonally loaded square plate (DLSP), crack inclination alpha = 0 deg (pure mode I).
# Source: Dipasquale et al. §4.1, experiment Ayatollahi & Aliha (2009), Eng. Fract. Mech.
# 76:1563; docs/theory.md §7 item 1. SI units (m, Pa, kg/m^3, s).
#
# Frame: square centred at the origin, edges along x and y (the PD grid is aligned with the plate edges, as
# in the paper's Fig. 5). The plate is pulled apart along the diagonal through the lower-left and upper-right
# corners (load axis at +45 deg). alpha is the angle between the crack and the line perpendicular to the load
# axis (alpha = 0: pure mode I, 62.5 deg: pure mode II), so the crack direction is (-45 + alpha) deg from +x.
#
# Assumptions the sources leave open (written here, see docs/validation.md):
# - Material: the paper's PMMA of §4.2 (E 2.94 GPa, nu 0.3, rho 1190); the DLSP paper's own values are not
#   in our sources. G0 = 350 J/m^2 (K_Ic ~ 1.0 MPa sqrt(m), G0 = K_Ic^2/E plane stress; typical PMMA).
# - sigma_t = 9 MPa for mnsc: K_Ic / sqrt(pi delta) at the paper's best horizon delta = 4 mm (this
#   project's choice; the paper gives no strength for this plate).
# - Crack centre shifted 0.1 mm in +x so that no grid node lies exactly on the crack line at any dx.
# - Loading: the corner fixtures are modelled as two clamped corner triangles (legs 50 mm along each edge
#   of the plate; the fixture size is not in our sources) moved at +-v along the diagonal (v = 0.1 m/s per
#   corner, both components v/sqrt(2), ramped over 0.5 ms). Quasi-static: mass-proportional damping 2000 1/s
#   (about 10 % of critical on the first plate mode); the slow pull is ~40 wave transits of the diagonal
#   before the crack starts.
# - Grips: the fixtures are steel and do not fracture, so every bond touching a grip node is unbreakable
#   (no_fail; without it mnsc also breaks bonds inside the rigid grip, whose nodal stress is high next to the
#   grip edge). no_fail does not protect the plate nodes just outside a grip, so the grips stay large: with
#   30 mm grips + no_fail critical_stretch grows the crack from the tips, but mnsc tears the plate along the
#   grip edge and no crack leaves the tips by 3 ms (docs/validation.md). Large grips keep the contact stress
#   below the crack-tip stress for both criteria.
# - Plane stress, thickness 5 mm.
# - The run ends when the fracture is over (time.stop, the same for every criterion), at the first of: the
#   grip force (the upper grip's y component, output.load) is below 10 % of its peak (the plate is in two
#   pieces; the damping drag on a free half is ~1 %) with no bond broken for 0.2 ms; the cracks of both
#   tips have reached the outline or a grip (every_tip_reaches_boundary; not crack_reaches_boundary, which
#   ends the run when the first of the two cracks reaches an edge while the other still grows); the crack
#   grown from the pre-crack has been still for 0.5 ms after the force peak (crack_quiet: at delta 4 mm,
#   m 4, MNSC's tip cracks arrest at ~3.1 ms while cracks from the grip edges grow on, ~60 % of the peak
#   force at 6 ms; 0.5 ms is longer than the ~0.3 ms pause of a von Mises branch that then grew on, and
#   ~4 wave transits of the diagonal). end_time 6 ms is only an upper bound (3 ms cut mnsc's crack short
#   at 30 deg, still growing at 77-84 % of its peak force).
# Resolution: coarse default delta = 5 mm, m = 3 (dx = 1.67 mm), ~15 s on 1 thread (docs/validation.md).
# Publication quality (paper Fig. 8): delta = 4 mm, m = 4 (dx = 1 mm); m-convergence at delta = 5 mm.
name: dlsp_a00
description: PMMA diagonally loaded square plate, 150 x 150 x 5 mm, central crack 45 mm at alpha = 0 deg
material: {E: 2.94e9, nu: 0.3, rho: 1190, plane: stress, G0: 350, sigma_t: 9.0e6}
thickness: 0.005
body: {type: rectangle, min: [-0.075, -0.075], max: [0.075, 0.075]}
discretization: {horizon: 0.005, m: 3}
node_sets:
  grip_ur: {type: polygon, points: [[0.08, 0.08], [0.02, 0.08], [0.08, 0.02]]}
  grip_ll: {type: polygon, points: [[-0.08, -0.08], [-0.02, -0.08], [-0.08, -0.02]]}
no_fail: [grip_ur, grip_ll]   # fixtures do not fracture (see above)
precracks:
  - {start: [-0.015810, 0.015910], end: [0.016010, -0.015910]}   # 2a = 45 mm at -45 deg from +x
boundary_conditions:
  - {type: velocity, set: grip_ur, component: both, value: 0.0707107, function: {type: ramp, t_ramp: 5.0e-4}}
  - {type: velocity, set: grip_ll, component: both, value: -0.0707107, function: {type: ramp, t_ramp: 5.0e-4}}
damping: 2000.0
time: {end_time: 0.006, safety: 0.8, stop: {after_peak_quiet: 2.0e-4, drop_fraction: 0.1, every_tip_reaches_boundary: true, crack_quiet: 5.0e-4}}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 300, load: {set: grip_ur, component: y}}  # one per 20 us, as at the 3 ms end
