# A sphere at 20 cm/s from azimuth 60 deg, level, passing the hand on its way to link 4: variant
# 23 of scenarios/sweeps/approach_directions_safety.yaml. Under safety priority link 5 yields;
# the task, pulling the yielding end effector back, would take joint 2 past its acceleration
# bound (by up to 2.5 times), and the joint bounds then leave the yield nothing for tens of
# ticks: the sphere touches (unprojected). With the task scaled towards the bounds while the
# pair is activated (avoidance.yield_task_share) it stays clear.
name: hand_pass
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  duration: 5.0
avoidance:
  gain: 0.002
  rho0: 0.15
  priority: safety
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [0.1631, 0.684278037, 0.588]}
    motion: {type: linear, velocity: [-0.1, -0.173205081, 0], start: 0.5, stop: 3.65}
