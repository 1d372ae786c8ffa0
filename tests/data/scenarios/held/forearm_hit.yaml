# A cylinder at 21 cm/s that drives into the elbow (link 4) from the front right: variant 145 of
# scenarios/sweeps/poses_and_links.yaml. The null space cannot take the elbow out of its way
# and the cylinder hits it at speed; the hit throws joint 3 past its velocity limit unless the
# joint limits override the task for the few ticks the null-space bounds cannot keep them.
name: forearm_hit
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [-0.3, 0.1, -0.9, -1.8, 0.9, 2.0, -0.5]
simulation:
  duration: 4.0
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: cylinder
    mesh: ../../../../assets/obstacles/cylinder.obj
    pose: {position: [0.50363948, -0.459270543, 0.629269091]}
    motion: {type: linear, velocity: [-0.162692, 0.136769, 0.004777], start: 0.5, stop: 2.852}
