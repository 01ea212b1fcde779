# Paper Section 2.2, static bending test, on the reference torsion beam: the left end
# clamped, 200 N down at the right end (on the beam axis, through a rigid end section).
# KPI tip_displacement_mm. CalculiX check: tests/test_torsion_beam.c.
rig: torsion_beam_bending
description: Reference torsion beam, left end clamped, 200 N down at the right end.
model: !include models/torsion_beam.yaml
test:
  type: static_load
  step: 0.001           # s
  ramp: 0.05            # s
  max_time: 3.0         # s
  settle: {velocity: 1.0e-4, angular_velocity: 1.0e-4, force: 1.0e-6}   # mm/s, deg/s, relative
  loads:
    - node: tb.end
      force: [0, 0, -200]   # N
