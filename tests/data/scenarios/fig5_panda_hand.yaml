# The paper's Fig. 5 scenario (scenarios/paper/fig5_approach_link4.yaml) with the Panda carrying
# its hand: tests/data/panda_hand/panda_hand_mimic.urdf, finger 2 a <mimic> of finger 1, the
# fingers locked 2 cm open (issue 15). Everything else is Fig. 5's.
name: fig5_panda_hand
description: sphere approaching link 4 from the robot's right at 5 cm/s, end effector held
robot:
  urdf: ../panda_hand/panda_hand_mimic.urdf
  locked: {panda_finger_joint1: 0.02}  # fingers 2 cm open; finger 2 mimics finger 1
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 8.0
  log_rate: 100
controller:
  projector: dynamic
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
  rho_min: 0.005
obstacles:
  - name: sphere
    mesh: ../../../assets/obstacles/sphere.obj
    # link 4's origin is at (-0.1026, -0.1292, 0.6148) at q0; the sphere starts 31 cm to its
    # right, 20 cm from the capsule's surface, and stops where it would overlap the capsule by
    # 3 cm if the arm did not move.
    pose: {position: [-0.1026, -0.4392, 0.6148]}
    motion: {type: linear, velocity: [0, 0.05, 0], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it): both modes complete without contact with
# the hand and fingers in Bullet's contact check.
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.04
