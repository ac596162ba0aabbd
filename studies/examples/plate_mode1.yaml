# A small mode-I example: a PMMA plate with a central pre-crack, pulled apart at its top and bottom edges.
# SI units throughout (m, Pa, kg/m^3, s).
name: plate_mode1
description: PMMA plate, central crack, top and bottom edges pulled at 0.5 m/s (critical stretch)
material: {E: 2.94e9, nu: 0.3, rho: 1190, plane: stress, G0: 300}
thickness: 0.005
body: {type: rectangle, min: [0, 0], max: [0.05, 0.05]}
discretization: {horizon: 0.002, m: 4}        # dx = 0.5 mm -> 10,000 nodes
node_sets:
  top: {type: box, min: [0, 0.049], max: [0.05, 0.05]}        # the two top rows
  bottom: {type: box, min: [0, 0], max: [0.05, 0.001]}
precracks:
  - {start: [0.015, 0.025], end: [0.035, 0.025]}
boundary_conditions:
  - {type: velocity, set: top, component: y, value: 0.5, function: {type: ramp, t_ramp: 5.0e-6}}
  - {type: velocity, set: bottom, component: y, value: -0.5, function: {type: ramp, t_ramp: 5.0e-6}}
time: {end_time: 1.5e-4, safety: 0.8}
criterion: {name: critical_stretch, params: {}}   # s0 from material.G0 (LPS formula)
output: {snapshots: 10, fields: [stress]}
