# The first six natural frequencies of the clamped-free reference torsion beam (a check the
# paper did not make), from the linearised model. KPIs frequency_N_Hz.
# The paper's 5 + 1 + 5 elements are made for static loads: with lumped masses a 600 mm
# element carries no mass between its ends, so for modes the regions are refined here.
rig: torsion_beam_modes
description: Reference torsion beam, left end clamped, right end free; natural frequencies.
model: !include models/torsion_beam.yaml
set:
  - model.torsion_beams.tb.regions.0.elements=10
  - model.torsion_beams.tb.regions.1.elements=24
  - model.torsion_beams.tb.regions.2.elements=10
test:
  type: modes
  count: 6

# Checked against CalculiX *FREQUENCY at every run: every mode within 3 % (measured: +0.37,
# +0.87, -0.06, -1.16, -1.18, +2.87 %). Mode 5 (lateral-torsional: a twist about the shear centre
# with its antinodes in the centre region) was -5.05 % until the thickness warping Cw_t of the
# constant region was taken (src/model/torsion_beam.c, thickness_warping_holds; issue 15).
compare:
  reference: ../tests/reference/torsion_beam_modes.csv
  summary: ../tests/reference/torsion_beam_modes.json
  x: mode
  tolerances: {frequency: 3%, frequency_1_Hz: 3%, frequency_2_Hz: 3%, frequency_3_Hz: 3%, frequency_4_Hz: 3%,
               frequency_5_Hz: 3%, frequency_6_Hz: 3%}
