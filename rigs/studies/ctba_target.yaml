# A target-seeking study of the reference CTBA: the wall thickness and the profile depth of the
# torsion beam that give a roll stiffness of 1100 N m/deg and a roll steer of 0.006 deg/deg.
# A 3 x 3 full-factorial scan first, then NLopt's BOBYQA from the scan's best design; the found
# design is written as rig files (the base rig plus its overrides) in out/ctba_target/best/
# and run there. Not a rig file: run it with
#   build/ctbarig study rigs/studies/ctba_target.yaml
study: ctba_target
description: Reference CTBA, the beam's wall and depth for roll stiffness 1100 N m/deg, roll steer 0.006 deg/deg.
tests:
  - {rig: ../ctba_opposite_wheel_travel.yaml, name: opposite}
  - {rig: ../ctba_lateral_load.yaml, name: lateral}
parameters:
  - name: wall
    path: [model.profiles.centre.thickness, model.profiles.end.thickness]
    unit: mm
    range: [4.5, 7.5]
  - name: depth
    path: [model.profiles.centre.flange, model.profiles.end.flange]
    unit: mm
    range: [70, 90]
design: {type: full_factorial, levels: 3}
targets:
  - {kpi: opposite.roll_stiffness_Nm_per_deg, value: 1100, tolerance: 0.5%}
  - {kpi: opposite.roll_steer_deg_per_deg, value: 0.006, tolerance: 2%}
  - {kpi: lateral.tip_displacement_mm, max: 2.1}    # a bound: the lateral compliance may not grow
optimise: {parameters: [wall, depth], algorithm: bobyqa, max_evaluations: 80, xtol: 1e-5}
