# expect: exceeds its velocity limit
robot:
  v0: [0, 0, 0, 9, 0, 0, 0]
