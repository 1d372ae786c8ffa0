# A sphere at 10 cm/s at link 4 from behind and to the right (azimuth 210 deg, level), where its
# force makes a large angle with the elbow's controllable direction: variant 67 of
# scenarios/sweeps/approach_directions.yaml when it started 31 cm out. Under strict priority the
# null space cannot push the elbow aside far enough and the sphere touches it; under safety
# priority avoidance takes precedence and it does not.
name: behind_elbow
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  duration: 5.0
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [-0.46037, -0.0856, 0.5880]}
    motion: {type: linear, velocity: [0.086603, 0.05, 0], start: 0.5, stop: 2.8}
