# Parallel wheel travel on the reference CTBA: both wheel centres move +-50 mm together,
# quasi-statically. KPIs: wheel rate (fitted and from the compliance matrix), ride steer and
# ride camber, trailing-arm axial force peak to peak. At +50 mm the bump stops are 10 mm
# from contact (clearance 60 mm on the damper line).
rig: ctba_parallel_wheel_travel
description: Reference CTBA, parallel wheel travel +-50 mm, quasi-static.
model: !include ctba_reference.yaml
test:
  type: wheel_travel
  travel: parallel
  amplitude: 50         # mm
  input: sine           # 0, +50, 0, -50, 0 mm at both wheels
  points: 41            # quasi-static points
  period: 1.0           # s for the input's path, without the holds
  step: 0.002           # s (implicit: any step is stable; the holds find the equilibria)
  gravity: [0, 0, -9810]  # mm/s^2
  settle:
    velocity: 0.03      # mm/s, every free body slower than this ...
    angular_velocity: 0.03  # deg/s, ... and turning slower than this ...
    steps: 5            # ... for 5 steps in a row
    max_time: 2.0       # s per point

# A regression gate: the accepted run of this model (tests/reference/README.md).
compare:
  reference: ../tests/reference/ctba_parallel_wheel_travel.csv
  summary: ../tests/reference/ctba_parallel_wheel_travel.json
  x: travel_input
  tolerances: {actuator_force_L: 0.5%, actuator_force_R: 0.5%, toe_L: 1%, toe_R: 1%, camber_L: 0.5%, camber_R: 0.5%,
               trailing_arm_axial_force_L: 1%, wheel_rate_N_per_mm: 0.1%, wheel_rate_compliance_N_per_mm: 0.1%}
