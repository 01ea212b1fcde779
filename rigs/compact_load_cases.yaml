# The compact axle (rigs/models/compact_ctba.yaml) on the K&C rig, load cases from a file:
# rigs/compact_load_cases.csv gives each quasi-static point's pad heights and lateral forces at
# the contact patches (a corner building up: roll with lateral force). The KPIs are those of
# opposite travel (travel: opposite) over the points, with the lateral force on.
rig: compact_load_cases
description: Compact CTBA with tyres, load cases from rigs/compact_load_cases.csv (roll with lateral force), quasi-static.
model: !include models/compact_ctba.yaml
test:
  type: wheel_travel
  travel: opposite
  input: file
  file: compact_load_cases.csv
  step: 0.002
  gravity: [0, 0, -9810]
  settle:
    velocity: 0.01
    angular_velocity: 0.01
    steps: 5
    max_time: 2.0
# A regression gate: the accepted run of this axle (tests/reference/README.md).
compare:
  reference: ../tests/reference/compact_load_cases.csv
  summary: ../tests/reference/compact_load_cases.json
  x: travel_input
  tolerances: {actuator_force_L: 0.5%, actuator_force_R: 0.5%, toe_L: 1%, toe_R: 1%, camber_L: 0.5%, camber_R: 0.5%,
               contact_patch_y_L: 1%, roll_stiffness_Nm_per_deg: 0.1%, roll_camber_deg_per_deg: 0.1%}
