# Scripted approach: a sphere comes at link 4 from the robot's left (+y) at 5 cm/s.
#
# Why this pose: the ready pose turned by -0.9 rad about joint 1 (the mirror image of the paper's
# Fig. 5 set-up). Link 4's controllable direction is then about 52 deg off the approach, so the
# unprojected force loses much of its effect to the projector while the projected one keeps all of
# it: the projected run keeps more clearance with less force. Without avoidance the sphere hits
# link 4.
name: left_turned_sphere
description: "sphere from the left, arm turned by -0.9 rad, 5 cm/s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [-0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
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
    # starts 31 cm left of link 4's origin, stops where it would overlap the capsule by 3 cm
    pose: {position: [-0.1026, 0.4393, 0.6148]}
    motion: {type: linear, velocity: [0.0000, -0.0500, 0.0000], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.04
    ee_drift_below: 0.0005
    max_saturated_steps: 0
  - modes: [projected]  # more clearance with less force
    min_clearance_above: 0.06
    peak_force_below: 5.0
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
