# The paper's Fig. 3, type 2 (Kim, Yun & Shin 2021): the Panda holds its flange
# in 6-D while a step of 8.5 cm along y pulls a point on link 4 through the null space into a
# configuration where the joint motion the primary task allows no longer moves the point: Q
# drops while the point's own manipulability w stays.
#
# Pose: q0 lies on the self-motion of the flange pose of q = (0, -0.15, 0, -2.2, 0, 1.9, 0.785),
# 1.18 rad of joint 1 away from it. Following the step the elbow swings back towards that
# symmetric configuration, where the upper arm is nearly vertical (q2 = -0.15) and joints 1 and
# 3 are nearly in line: there the null-space motion is mostly joints 1 and 3 turning against
# each other, which barely moves link 4, so Q falls from 0.25 to 0.035 m (-86 %), while J_S
# keeps its rank and w stays near 1.2e-3 m^3 (-7 % at most). The 8.5 cm are the point's travel
# along y to that configuration.
# Gains: K_p = 300 N/m, K_v = 40 N s/m, as in fig3_type1.yaml.
# Logged: Q, w and the basis-alignment dot products basis_dot1..3 (Fig. 3d).
name: fig3_type2
description: step along y pulling a point on link 4 into a type-2 singularity (Q drops, w stays)
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [1.176, -0.344, -1.086, -2.190, -0.295, 1.857, 1.031]
simulation:
  dt: 0.001
  duration: 5.0
  log_rate: 100
controller:
  projector: dynamic
avoidance:
  modes: [unprojected, projected]
secondary_task:
  link: panda_link4
  point: [0, 0.05, 0]
  axis: y
  kind: step
  amplitude: 0.085
  start_time: 0.5
  kp: 300
  kv: 40
