# Scripted approach: a sphere comes at link 4 from the right (-y) fast, at 20 cm/s.
#
# Why this pose: as in the paper's Fig. 5 (ready pose turned by 0.9 rad about joint 1). At 20 cm/s
# the sphere crosses rho_0 in under a second, so the field must act hard and late: the
# unprojected force, much of it lost to the projector, grows very large before the elbow gets
# away, the projected one stays moderate and keeps more clearance. Without avoidance it hits
# link 4.
name: fast_right_sphere
description: "sphere from the right at 20 cm/s, arm turned by 0.9 rad"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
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
    pose: {position: [-0.1026, -0.4893, 0.6148]}
    motion: {type: linear, velocity: [0.0000, 0.2000, 0.0000], start: 0.5, stop: 1.9}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.015
    ee_drift_below: 0.007
    max_saturated_steps: 0
  - modes: [projected]  # unprojected peaks near 190 N
    min_clearance_above: 0.03
    ee_drift_below: 0.003
    peak_force_below: 40.0
  - modes: [none]  # without avoidance the sphere hits link 4
    contact: true
