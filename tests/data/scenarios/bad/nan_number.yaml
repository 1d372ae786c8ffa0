# expect: simulation.duration: expected a finite number, got '.nan'
simulation:
  duration: .nan
