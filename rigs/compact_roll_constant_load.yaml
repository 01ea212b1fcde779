# The compact axle (rigs/models/compact_ctba.yaml) on the K&C rig, roll at constant axle load:
# the pads roll by +-3 deg (left +T/2 tan(phi), right -T/2 tan(phi), T the wheel centres' track)
# and heave together so that their total vertical load stays at its design value. KPIs: roll
# stiffness, roll steer and camber at constant load, the load change left (none) and the heave.
rig: compact_roll_constant_load
description: Compact CTBA with tyres, roll +-3 deg at constant axle load, quasi-static.
model: !include models/compact_ctba.yaml
test:
  type: wheel_travel
  travel: roll
  amplitude: 3          # deg, the pads' roll angle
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
  reference: ../tests/reference/compact_roll_constant_load.csv
  summary: ../tests/reference/compact_roll_constant_load.json
  x: roll_input
  tolerances: {roll_torque: 0.5%, pad_heave: 1%, toe_L: 1%, toe_R: 1%, camber_L: 0.5%, camber_R: 0.5%,
               roll_stiffness_constant_load_Nm_per_deg: 0.1%, roll_steer_constant_load_deg_per_deg: 1%,
               roll_camber_constant_load_deg_per_deg: 0.1%}
