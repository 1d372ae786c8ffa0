# A sphere at 17.3 cm/s that reaches link 7 and pushes it for six seconds, driving joint 1
# into the margin of its lower position limit: variant 196 of scenarios/sweeps/poses_and_links.yaml.
# Near there the null space barely moves joint 1, and its least-squares brake asked joints 2, 5
# and 6 for 50-70 rad/s²; joint 2 ran past its velocity limit. Scaled back to what keeps the
# other joints' speed bounds, the brake keeps every limit.
name: wrist_crush
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [-0.3, 0.1, -0.9, -1.8, 0.9, 2.0, -0.5]
simulation:
  dt: 0.001
  duration: 9.0
  log_rate: 100
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: obstacle
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [0.247521738, -0.744129928, 0.773007125]}
    motion: {type: linear, velocity: [-0.041707299, 0.165592572, -0.027502616], start: 0.5, stop: 3.217317228}
