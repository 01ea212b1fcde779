# Table 1 of Hyun et al. (2020): a steel cantilever with a 1200 N tip load.
# This file is the Timoshenko L = 1000 mm case; README.md lists the --set overrides for the
# other five (L = 500 / 1500 mm, Euler-Bernoulli).
# Units: mm, N, N mm, kg, s, MPa.
rig: cantilever_table1
description: Solid 6 x 110 mm steel bar bent about its strong axis, clamped at x = 0, 1200 N down at the tip.

model:
  materials:
    - name: steel
      E: 210000           # MPa
      nu: 0.3
      density: 7.85e-6    # kg/mm^3
  sections:
    - name: bar_6x110
      shape: rectangle
      width: 6            # mm, along the section's local y
      height: 110         # mm, along local z: bending about y is the strong axis
      shear_factor: 0.8333333333333334   # kappa = 5/6, as in the paper
  beams:
    - name: beam
      from: [0, 0, 0]     # mm
      to: [1000, 0, 0]    # mm
      z_axis: [0, 0, 1]   # the section's local z in the world
      section: bar_6x110
      material: steel
      elements: 1
      theory: timoshenko  # or euler_bernoulli
      damping: 1.0e-4     # s, stiffness-proportional (c = damping * k)
  supports:
    - type: clamp
      node: beam.start

test:
  type: static_load
  step: 0.001             # s
  ramp: 0.05              # s, smoothstep from 0 to the full load
  max_time: 2.0           # s
  settle:
    velocity: 1.0e-4      # mm/s, every node slower than this
    angular_velocity: 1.0e-4  # deg/s, and turning slower than this
    force: 1.0e-6         # |loads + reactions| / |loads|
    steps: 10             # for this many steps in a row
  loads:
    - node: beam.end
      force: [0, 0, -1200]   # N

# Checked against the closed form at every run (tests/reference/README.md): along the load ramp
# within 3 % of the peak (the ramp's dynamics lag the static line by up to 2 % with 1 element),
# the final tip displacement within 0.01 %.
compare:
  reference: ../tests/reference/cantilever_table1.csv
  summary: ../tests/reference/cantilever_table1.json
  x: load_factor
  tolerances: {tip_displacement: 3%, tip_displacement_mm: 0.01%}
