# The reference CTBA of ctbarig: our own compact-car twist-beam axle (the paper's geometry is
# not published). This file is the axle's data (a `model:` map); the rigs include it:
#   rigs/ctba_opposite_wheel_travel.yaml, rigs/ctba_parallel_wheel_travel.yaml.
# ISO 8855 axes: x forward, y left, z up; the origin on the ground below the axle's centre
# line at the wheel-centre height (wheel centres at z = 0). Left-side hardpoints; the right
# side is their mirror image in y. Units: mm, N, N/mm, N mm/deg, N s/mm, kg, kg mm^2, MPa.
# Where the values come from: README.md, "The reference CTBA".
materials:
  - name: steel
    E: 210000           # MPa
    nu: 0.3
    density: 7.85e-6    # kg/mm^3
profiles: !include models/torsion_beam_profiles.yaml
ctba:
  name: axle
  hardpoints:                             # mm, left side (y > 0)
    wheel_centre:       [0, 750, 0]       # track 1500 mm
    trailing_arm_mount: [450, 650, 40]    # the pivot bush, 450 mm ahead of the wheel centre
    torsion_beam_mount: [150, 550, 0]     # where the beam's axis meets the arm (the weld)
    spring_lower:       [-80, 580, -40]   # spring seat on the arm, behind the wheel centre
    spring_upper:       [-80, 580, 230]   # on the body: 270 mm installed length
    damper_lower:       [-120, 660, -80]
    damper_upper:       [-90, 640, 330]
  parts:
    trailing_arm: {mass: 5.0, inertia: [2.0e4, 1.0e5, 1.0e5]}   # kg, kg mm^2 at the CoM (mid pivot-wheel centre)
    knuckle:      {mass: 8.0, inertia: [4.0e4, 6.0e4, 4.0e4]}   # spindle, hub and drum, at the wheel centre
    spring_seat:  {mass: 0.8, inertia: [1.0e3, 1.0e3, 2.0e3]}
    wheel:        {mass: 18.0, inertia: [8.0e5, 1.4e6, 8.0e5]}   # 15" wheel and tyre, on its bearing (a revolute joint)
  torsion_beam:                           # from the left to the right torsion_beam_mount
    z_axis: [0, 0, 1]
    material: steel
    damping: 1.0e-4     # s, stiffness-proportional
    warping: restrained # welded to the arms
    regions:            # the paper's 5 + 1 + 5 elements, the reference torsion beam's regions
      - {type: transition, length: 250, elements: 5, stations: [end, centre]}
      - {type: constant, length: 600, elements: 1, stations: [centre]}
      - {type: transition, length: 250, elements: 5, stations: [centre, end]}
  pivot_bush:
    x_axis: [0, 1, 0]   # the bush's axle, lateral
    z_axis: [0, 0, 1]
    stiffness: [600, 2500, 2500]                   # N/mm: axial, radial, radial
    rotational_stiffness: [10000, 200000, 200000]  # N mm/deg: torsional, conical, conical
    damping: [1.0, 1.0, 1.0]                       # N s/mm
    rotational_damping: [20, 200, 200]             # N mm s/deg
  spring:
    stiffness: 25       # N/mm
    preload: 3000       # N at the design length
  damper:
    force_velocity:     # mm/s -> N, positive = extension (rebound)
      - [-1000, -1000]
      - [-300, -500]
      - [-100, -250]
      - [0, 0]
      - [100, 500]
      - [300, 1000]
      - [1000, 2000]
  bump_stop:            # on the damper's line
    clearance: 60       # mm of jounce before contact
    force_displacement: [[0, 0], [10, 300], [20, 1000], [30, 3000]]   # mm -> N
