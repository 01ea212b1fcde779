# tools/test's real Slurm run (tools/slurm_check): 16 designs of the reference CTBA, a Latin
# hypercube over two hardpoints and the beam's wall, opposite travel and the lateral load.
study: slurm16
tests:
  - {rig: ../../../rigs/ctba_opposite_wheel_travel.yaml, name: opposite, set: [test.points=9]}
  - {rig: ../../../rigs/ctba_lateral_load.yaml, name: lateral}
parameters:
  - {name: pivot_z, path: model.ctba.hardpoints.trailing_arm_mount.2, unit: mm, delta: 5}
  - {name: beam_x, path: model.ctba.hardpoints.torsion_beam_mount.0, unit: mm, delta: 5}
  - {name: wall, path: [model.profiles.centre.thickness, model.profiles.end.thickness], unit: mm, delta: 0.5}
design: {type: latin_hypercube, samples: 16, seed: 2024}
targets:
  - {kpi: opposite.roll_stiffness_Nm_per_deg, min: 950, max: 1010}
plots: [opposite.roll_stiffness_Nm_per_deg]
