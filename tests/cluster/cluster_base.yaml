# Base of tests/cluster/cluster_sweep.yaml: the arm of scenarios/sweeps/approach_base.yaml (the
# ready pose with joint 3 at 1.0 rad), run for 1 s only, so that the cluster test stays short.
name: cluster_base
description: "base of tests/cluster/cluster_sweep.yaml: the approach_base arm, 1 s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 1.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [-0.1919, 0.0694, 0.8980]}
