# expect: expected a gravity of at most
simulation:
  gravity: [0, 0, -1.0e6]
