# A box at 21 cm/s at the forearm (link 5) under safety priority: variant 21 of
# scenarios/sweeps/poses_and_links_safety.yaml. While the arm yields, the task's torque (its
# damping of the end effector the yield moves) fills the acceleration bounds of joints 3 and 5;
# ranked before the yield there (avoidance.yield_task_floor: 1), it leaves the yield nothing and
# the box touches, 3.0 and 3.4 mm deep; with the yield taking the bounds first (the default, the
# task kept at no less than 0.15 of its torque) the box stays 9.9 and 6.4 mm away, within the
# limits. Used by tests/app/held_task_run_test.cpp.
name: forearm_yield_first
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.5, -0.4, -0.3, -2.1, 0.2, 1.8, 0.6]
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
    pose: {position: [0.222211752, 0.248033582, 0.473260499]}
    motion: {type: linear, velocity: [-0.066466174, -0.147837890, 0.133477519], start: 0.5, stop: 1.952544959}
