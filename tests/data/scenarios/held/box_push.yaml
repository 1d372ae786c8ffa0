# A box at 23 cm/s that reaches link 3 (the upper arm) and presses 2-3 cm into it for half a
# second: variant 17 of scenarios/sweeps/poses_and_links.yaml. The push drives a self-motion the
# controller's model does not know of. With the external-torque estimate the joint bounds see it
# and brake (0.95 of the velocity limits at most); without it (the bounds and the override then
# trust the model alone) a joint runs past its velocity limit (1.28 and 1.16 of it).
name: box_push
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [-0.7, -0.2, 0.4, -2.3, -0.4, 2.1, 1.0]
simulation:
  dt: 0.001
  duration: 9.0
  log_rate: 100
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: obstacle
    mesh: ../../../../assets/obstacles/box.obj
    pose: {position: [-0.227971365, 0.227902446, 0.715900493]}
    motion: {type: linear, velocity: [0.131715435, -0.134342725, -0.140402209], start: 0.5, stop: 1.692735082}
