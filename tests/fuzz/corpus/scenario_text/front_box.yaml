# Scripted approach: a 10 cm box comes at link 4 from the front (+x, moving towards -x) at 5 cm/s.
#
# Why this pose: the ready pose with joint 3 at 1.0 rad swings the elbow out of the robot's xz
# plane, so link 4's controllable direction (0.60, -0.54, 0.60) has a component along x that a
# frontal push can use (at the ready pose it would be +-y only, perpendicular to this approach,
# and neither mode could avoid). The box is a flat-faced convex obstacle; it starts within rho_0
# of the forearm (link 5) and passes close to it, so two links feel the field. Without avoidance
# the box hits link 4.
name: front_box
description: "box from the front, elbow swung out (q3 = 1.0), 5 cm/s"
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
  - name: box
    mesh: ../../assets/obstacles/box.obj
    pose: {position: [0.1181, 0.0694, 0.5880]}
    motion: {type: linear, velocity: [-0.0500, 0.0000, 0.0000], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.06
    ee_drift_below: 0.0002
    max_saturated_steps: 0
  - modes: [none]  # without avoidance the box hits link 4
    contact: true
