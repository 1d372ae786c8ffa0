# Scripted approach: a sphere comes at link 4 diagonally, from behind, right and above at once
# (along (1, 1, -1)/sqrt 3) at 5 cm/s.
#
# Why this pose: joint 3 at -0.8 rad (controllable direction (0.51, 0.70, 0.51)); the diagonal meets
# it at about 65 deg, and on its way the sphere also comes near the forearm (link 5), so two links
# share the field. Without avoidance the sphere hits link 4.
name: diagonal_sphere
description: "sphere diagonally from behind-right-above, 5 cm/s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, -0.8, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 6.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [-0.3618, -0.2382, 0.7760]}
    motion: {type: linear, velocity: [0.0289, 0.0289, -0.0289], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.04
    ee_drift_below: 0.0005
    max_saturated_steps: 0
  - modes: [projected]
    min_clearance_above: 0.055
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
