# Small rig file for tests/test_spec.c: positions below are checked, keep lines as they are.
model:
  materials:
    - name: steel
      E: 210000
      nu: 0.3
  beams:
    - name: torsion
      theory: timoshenko
      elements: 11
      a: [0, -0.7, 0.1]
    - name: arm
      elements: 1
test:
  step: 1.0e-3
  duration: 2
  settle: yes
