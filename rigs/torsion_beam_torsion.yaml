# Paper Section 2.2, static torsion test, on the reference torsion beam: the left end
# clamped, 200 N m about the beam axis at the right end. KPI twist_angle_deg.
rig: torsion_beam_torsion
description: Reference torsion beam, left end clamped, 200 N m about the beam axis at the right end.
model: !include models/torsion_beam.yaml
test:
  type: static_load
  step: 0.001           # s
  ramp: 0.05            # s
  max_time: 3.0         # s
  settle: {velocity: 1.0e-4, angular_velocity: 1.0e-4, force: 1.0e-6}
  loads:
    - node: tb.end
      moment: [0, -200000, 0]   # N mm, about the beam axis (-y)

# Checked against CalculiX at every run: the twist within the paper's own error, 4.4 %
# (ctbarig is -2.11 %), and along the load ramp within 6 % of the peak.
compare:
  reference: ../tests/reference/torsion_beam_torsion.csv
  summary: ../tests/reference/torsion_beam_torsion.json
  x: load_factor
  tolerances: {tip_rotation: 6%, twist_angle_deg: 4.4%}
