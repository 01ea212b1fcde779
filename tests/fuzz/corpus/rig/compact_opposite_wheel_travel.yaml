# The compact axle (rigs/models/compact_ctba.yaml) on the K&C rig, opposite wheel travel
# +-40 mm at the pads (through the tyres). KPIs: roll stiffness, roll steer and camber,
# trailing-arm forces.
rig: compact_opposite_wheel_travel
description: Compact CTBA with tyres, opposite wheel travel +-40 mm, quasi-static.
model: !include models/compact_ctba.yaml
test:
  type: wheel_travel
  travel: opposite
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
  reference: ../tests/reference/compact_opposite_wheel_travel.csv
  summary: ../tests/reference/compact_opposite_wheel_travel.json
  x: travel_input
  tolerances: {roll_torque: 0.5%, trailing_arm_axial_force_L: 1%, toe_L: 1%, toe_R: 1%, camber_L: 0.5%,
               camber_R: 0.5%, roll_stiffness_Nm_per_deg: 0.1%, roll_steer_deg_per_deg: 1%,
               roll_camber_deg_per_deg: 0.1%, roll_rate_compliance_Nm_per_deg: 0.1%}
