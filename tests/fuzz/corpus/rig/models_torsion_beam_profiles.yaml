# The two profiles of the reference torsion beam (rigs/models/torsion_beam.yaml and
# rigs/ctba_reference.yaml include this list). Units: mm, deg.
- name: centre        # 190 mm developed length: soft in torsion, the middle of the beam
  shape: channel
  web: 30             # mm, midline
  flange: 80
  flare: 25           # deg, legs leaning outwards
  thickness: 6
  rotate: 180         # opening downwards
  offset: [0, 35]     # mm: the web 35 mm above the beam axis
- name: end           # 260 mm developed length, where the beam is welded to the arms
  shape: channel
  web: 100
  flange: 80
  flare: 8
  thickness: 6
  rotate: 180
  offset: [0, 35]
