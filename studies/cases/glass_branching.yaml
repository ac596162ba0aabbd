# Dynamic crack branching in soda-lime glass (Ha & Bobaru 2010, Int. J. Fract. 162:229).
# Source: REFERENCE.md §7 item 5. SI units.
# Frame: plate x in [0, 100] mm, y in [0, 40] mm; pre-notch from the left edge along y = 20 mm, 50 mm long.
# Given: E 72 GPa, rho 2440, G0 3.8 J/m^2, delta 1 mm; step traction on the top and bottom edges,
# 12 MPa as in Ha & Bobaru (a public input uses 2 MPa). Branching expected; tip speed below c_R.
# Assumptions: nu = 0.22 (soda-lime glass; bond-based Ha & Bobaru implies 1/3); sigma_t = 40 MPa for mnsc
# (typical soda-lime strength, assumed: must exceed the 12 MPa far field); thickness 1 mm (2D plane stress);
# the traction acts from t = 0 (step) on a 1 mm band of nodes at each edge (a single loaded row is torn
# off): with dx = 1/3 mm the band holds 3 rows (layers: 3); at dx = 0.25 mm it holds 4 rows: set layers: 4.
# delta must stay ~1 mm: at delta = 2 mm the LPS critical stretch (1.9e-4) is barely above the far-field
# strain 12 MPa / E = 1.7e-4 and the whole plate fails.
# End time 46 us (Ha & Bobaru). Zero-width notch started 1 mm outside the left edge.
# Resolution: coarse default delta = 1 mm, m = 3 (dx = 0.33 mm), well under a minute on 2 cores.
# Publication quality (Ha & Bobaru 2010): delta = 1 mm, m = 4 (dx = 0.25 mm).
name: glass_branching
description: soda-lime glass plate 100 x 40 mm, 50 mm edge notch, 12 MPa step traction on top and bottom
material: {E: 7.2e10, nu: 0.22, rho: 2440, plane: stress, G0: 3.8, sigma_t: 4.0e7}
thickness: 0.001
body: {type: rectangle, min: [0, 0], max: [0.1, 0.04]}
discretization: {horizon: 0.001, m: 3}
node_sets:
  top: {type: box, min: [-0.001, 0.039], max: [0.101, 0.041]}
  bottom: {type: box, min: [-0.001, -0.001], max: [0.101, 0.001]}
precracks:
  - {start: [-0.001, 0.02], end: [0.05, 0.02]}
loads:
  - {type: traction, set: top, component: y, value: 1.2e7, layers: 3}
  - {type: traction, set: bottom, component: y, value: -1.2e7, layers: 3}
time: {end_time: 4.6e-5, safety: 0.8}
criterion: {name: critical_stretch, params: {}}
output: {snapshots: 46}
