# Opposite wheel travel (the paper's Section 3, Fig. 8) on the reference CTBA: the wheel
# centres move +-50 mm in opposite directions, quasi-statically. KPIs: roll stiffness
# (fitted and from the compliance matrix), trailing-arm axial force peak to peak, roll steer
# and roll camber.
rig: ctba_opposite_wheel_travel
description: Reference CTBA, opposite wheel travel +-50 mm, quasi-static.
model: !include ctba_reference.yaml
test:
  type: wheel_travel
  travel: opposite
  amplitude: 50         # mm
  input: sine           # 0, +50, 0, -50, 0 mm at the left wheel
  points: 41            # quasi-static points
  period: 1.0           # s for the input's path, without the holds
  step: 0.002           # s (implicit: any step is stable; the holds find the equilibria)
  gravity: [0, 0, -9810]  # mm/s^2
  settle:
    velocity: 0.01      # mm/s, every free body slower than this ...
    angular_velocity: 0.01  # deg/s, ... and turning slower than this ...
    steps: 5            # ... for 5 steps in a row
    max_time: 2.0       # s per point

# A regression gate: the accepted run of this model (tests/reference/README.md; the CalculiX
# cross-check of the whole axle is tests/test_ctba_ccx.c).
compare:
  reference: ../tests/reference/ctba_opposite_wheel_travel.csv
  summary: ../tests/reference/ctba_opposite_wheel_travel.json
  x: travel_input
  tolerances: {roll_torque: 0.5%, trailing_arm_axial_force_L: 1%, trailing_arm_axial_force_R: 1%, toe_L: 1%,
               toe_R: 1%, camber_L: 0.5%, camber_R: 0.5%, beam_twist: 0.5%,
               roll_stiffness_Nm_per_deg: 0.1%, trailing_arm_axial_force_p2p_N: 0.5%,
               roll_steer_deg_per_deg: 1%, roll_camber_deg_per_deg: 0.1%, roll_rate_compliance_Nm_per_deg: 0.1%}
