# Opposite wheel travel of the reference CTBA where it is linear (+-2 mm, no spring preload, no
# gravity), so that a linear CalculiX deck of the whole axle is its reference (the paper's
# Table 4, made open; README "The whole CTBA against CalculiX"). Checked at every run: roll
# stiffness and trailing-arm axial force peak to peak within 3 % (the requirement; the paper's
# errors were 2.32 % and 2.90 %), roll camber within 1 %, the roll torque, wheel force and camber
# curves within 3 % / 1 % of their peaks. Not checked point by point: the trailing-arm force
# (ctbarig's has an even part, 0.34 N at 2 mm of a 2.7 N swing, from the turned arms' geometry,
# which a linear deck cannot have; its peak to peak is checked) and toe (roll steer is +6.3 %
# off CalculiX at 20 mm shells, about +3.4 % off its mesh limit: an open gap).
rig: ctba_opposite_wheel_travel_linear
description: Reference CTBA, opposite wheel travel +-2 mm without preload and gravity, against CalculiX.
model: !include ctba_reference.yaml
set:
  - model.ctba.spring.preload=0
test:
  type: wheel_travel
  travel: opposite
  amplitude: 2          # mm
  input: sine
  points: 9
  period: 1.0           # s
  step: 0.002           # s
  settle: {velocity: 0.001, angular_velocity: 0.001, steps: 5, max_time: 2.0}
compare:
  reference: ../tests/reference/ctba_opposite_wheel_travel_linear.csv
  summary: ../tests/reference/ctba_opposite_wheel_travel_linear.json
  x: travel_input
  tolerances: {roll_torque: 3%, actuator_force_L: 3%, actuator_force_R: 3%, camber_L: 1%, camber_R: 1%,
               roll_stiffness_Nm_per_deg: 3%, trailing_arm_axial_force_p2p_N: 3%,
               trailing_arm_axial_force_p2p_R_N: 3%, roll_camber_deg_per_deg: 1%}
