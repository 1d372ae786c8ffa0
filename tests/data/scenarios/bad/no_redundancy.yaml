# expect: no redundancy for the 6-D primary task
robot:
  urdf: ../../urdf/bad/no_redundancy.urdf
