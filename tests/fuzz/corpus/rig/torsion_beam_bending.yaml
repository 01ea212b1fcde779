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

# Checked against CalculiX at every run: the final tip displacement within the paper's own
# error, 3.7 % (ctbarig is -1.81 %), and along the load ramp within 5 % of the peak.
compare:
  reference: ../tests/reference/torsion_beam_bending.csv
  summary: ../tests/reference/torsion_beam_bending.json
  x: load_factor
  tolerances: {tip_displacement: 5%, tip_displacement_mm: 3.7%}
