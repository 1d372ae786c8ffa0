# Base of sweeps/poses_and_links.yaml: a Panda holding its end effector while an obstacle comes
# at one of its links. The sweep replaces the pose, the link approached, the obstacle's mesh,
# its direction and its speed; what is set here is what every variant shares.
name: poses_and_links_base
description: base of the poses-and-links sweep (pose, link, mesh, direction and speed set by it)
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.5, -0.4, -0.3, -2.1, 0.2, 1.8, 0.6]
simulation:
  dt: 0.001
  duration: 9.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: obstacle
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [0.6, 0.0, 0.6]}
