# The first six natural frequencies of the clamped-free reference torsion beam (a check the
# paper did not make), from the linearised model. KPIs frequency_N_Hz.
rig: torsion_beam_modes
description: Reference torsion beam, left end clamped, right end free; natural frequencies.
model: !include models/torsion_beam.yaml
test:
  type: modes
  count: 6
