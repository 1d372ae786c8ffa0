# A box at 5.4 cm/s that reaches link 7, which the null space cannot move (it carries the end
# effector): variant 7 of scenarios/sweeps/poses_and_links.yaml. The box pushes the wrist for
# seconds; its push drives a self-motion the controller's model does not know of. With the
# external-torque estimate the joint bounds brake against it; without it joint 1 runs past its
# velocity limit.
name: wrist_push
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [1.1, -0.9, 0.7, -1.9, 0.6, 1.3, 0.2]
simulation:
  duration: 5.0
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: box
    mesh: ../../../../assets/obstacles/box.obj
    pose: {position: [-0.427215086, 0.484995311, 0.758603884]}
    motion: {type: linear, velocity: [0.019463, -0.050368, -0.006173], start: 0.5, stop: 9.0}
