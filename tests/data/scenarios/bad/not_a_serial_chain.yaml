# expect: not a serial chain to 'panda_link8': joint 'side_joint' does not move it
robot:
  urdf: ../../urdf/branching_panda.urdf
