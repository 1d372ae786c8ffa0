# A box at 12 cm/s at link 3 (the upper arm) under safety priority: variant 111 of
# scenarios/sweeps/poses_and_links_safety.yaml. The arm yields; with the task's torque scaled
# towards the joint acceleration bounds while the pair is activated (yield_task_share 0.5, the
# default) the box stays 21.2 and 19.1 mm away, within the limits (with the yield also taking the
# bounds before the task, yield_task_floor, 23.7 and 22.0 mm); with neither (yield_task_share: 1,
# yield_task_floor: 1), the task pulling the end effector back leaves the yield no room and the
# box touches, 5.2 and 8.9 mm deep.
name: box_yield_room
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.2, -0.6, 0.0, -2.5, 0.0, 1.9, 0.8]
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
    pose: {position: [-0.356643976, -0.089887466, 0.024717168]}
    motion: {type: linear, velocity: [0.059200103, 0.015975259, 0.101541712], start: 0.5, stop: 4.251491844}
