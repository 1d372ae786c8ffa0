# Scripted approach: two obstacles at once from the right (-y) at 5 cm/s: a sphere at link 4 (the
# elbow) and, half a second later, a box at link 3 (the upper arm below it), which also comes
# near link 2 (the shoulder).
#
# Why this pose: the paper's Fig. 5 pose (turned by 0.9 rad about joint 1). Both obstacles push the
# arm the same way, so the one null-space motion can serve both; every link-obstacle pair within
# rho_0 (up to six at once here) gets its own null-projected term and the run must keep them all
# clear. Without avoidance the sphere hits link 4.
name: two_obstacles
description: "sphere at link 4 and box at link 3 from the right, 5 cm/s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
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
    pose: {position: [-0.1026, -0.4393, 0.6148]}
    motion: {type: linear, velocity: [0.0000, 0.0500, 0.0000], start: 0.5, stop: 5.1}
  - name: box
    mesh: ../../assets/obstacles/box.obj
    pose: {position: [-0.0752, -0.4047, 0.4539]}
    motion: {type: linear, velocity: [0.0000, 0.0500, 0.0000], start: 1.0, stop: 5.6}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.03
    ee_drift_below: 0.0003
    max_saturated_steps: 0
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
