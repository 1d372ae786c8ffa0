# expect: kinematic loop
robot:
  urdf: ../../urdf/bad/kinematic_loop.urdf
