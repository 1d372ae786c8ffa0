# A rock at 24.5 cm/s that reaches link 5 (the forearm) and presses 4-7 mm into it for 0.7 s: variant
# 30 of scenarios/sweeps/poses_and_links.yaml. The push drives a self-motion the controller's
# model does not know of. With the external-torque estimate the joint bounds see it and brake
# (0.86 of the velocity limits at most); without it (the bounds and the override then trust the
# model alone) joint 6 runs past its velocity limit (1.23 of it).
name: rock_push
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [1.1, -0.9, 0.7, -1.9, 0.6, 1.3, 0.2]
simulation:
  dt: 0.001
  duration: 9.0
  log_rate: 100
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: obstacle
    mesh: ../../../../assets/obstacles/rock.obj
    pose: {position: [-0.394064990, 0.477618631, 0.739118318]}
    motion: {type: linear, velocity: [0.077044569, -0.231668028, -0.020742982], start: 0.5, stop: 2.601844518}
