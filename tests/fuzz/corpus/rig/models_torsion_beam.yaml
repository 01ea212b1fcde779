# The reference torsion beam of ctbarig: our own compact-car twist beam (the paper's geometry
# is not published). A pressed steel profile, 6 mm sheet, 1100 mm between the trailing arms:
# a narrow, flared U (almost a V) opening downwards in the middle, widening to a broad U at
# the welded ends, over 250 mm transitions. Axis along -y (left end at y = +550 mm), the
# profiles' y along the vehicle's x (forward), z up. Units: mm, MPa, kg.
materials:
  - name: steel
    E: 210000           # MPa
    nu: 0.3
    density: 7.85e-6    # kg/mm^3
profiles: !include torsion_beam_profiles.yaml
torsion_beams:
  - name: tb
    from: [0, 550, 0]   # mm, left end
    to: [0, -550, 0]    # mm, right end
    z_axis: [0, 0, 1]
    material: steel
    damping: 1.0e-4     # s, stiffness-proportional
    warping: restrained # the ends are welded
    regions:            # the paper's 5 + 1 + 5 elements
      - {type: transition, length: 250, elements: 5, stations: [end, centre]}
      - {type: constant, length: 600, elements: 1, stations: [centre]}
      - {type: transition, length: 250, elements: 5, stations: [centre, end]}
supports:
  - {type: clamp, node: tb.start}
