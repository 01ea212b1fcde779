# A sensitivity study of the reference CTBA (rigs/ctba_reference.yaml): one parameter at a time,
# the hardpoints of the arm +-5 mm, the beam's wall thickness +-0.5 mm and the depth of its
# profiles (the channels' flanges) +-5 mm, each design through the three K&C tests. Not a rig
# file: run it with
#   build/ctbarig study rigs/studies/ctba_sensitivity.yaml
# (results in out/ctba_sensitivity/: results.csv, sensitivity.csv, plots/tornado_*.png).
study: ctba_sensitivity
description: Reference CTBA, hardpoints +-5 mm, wall thickness +-0.5 mm, profile depth +-5 mm.
tests:
  - {rig: ../ctba_opposite_wheel_travel.yaml, name: opposite}
  - {rig: ../ctba_parallel_wheel_travel.yaml, name: parallel}
  - {rig: ../ctba_lateral_load.yaml, name: lateral}
parameters:                 # dotted --set paths; delta: about the base value, in the path's unit
  - {name: pivot_x, path: model.ctba.hardpoints.trailing_arm_mount.0, unit: mm, delta: 5}
  - {name: pivot_z, path: model.ctba.hardpoints.trailing_arm_mount.2, unit: mm, delta: 5}
  - {name: beam_x, path: model.ctba.hardpoints.torsion_beam_mount.0, unit: mm, delta: 5}
  - {name: beam_z, path: model.ctba.hardpoints.torsion_beam_mount.2, unit: mm, delta: 5}
  - name: spring_x          # the spring moves as a whole: both its ends
    path: [model.ctba.hardpoints.spring_lower.0, model.ctba.hardpoints.spring_upper.0]
    unit: mm
    delta: 5
  - name: wall              # the sheet of every profile of the beam
    path: [model.profiles.centre.thickness, model.profiles.end.thickness]
    unit: mm
    delta: 0.5
  - name: depth             # the channels' legs
    path: [model.profiles.centre.flange, model.profiles.end.flange]
    unit: mm
    delta: 5
design: {type: one_at_a_time}
