# A compact-car twist-beam axle made for ctbarig (not a particular car's): track 1460 mm,
# 440 mm trailing arms, static toe-in and negative camber, 185/60 R15 tyres, a V-section beam
# of 5 mm sheet, and bush, spring, damper and bump stop data from Adams/Car property files in
# assets/properties/. The rigs include it: rigs/compact_*.yaml. README, "Your own axle".
# ISO 8855: x forward, y left, z up; origin below the axle's centre line at wheel-centre
# height. Units: mm, N, N/mm, deg, kg, kg mm^2, MPa.
materials:
  - name: steel
    E: 210000
    nu: 0.3
    density: 7.85e-6
profiles:
  - name: centre        # an open V, 5 mm sheet: soft in torsion in the middle of the beam
    shape: v
    leg: 85
    angle: 70           # deg, included
    thickness: 5
    rotate: 180         # opening downwards
    offset: [0, 30]
  - name: end           # wider where it is welded to the arms
    shape: v
    leg: 105
    angle: 100
    thickness: 5
    rotate: 180
    offset: [0, 30]
ctba:
  name: axle
  hardpoints:                             # mm, left side
    wheel_centre:       [0, 730, 0]       # track 1460 mm
    trailing_arm_mount: [430, 640, 35]    # 441 mm from the wheel centre
    torsion_beam_mount: [170, 560, -15]
    spring_lower:       [-60, 570, -35]
    spring_upper:       [-60, 570, 215]   # 250 mm installed
    damper_lower:       [-100, 650, -70]
    damper_upper:       [-70, 630, 320]
  alignment:
    toe: 0.15           # deg, toe-in
    camber: -1.2        # deg, top inward
  tyre:                 # 185/60 R15
    radius: 302         # mm, unloaded
    vertical_stiffness: 210
    lateral_stiffness: 140
  parts:
    trailing_arm: {mass: 4.0, inertia: [1.6e4, 8.0e4, 8.0e4]}
    knuckle:      {mass: 7.0, inertia: [3.5e4, 5.0e4, 3.5e4]}
    spring_seat:  {mass: 0.6, inertia: [8.0e2, 8.0e2, 1.6e3]}
    wheel:        {mass: 15.5, inertia: [7.0e5, 1.2e6, 7.0e5]}
  torsion_beam:
    z_axis: [0, 0, 1]
    material: steel
    damping: 1.0e-4
    warping: restrained
    regions:            # 1120 mm between the mounts
      - {type: transition, length: 220, elements: 5, stations: [end, centre]}
      - {type: constant, length: 680, elements: 2, stations: [centre]}
      - {type: transition, length: 220, elements: 5, stations: [centre, end]}
  pivot_bush:
    x_axis: [0, 1, 0]
    z_axis: [0, 0, 1]
    property_file: ../../assets/properties/compact_pivot.bus
  spring:
    property_file: ../../assets/properties/compact_spring.spr
  damper:
    property_file: ../../assets/properties/compact_damper.dpr
  bump_stop:
    clearance: 55
    property_file: ../../assets/properties/compact_bumpstop.bum
