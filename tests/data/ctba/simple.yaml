# A simplified CTBA for a hand calculation of its roll stiffness (tests/test_ctba.c): the
# pivot, the beam's end, the wheel centre and the spring of each arm in one vertical plane
# (y = +-550 mm), pivot bushes stiff in translation and free in rotation (spherical joints),
# vertical springs without preload, no gravity, and a uniform closed round tube as the
# torsion beam (no warping, shear centre on the axis). Opposite travel turns the arms about
# their pivots by +-alpha = z / x_p and twists the beam by 2 alpha; the beam's ends move as a
# rigid rotation about x (free bending slopes at the spherical pivots), so only the beam's
# torsion and the springs store energy:
#   K_roll = G J T^2 / (L_b x_p^2) + k_s d_s^2 T^2 / (2 x_p^2),
#   T = L_b = 1100 mm, x_p = 450 mm (pivot to wheel centre), d_s = 530 mm (pivot to spring).
rig: ctba_simple
description: Simplified CTBA for the hand calculation of its roll stiffness.
model:
  materials:
    - {name: steel, E: 210000, nu: 0.3, density: 7.85e-6}
  profiles:
    - {name: tube, shape: circle_tube, diameter: 57, thickness: 3, segments: 48}
  ctba:
    name: axle
    hardpoints:
      wheel_centre:       [0, 550, 0]
      trailing_arm_mount: [450, 550, 0]
      torsion_beam_mount: [150, 550, 0]
      spring_lower:       [-80, 550, -40]
      spring_upper:       [-80, 550, 230]
      damper_lower:       [-120, 660, -80]
      damper_upper:       [-90, 640, 330]
    parts:
      trailing_arm: {mass: 5.0, inertia: [2.0e4, 1.0e5, 1.0e5]}
      knuckle:      {mass: 8.0, inertia: [4.0e4, 6.0e4, 4.0e4]}
      spring_seat:  {mass: 0.8, inertia: [1.0e3, 1.0e3, 2.0e3]}
    torsion_beam:
      z_axis: [0, 0, 1]
      material: steel
      damping: 1.0e-4
      regions:
        - {type: constant, length: 1100, elements: 4, stations: [tube]}
    pivot_bush:
      stiffness: [1.0e6, 1.0e6, 1.0e6]   # N/mm: rigid in translation
      rotational_stiffness: [0, 0, 0]   # free in rotation
      damping: [1.0, 1.0, 1.0]
      rotational_damping: [100, 100, 100]
    spring: {stiffness: 25, free_length: 270}   # N/mm; no preload
    damper:
      force_velocity: [[-1000, -1000], [0, 0], [1000, 1000]]
    bump_stop: {clearance: 300, force_displacement: [[0, 0], [10, 300]]}
test:
  type: wheel_travel
  travel: opposite
  amplitude: 10
  input: sine
  points: 9
  period: 0.2
  step: 0.002
  settle: {velocity: 0.01, angular_velocity: 0.01, steps: 5, max_time: 3.0}
