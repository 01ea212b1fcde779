# The compact axle (rigs/models/compact_ctba.yaml) on the K&C rig's pads (holding their height
# through the tyres, floating in x and y), a force test: 1 kN lateral (+y) at each contact patch, in phase, as in a corner.
# KPIs: the left loaded point's displacement along its load and the force-based roll centre
# height (the pads' vertical load transfer, README); channels: toe, camber, the
# contact patches. The matching compliance KPIs of the 12 x 12 matrix are in every
# wheel-travel run (README, "K&C report metrics"); tests/test_own_axle.c checks they agree.
rig: compact_lateral_load
description: Compact CTBA with tyres on its pads, 1 kN lateral (+y) at each contact patch, in phase, as in a corner.
model: !include models/compact_ctba.yaml
test:
  type: static_load
  step: 0.002
  ramp: 0.1
  max_time: 3.0
  gravity: [0, 0, -9810]
  settle: {velocity: 0.01, angular_velocity: 0.01, force: 1.0e-6, steps: 5}
  loads:
    - {point: axle.contact_patch_L, force: [0, 1000, 0]}   # N
    - {point: axle.contact_patch_R, force: [0, 1000, 0]}
# A regression gate: the accepted run of this axle (tests/reference/README.md).
compare:
  reference: ../tests/reference/compact_lateral_load.csv
  summary: ../tests/reference/compact_lateral_load.json
  x: load_factor
  tolerances: {tip_displacement: 1%, toe_L: 1%, toe_R: 1%, camber_L: 1%, tip_displacement_mm: 0.1%,
               roll_centre_height_force_mm: 0.1%}
