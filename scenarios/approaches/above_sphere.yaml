# Scripted approach: a sphere comes down onto link 4 from above (+z, moving towards -z) at 5 cm/s.
#
# Why this pose: with joint 3 at 1.0 rad link 4's controllable direction (0.60, -0.54, 0.60) has a
# vertical component, so the elbow can dip or rise in the null space; at the ready pose it could
# only move along y and a push from above would be useless. Without avoidance the sphere hits
# link 4.
name: above_sphere
description: "sphere from above, elbow swung out (q3 = 1.0), 5 cm/s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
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
    pose: {position: [-0.1919, 0.0694, 0.8980]}
    motion: {type: linear, velocity: [0.0000, 0.0000, -0.0500], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.05
    ee_drift_below: 0.0003
    max_saturated_steps: 0
  - modes: [projected]
    min_clearance_above: 0.07
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
