# expect: robot.locked.side_joint
robot:
  urdf: ../../urdf/branching_panda.urdf
  ee: panda_link8
  locked: {side_joint: open}
