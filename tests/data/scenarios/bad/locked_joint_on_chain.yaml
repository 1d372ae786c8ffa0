# expect: locked joint 'panda_joint4': it is on the chain to 'panda_link8'
# Only joints off the chain to robot.ee can be locked (issue 15). Before, this file's side
# branch made "not a serial chain"; now the branch is locked and the model is the chain.
robot:
  urdf: ../../urdf/branching_panda.urdf
  ee: panda_link8
  locked: {side_joint: 0.1, panda_joint4: -1.0}
