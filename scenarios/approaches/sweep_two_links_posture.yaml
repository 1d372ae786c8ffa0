# Scripted approach: a sphere sweeps down along the upper arm past links 4 and 3 at 5 cm/s, then
# goes away to the robot's right at 10 cm/s, with the null-space posture task on
# (controller.posture, the paper's eq. 5): the arm gives way to it on both links and comes back.
#
# Why this path: sweep_past_two_links's pose and path (joint 3 at 1.0 rad; the sphere 11 cm to
# the -y side of the upper arm's axis, moving along it from 25 cm above the elbow to the middle
# of link 3), followed by a 30 cm retreat along -y, so that every link leaves rho_0 near
# t = 9.3 s. Without a posture task the arm ends 38 deg (unprojected) and 44 deg (projected)
# from q0; with it, back within 1 deg.
name: sweep_two_links_posture
description: "sphere sweeping past links 4 and 3, then leaving; posture task on (eq. 5)"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 12.0
  log_rate: 100
controller:
  posture: {form: paper}  # target q0, kp 20 N m/rad, kv 6 N m s/rad
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [-0.3687, -0.0406, 0.7647]}
    motion:
      type: waypoints
      points:
        - {t: 0.5, position: [-0.3687, -0.0406, 0.7647]}
        - {t: 7.984, position: [-0.1419, -0.1102, 0.4751]}  # the middle of link 3
        - {t: 10.984, position: [-0.1419, -0.4102, 0.4751]}  # 30 cm to the right: gone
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
