# expect: link 'panda_link1' has no mass: runs need the link masses (<inertial>)
# A description without any <inertial> (issue 15): kinematics work, a run cannot.
robot:
  urdf: ../../panda_hand/panda_hand_no_inertials.urdf
  ee: panda_link8
