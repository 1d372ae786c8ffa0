# expect: nested deeper than 32 levels
robot: &robot
  q0: *robot
