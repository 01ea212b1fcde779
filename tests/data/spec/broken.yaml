model:
  beams: [1, 2
