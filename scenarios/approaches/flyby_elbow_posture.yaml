# Scripted approach: a sphere flies up past link 4 (the elbow) at 20 cm/s and goes away, with the
# null-space posture task on (controller.posture, the paper's eq. 5): the arm avoids, then comes
# back to q0.
#
# Why this path: at the paper's Fig. 5 pose (the ready pose turned by 0.9 rad about joint 1)
# link 4's controllable direction is horizontal, (0.78, -0.62, 0); the sphere rises vertically
# 16 cm from the elbow along that direction, so at its closest it pushes the elbow along the
# direction the null space can move it (62 deg off at the start, when it passes link 2).
# It starts 12 cm from link 2 (inside rho_0, where the field is 0.3 N) and leaves every link's
# rho_0 near t = 4.3 s. Without a posture task the arm ends about 29 deg from q0 (joint 1); with
# it, every joint is back within 1 deg a fraction of a second after the sphere has gone
# (tests/app/posture_run_test.cpp shows both). Without avoidance it touches link 4.
name: flyby_elbow_posture
description: "sphere flying up past the elbow at 20 cm/s, posture task on (eq. 5)"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 6.5
  log_rate: 100
controller:
  posture: {form: paper, kp: 20, kv: 6}  # target: q0
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    # 16 cm from link 4's origin (-0.1026, -0.1292, 0.6148) along its controllable direction,
    # 40 cm below it; rises 80 cm
    pose: {position: [0.0227, -0.2287, 0.2148]}
    motion: {type: linear, velocity: [0, 0, 0.2], start: 0.5, stop: 4.5}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.025
    ee_drift_below: 0.001
    max_saturated_steps: 0
    posture_error_below: 0.017453292519943295  # 1 deg: back at q0
    recovery_time_below: 2.0  # s after the last link left rho_0
  - modes: [none]  # without avoidance the sphere touches link 4
    contact: true
