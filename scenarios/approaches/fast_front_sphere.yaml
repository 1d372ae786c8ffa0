# Scripted approach: a sphere comes at link 4 from the front (+x) fast, at 20 cm/s.
#
# Why this pose: joint 3 at 1.0 rad, as in front_box.yaml, so a frontal push has a controllable
# component. Fast and frontal, the field acts on the forearm (link 5) first and then on the elbow;
# the end effector drifts more than in the slow approaches (the forces are larger) but stays
# within a few millimetres. Without avoidance it hits link 4.
name: fast_front_sphere
description: "sphere from the front at 20 cm/s, elbow swung out (q3 = 1.0)"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 3.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [0.1681, 0.0694, 0.5880]}
    motion: {type: linear, velocity: [-0.2000, 0.0000, 0.0000], start: 0.5, stop: 1.9}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.03
    ee_drift_below: 0.0025
    max_saturated_steps: 0
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
