# A static-load case on the K&C rig: the reference CTBA on its wheel pads (the actuators hold
# the wheel centres at their design height and leave them free in x, y and the rotations),
# 1000 N lateral (+y, to the left) at each wheel centre, as a cornering force would push the
# axle. KPI: the left wheel centre's lateral displacement; channels: toe and camber (lateral
# force steer and camber), the pivot bush forces.
rig: ctba_lateral_load
description: Reference CTBA on its wheel pads, 1000 N lateral at each wheel centre.
model: !include ctba_reference.yaml
test:
  type: static_load
  step: 0.002           # s
  ramp: 0.1             # s, smoothstep from 0 to the full load
  max_time: 3.0         # s
  gravity: [0, 0, -9810]  # mm/s^2
  settle: {velocity: 0.01, angular_velocity: 0.01, force: 1.0e-6, steps: 5}
  loads:
    - {point: axle.wheel_centre_L, force: [0, 1000, 0]}   # N
    - {point: axle.wheel_centre_R, force: [0, 1000, 0]}

# A regression gate: the accepted run of this model (tests/reference/README.md).
compare:
  reference: ../tests/reference/ctba_lateral_load.csv
  summary: ../tests/reference/ctba_lateral_load.json
  x: load_factor
  tolerances: {tip_displacement: 1%, toe_L: 1%, toe_R: 1%, tip_displacement_mm: 0.1%}
