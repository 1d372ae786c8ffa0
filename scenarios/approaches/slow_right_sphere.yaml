# Scripted approach: a sphere comes at link 4 from the right (-y) slowly, at 2 cm/s.
#
# Why this pose: the paper's Fig. 5 set-up (the ready pose turned by 0.9 rad about joint 1; the
# controllable direction is about 52 deg off the approach). Slowly, the field has time to push the
# elbow along as the sphere creeps in: the clearance stays large and the forces small; the
# sphere starts already inside rho_0 (12 cm from the capsule, where the field is 0.2 N) so that
# the run stays short. Without avoidance it hits link 4.
name: slow_right_sphere
description: "sphere from the right at 2 cm/s, arm turned by 0.9 rad"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 8.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [-0.1026, -0.3593, 0.6148]}
    motion: {type: linear, velocity: [0.0000, 0.0200, 0.0000], start: 0.5, stop: 8.0}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.055
    ee_drift_below: 0.0001
    max_saturated_steps: 0
  - modes: [projected]
    min_clearance_above: 0.075
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
