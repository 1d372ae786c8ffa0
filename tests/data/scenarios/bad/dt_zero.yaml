# expect: simulation.dt: expected a step in (0, 0.01] s, got 0
simulation:
  dt: 0
