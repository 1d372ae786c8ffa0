# The paper's Fig. 3, type 1 (Kim, Yun & Shin 2021): the Panda holds its flange
# in 6-D while a step of 18 cm along y pulls a point on link 4 through the null space into a
# configuration where the point's own Jacobian J_S loses rank, so that its manipulability w and
# its null-space quality Q drop together.
#
# Pose: q0 was found by following the self-motion of the held flange pose: along it the
# shoulder closes (q2 from -0.70 towards 0, joints 1 and 3 coming into line) and J_S of this
# point, which only joints 1-4 move, flattens: w falls from 3.1e-3 to 0.4e-3 m^3 (-87 %) and Q
# from 0.39 to 0.09 m (-77 %). The step's 18 cm is the point's travel along y on that path.
# Gains: K_p = 300 N/m, K_v = 40 N s/m, softer than Fig. 4's: an 18 cm error would ask 360 N of
# Fig. 4's K_p; this keeps the force below 55 N and the end-effector drift below 1.5 mm.
# Logged: task_quality (Q), task_manipulability (w), and the basis-alignment dot products
# basis_dot1..3 = |z_1 . v_j| between the projector's null-space basis vector and J_S's right
# singular vectors (Fig. 3b).
name: fig3_type1
description: step along y pulling a point on link 4 into a type-1 singularity (Q and w drop)
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [2.101, -0.699, 1.409, -2.371, -0.670, 1.118, -0.093]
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
  point: [0, -0.05, 0]
  axis: y
  kind: step
  amplitude: 0.18
  start_time: 0.5
  kp: 300
  kv: 40
