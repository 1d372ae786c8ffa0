# Scripted approach: the L-shaped bracket mesh (non-convex: decomposed into convex parts for
# distances) comes down onto link 4 from above at 5 cm/s.
#
# Why this pose: joint 3 at 1.0 rad, as in above_sphere.yaml (a vertical controllable component).
# The bracket tests a concave mesh: its bounding-box centre lies in the concavity, so the
# distance and witness points must come from its parts, not from its hull. Without avoidance it
# hits link 4.
name: above_bracket
description: "bracket (concave mesh) from above, elbow swung out, 5 cm/s"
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
  - name: bracket
    mesh: ../../assets/obstacles/bracket.obj
    # the bracket's bounding box is 12 x 6 x 12 cm; its lower arm leads the way down
    pose: {position: [-0.1919, 0.0694, 0.9080]}
    motion: {type: linear, velocity: [0.0000, 0.0000, -0.0500], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.06
    ee_drift_below: 0.0002
    max_saturated_steps: 0
  - modes: [none]  # without avoidance the bracket hits link 4
    contact: true
