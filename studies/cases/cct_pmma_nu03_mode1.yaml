# PMMA centre-cracked tension (CCT) plate of the paper's PMMA (E 2.94 GPa, nu 0.3: the DLSP and impacted-beam
# cases): the mode-I calibration case of dlsp_a* and pmma_beam_* (cct_pmma_mode1 is the SCB's PMMA). SI units.
# Geometry as cct_pmma_mode1: width 2b = 60 mm, height 2h = 120 mm, thickness t = 5 mm, central crack 2a = 20 mm
# along y = 0; the top and bottom 1.5 mm are the grips (velocity +-v in y, ramped, x free).
# LEFM: K_I = sigma sqrt(pi a) F(a/b), F(l) = (1 - 0.025 l^2 + 0.06 l^4) sqrt(sec(pi l / 2)) (the centre-cracked
# strip; Tada H., Paris P.C., Irwin G.R., The Stress Analysis of Cracks Handbook, 3rd ed., ASME Press 2000,
# p. 2.2; 0.1 % for any a/b). F(1/3) = 1.0724. Peak load P = 2 b t K_Ic / (F(a/b) sqrt(pi a)).
# K_Ic = sqrt(E G0) = 1.014 MPa sqrt(m) (E 2.94 GPa, G0 350 J/m^2 as in dlsp_a30) -> sigma_c = 5.337 MPa,
# P = 1601 N (1.601 kN), the target in studies/criteria_calibrated.yaml.
# Loading: cct_pmma_mode1's slow pull scaled to this material: times by the ratio of the plane-stress wave speeds
# sqrt(E / (rho (1 - nu^2))), the grip speed so that the strain reached at the end is the same multiple (~2x) of
# the LEFM failure strain sigma_c / E; damping scaled with the inverse time. Same caveats (finite h/b = 2,
# uniform grip displacement) as cct_pmma_mode1.
name: cct_pmma_nu03_mode1
description: PMMA (E 2.94 GPa, nu 0.3) centre-cracked tension plate 60 x 120 mm, crack 2a = 20 mm; LEFM peak load 1.601 kN (K_Ic 1.014 MPa sqrt(m), Tada et al.)
material: {E: 2.94e9, nu: 0.3, rho: 1190, plane: stress, G0: 350, sigma_t: 9.0e6}
thickness: 0.005
body: {type: rectangle, min: [-0.03, -0.06], max: [0.03, 0.06]}
discretization: {horizon: 0.003, m: 3}
node_sets:
  top: {type: box, min: [-0.03, 0.0585], max: [0.03, 0.06]}
  bottom: {type: box, min: [-0.03, -0.06], max: [0.03, -0.0585]}
precracks:
  - {start: [-0.01, 0.0], end: [0.01, 0.0]}
boundary_conditions:
  - {type: velocity, set: top, component: y, value: 0.145, function: {type: ramp, t_ramp: 1.0e-4}}
  - {type: velocity, set: bottom, component: y, value: -0.145, function: {type: ramp, t_ramp: 1.0e-4}}
damping: 2000.0
time: {end_time: 2.1e-3, safety: 0.8}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 10, load: {set: top, component: y}, history_every: 5}  # the peak force to a fraction of a per cent
