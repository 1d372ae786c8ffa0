# A box at 23.5 cm/s at the upper arm (link 3) under safety priority: variant 17 of
# scenarios/sweeps/poses_and_links_safety.yaml. The arm yields and swings clear (no contact); as
# the task takes the end effector back, the task and damping alone would take joints past their
# speed bounds, and the null space brakes them. The least-squares brake alone took joint 3 past
# its velocity limit (1.43 of it, unprojected); scaled back to what keeps the other joints' speed
# bounds, it keeps them (0.86).
name: box_yield_brake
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
  priority: safety
obstacles:
  - name: obstacle
    mesh: ../../../../assets/obstacles/box.obj
    pose: {position: [-0.227971365, 0.227902446, 0.715900493]}
    motion: {type: linear, velocity: [0.131715435, -0.134342725, -0.140402208], start: 0.5, stop: 1.692735082}
