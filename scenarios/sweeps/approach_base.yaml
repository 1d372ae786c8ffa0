# Base of sweeps/approach_directions.yaml (and its safety and payload variants): the arm of
# scenarios/approaches/above_sphere.yaml (the ready pose with the elbow swung out, q3 = 1.0), run
# for 8 s so that the slowest approach (40 cm at 5 cm/s from 0.5 s) ends inside the run. The
# sweep replaces the obstacle's path.
name: approach_base
description: "base of sweeps/approach_directions.yaml: the above_sphere arm, 8 s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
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
    pose: {position: [-0.1919, 0.0694, 0.8980]}
    motion: {type: linear, velocity: [0.0000, 0.0000, -0.0500], start: 0.5, stop: 5.1}
