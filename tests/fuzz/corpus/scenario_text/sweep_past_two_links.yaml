# Scripted approach: a sphere sweeps down along the upper arm at 5 cm/s, 11 cm to its side,
# passing link 4 (the elbow) first and then link 3 (the upper arm), which take turns as the
# link nearest to it.
#
# Why this pose: joint 3 at 1.0 rad swings the forearm to +y, leaving the -y side of the upper arm
# free for the sphere's path; the path runs parallel to the upper arm's axis (-0.71, 0, 0.71)
# from 25 cm above the elbow to the middle of link 3, where it stops. Without avoidance it grazes
# link 3.
name: sweep_past_two_links
description: "sphere sweeping down the upper arm past links 4 and 3, 5 cm/s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 9.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    # 11 cm to the -y side of the upper arm's axis, moving along it towards the shoulder
    pose: {position: [-0.3687, -0.0406, 0.7647]}
    motion: {type: linear, velocity: [0.0303, -0.0093, -0.0387], start: 0.5, stop: 7.984}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.025
    max_saturated_steps: 0
  - modes: [unprojected]
    ee_drift_below: 0.0015
  - modes: [projected]  # two links' re-directed forces jolt the end effector more
    ee_drift_below: 0.005
  - modes: [none]  # without avoidance the sphere grazes link 3
    contact: true
