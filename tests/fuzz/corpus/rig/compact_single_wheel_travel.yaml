# The compact axle (rigs/models/compact_ctba.yaml) on the K&C rig, single-wheel travel
# +-40 mm at the left pad (through the tyre), the right pad holding its height. KPIs: the
# single wheel rate, the other wheel's load (the beam's coupling), toe, camber.
rig: compact_single_wheel_travel
description: Compact CTBA with tyres, single-wheel travel +-40 mm, quasi-static.
model: !include models/compact_ctba.yaml
test:
  type: wheel_travel
  travel: single
  amplitude: 40
  input: sine
  points: 41
  period: 1.0
  step: 0.002
  gravity: [0, 0, -9810]
  settle:
    velocity: 0.01
    angular_velocity: 0.01
    steps: 5
    max_time: 2.0
# A regression gate: the accepted run of this axle (tests/reference/README.md).
compare:
  reference: ../tests/reference/compact_single_wheel_travel.csv
  summary: ../tests/reference/compact_single_wheel_travel.json
  x: travel_input
  tolerances: {actuator_force_L: 0.5%, actuator_force_R: 0.5%, toe_L: 1%, camber_L: 0.5%,
               single_wheel_rate_N_per_mm: 0.1%, single_wheel_coupling_N_per_mm: 0.2%}
