# The paper's avoidance experiment (Kim, Yun & Shin 2021, §3.3, Fig. 5): the Panda holds its
# end effector still in 6-D while a sphere approaches link 4 from the robot's right (−y) at
# 5 cm/s; Khatib's field (eq. 16) pushes link 4 away through the null space, either as it is
# (unprojected) or re-directed onto the controllable direction (projected, eq. 14).
#
# Pose: the ready pose turned by 0.9 rad about joint 1. At the ready pose itself link 4's only
# controllable direction is ±y, parallel to an approach from −y, and the two modes would give
# identical runs (DESIGN.md §8); turned, the direction makes about 52° with the approach, so
# the unprojected force loses cos(52°) of its effect to the projector while the projected one
# keeps all of it.
#
# Field: ρ_0 = 0.15 m starts avoidance 15 cm from the link's capsule, two and a half link
# radii, early enough that at 5 cm/s the arm has 3 s to respond; μ = 0.002 N·m² gives 0.9 N
# at 10 cm, 10.7 N at 5 cm and 59 N at 3 cm: gentle far away, stiff close in.
name: fig5_approach_link4
description: sphere approaching link 4 from the robot's right at 5 cm/s, end effector held
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 8.0
  log_rate: 100
controller:
  projector: dynamic
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
  rho_min: 0.005
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    # link 4's origin is at (-0.1026, -0.1292, 0.6148) at q0; the sphere starts 31 cm to its
    # right, 20 cm from the capsule's surface, and stops where it would overlap the capsule by
    # 3 cm if the arm did not move.
    pose: {position: [-0.1026, -0.4392, 0.6148]}
    motion: {type: linear, velocity: [0, 0.05, 0], start: 0.5, stop: 5.1}
