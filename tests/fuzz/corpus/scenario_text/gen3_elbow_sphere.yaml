# Scripted approach on the Kinova Gen3 7-DoF (assets/gen3, issue 15): a sphere comes at the elbow
# (forearm_link's origin, where joint 4 sits) from the robot's right (-y) at 5 cm/s.
#
# Why this pose: the shoulder bent (q2 = 0.4), joint 3 half a turn so that the elbow (q4 = -2.0)
# bends forward, the wrist bent (q6 = -1.0), all turned by 0.9 rad about joint 1 (whose axis
# points down: the arm turns towards -y). Without avoidance the sphere hits the elbow.
name: gen3_elbow_sphere
description: "Gen3: sphere at the elbow from the right, arm turned by 0.9 rad, 5 cm/s"
robot:
  urdf: ../../assets/gen3/gen3.urdf
  ee: end_effector_link
  q0: [0.9, 0.4, 3.141592653589793, -2.0, 0.0, -1.0, 1.5707963267948966]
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
    # the elbow is at (0.0976, -0.1317, 0.6724) at q0; the sphere starts 31 cm to its right and
    # stops where it would overlap the elbow's capsule (r 0.05) by 3 cm if the arm did not move
    pose: {position: [0.0976, -0.4417, 0.6724]}
    motion: {type: linear, velocity: [0, 0.05, 0], start: 0.5, stop: 5.3}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.04
    ee_drift_below: 0.0005
    max_saturated_steps: 0
  - modes: [projected]  # more clearance with less force
    min_clearance_above: 0.055
    peak_force_below: 7.5
  - modes: [none]  # without avoidance the sphere hits the arm
    contact: true
