# Scripted approach on the KUKA LBR iiwa 14 R820 (assets/iiwa14, issue 15): a sphere comes at the
# elbow (iiwa_link_4's origin, where joint 4 sits) from the robot's right (-y) at 5 cm/s.
#
# Why this pose: the shoulder bent forward (q2 = 0.6), the elbow bent (q4 = -1.5) and the wrist
# (q6 = 1.0), all turned by 0.9 rad about joint 1 as in the paper's Fig. 5. The iiwa's shoulder
# and wrist are spherical, so the elbow's one controllable direction is normal to the arm's
# plane; turned, it makes about 52 deg with the approach, as the Panda's in Fig. 5.
# Without avoidance the sphere hits the elbow.
name: iiwa14_elbow_sphere
description: "iiwa 14: sphere at the elbow from the right, arm turned by 0.9 rad, 5 cm/s"
robot:
  urdf: ../../assets/iiwa14/iiwa14.urdf
  ee: iiwa_link_ee
  q0: [0.9, 0.6, 0.0, -1.5, 0.0, 1.0, 0.0]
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
    # the elbow is at (0.1474, 0.1858, 0.7066) at q0; the sphere starts 45 cm to its right and
    # stops where it would overlap the elbow's capsule (r 0.09) by 3 cm if the arm did not move
    pose: {position: [0.1474, -0.2642, 0.7066]}
    motion: {type: linear, velocity: [0, 0.05, 0], start: 0.5, stop: 7.3}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.04
    ee_drift_below: 0.0005
    max_saturated_steps: 0
  - modes: [projected]  # more clearance with less force
    min_clearance_above: 0.065
    peak_force_below: 4.5
  - modes: [none]  # without avoidance the sphere hits the arm
    contact: true
