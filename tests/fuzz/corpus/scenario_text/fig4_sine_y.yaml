# The paper's Fig. 4 (sine response along y, Kim, Yun & Shin 2021): the Panda holds its flange
# in 6-D while a point on link 4 follows a sine of amplitude 1 cm and period 2 s along y through
# the null space, either with the plain force F = K_p (x_d - x) - K_v xdot (unprojected) or with
# that force re-directed onto the point's controllable direction with the same magnitude
# (projected, eq. 14). Compared by the RMS error along y after the first period (from 2.5 s to
# the end).
#
# Pose: the ready pose's flange pose (to 0.3 mm and 0.05 deg; q0 is rounded to 1 mrad), with the
# elbow swung about the shoulder-wrist line by following the self-motion from the ready pose
# (joint 1 at 1.36 rad). There the point's only controllable direction is V = (0.765, -0.350,
# -0.541): 57 deg from z and 70 deg from y, so the plain force loses most of its effect to the
# projector (cos 57 deg = 0.54 of it along z, cos 70 deg = 0.35 along y) while the re-directed
# one keeps all of it. At the ready pose itself V is +-y and a y target would give identical
# runs.
#
# Point: 5 cm off link 4's origin along its y axis (on the capsule's surface), so that J_S has
# full rank and w is non-zero (the origin itself always moves on a sphere about the shoulder).
# Gains: K_p = 2000 N/m, K_v = 110 N s/m, the same in every Fig. 4 file and both modes: stiff
# enough that the plain force tracks a 2 s sine at all (with K_p = 1000 N/m its RMS error is
# larger than the sine's own RMS), damped enough that the re-directed force does not overshoot a
# step by more than the 2 % band. scenarios/paper/README.md gives the numbers beside the
# paper's.
name: fig4_sine_y
description: point on link 4 tracking a sine of amplitude 1 cm and period 2 s along y through the null space
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [1.364, -1.249, -0.646, -2.282, -0.661, 1.194, 1.636]
simulation:
  dt: 0.001
  duration: 6.0
  log_rate: 100
controller:
  projector: dynamic
avoidance:
  modes: [unprojected, projected]
secondary_task:
  link: panda_link4
  point: [0, 0.05, 0]
  axis: y
  kind: sine
  amplitude: 0.01
  period: 2.0
  start_time: 0.5
  kp: 2000
  kv: 110
