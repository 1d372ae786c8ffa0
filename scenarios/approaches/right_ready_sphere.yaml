# Scripted approach: a sphere comes at link 4 (the elbow) from the robot's right (-y) at 5 cm/s,
# with the Panda at its ready pose q = (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4).
#
# Why this pose: at the ready pose link 4's only controllable direction is +-y (DESIGN.md 8),
# parallel to this approach, so re-directing the force changes little: the projected and
# unprojected runs nearly coincide (within a millimetre of clearance and a few per cent of force)
# and both keep the arm clear. It is the control case for the approaches where the modes differ.
# Without avoidance the sphere hits link 4 (the `none` check).
name: right_ready_sphere
description: "sphere from the right at the ready pose, 5 cm/s: the modes coincide"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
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
    # link 4's capsule (axis along y at this pose) ends 12 cm right of its origin; the sphere
    # starts 20 cm from that end and stops 3 cm inside it if the arm does not move
    pose: {position: [-0.1651, -0.3700, 0.6148]}
    motion: {type: linear, velocity: [0.0000, 0.0500, 0.0000], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.06
    ee_drift_below: 0.0001
    max_saturated_steps: 0
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
