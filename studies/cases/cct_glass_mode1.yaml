# Soda-lime glass centre-cracked tension (CCT) plate: the mode-I calibration case of glass_branching. SI units.
# Geometry as cct_pmma_mode1: width 2b = 60 mm, height 2h = 120 mm, thickness t = 5 mm, central crack 2a = 20 mm
# along y = 0; the top and bottom 1.5 mm are the grips (velocity +-v in y, ramped, x free).
# LEFM: K_I = sigma sqrt(pi a) F(a/b), F(l) = (1 - 0.025 l^2 + 0.06 l^4) sqrt(sec(pi l / 2)) (the centre-cracked
# strip; Tada H., Paris P.C., Irwin G.R., The Stress Analysis of Cracks Handbook, 3rd ed., ASME Press 2000,
# p. 2.2; 0.1 % for any a/b). F(1/3) = 1.0724. Peak load P = 2 b t K_Ic / (F(a/b) sqrt(pi a)).
# K_Ic = sqrt(E G0) = 0.523 MPa sqrt(m) (E 72 GPa, G0 3.8 J/m^2 as in glass_branching; measured soda-lime K_Ic is
# about 0.75 MPa sqrt(m), so the case's G0 is on the low side) -> sigma_c = 2.752 MPa, P = 825.6 N (0.8256 kN).
# Loading: cct_pmma_mode1's slow pull scaled to this material: times by the ratio of the plane-stress wave speeds
# sqrt(E / (rho (1 - nu^2))), the grip speed so that the strain reached at the end is the same multiple (~2x) of
# the LEFM failure strain sigma_c / E; damping scaled with the inverse time. Same caveats (finite h/b = 2,
# uniform grip displacement) as cct_pmma_mode1.
# Resolution: coarse default delta = 1 mm, m = 3 (as glass_branching; dx = 0.33 mm gives 65,000 nodes here).
name: cct_glass_mode1
description: soda-lime glass centre-cracked tension plate 60 x 120 mm, crack 2a = 20 mm; LEFM peak load 0.826 kN (K_Ic 0.523 MPa sqrt(m), Tada et al.)
material: {E: 7.2e10, nu: 0.22, rho: 2440, plane: stress, G0: 3.8, sigma_t: 4.0e7}
thickness: 0.005
body: {type: rectangle, min: [-0.03, -0.06], max: [0.03, 0.06]}
discretization: {horizon: 0.001, m: 3}
node_sets:
  top: {type: box, min: [-0.03, 0.0585], max: [0.03, 0.06]}
  bottom: {type: box, min: [-0.03, -0.06], max: [0.03, -0.0585]}
precracks:
  - {start: [-0.01, 0.0], end: [0.01, 0.0]}
boundary_conditions:
  - {type: velocity, set: top, component: y, value: 0.0103, function: {type: ramp, t_ramp: 3.0e-5}}
  - {type: velocity, set: bottom, component: y, value: -0.0103, function: {type: ramp, t_ramp: 3.0e-5}}
damping: 6500.0
time: {end_time: 6.2e-4, safety: 0.8}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 10, load: {set: top, component: y}, history_every: 5}  # the peak force to a fraction of a per cent
