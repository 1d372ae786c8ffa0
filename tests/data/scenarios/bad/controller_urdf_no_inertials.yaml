# expect: panda_hand_no_inertials.urdf: link 'panda_link1' has no mass: runs need the link masses (<inertial>)
# The controller's own model (controller.urdf, issue 14) needs the link masses as the plant
# does (issue 15): without them its joint-space inertia is singular.
robot:
  urdf: ../../panda_hand/panda_hand_mimic.urdf
  ee: panda_link8
controller:
  urdf: ../../panda_hand/panda_hand_no_inertials.urdf
