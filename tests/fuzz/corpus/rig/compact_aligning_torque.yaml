# The compact axle (rigs/models/compact_ctba.yaml) on the K&C rig's pads (holding their height
# through the tyres, floating in x and y), a force test: 100 N m aligning torque (about +z) at each wheel.
# KPI: the left wheel centre's rotation about the moment's axis; channels: toe, camber, the
# contact patches. The matching compliance KPIs of the 12 x 12 matrix are in every
# wheel-travel run (README, "K&C report metrics"); tests/test_own_axle.c checks they agree.
rig: compact_aligning_torque
description: Compact CTBA with tyres on its pads, 100 N m aligning torque (about +z) at each wheel.
model: !include models/compact_ctba.yaml
test:
  type: static_load
  step: 0.002
  ramp: 0.1
  max_time: 3.0
  gravity: [0, 0, -9810]
  settle: {velocity: 0.01, angular_velocity: 0.01, force: 1.0e-6, steps: 5}
  loads:
    - {point: axle.wheel_centre_L, moment: [0, 0, 100000]}   # N mm
    - {point: axle.wheel_centre_R, moment: [0, 0, 100000]}
# A regression gate: the accepted run of this axle (tests/reference/README.md).
compare:
  reference: ../tests/reference/compact_aligning_torque.csv
  summary: ../tests/reference/compact_aligning_torque.json
  x: load_factor
  tolerances: {tip_rotation: 1%, toe_L: 1%, toe_R: 1%, camber_L: 1%, twist_angle_deg: 0.1%}
