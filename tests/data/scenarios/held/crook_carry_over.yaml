# A sphere at 10 cm/s into the crook between the elbow (link 4) and the forearm (link 5) from
# behind and above (azimuth 150 deg, elevation 45 deg), under safety priority: variant 52 of
# scenarios/sweeps/approach_directions_safety.yaml. Both links yield at once, the torque rate
# binds, and the sphere reaches the arm. Where last tick's yield torque (J_nᵀ f, not a null-space
# torque) was re-projected through N_Pᵀ before the rate-limited blend, the projected run's
# carried-over yield was bent into other joints and the contact threw joint 6 to 1.002 of its
# velocity limit; carried over as it was, the run touches within the limits (0.997) with the yield
# scaled by the limit scale (avoidance.yield_joint_bounds: false), and stays clear with the yield
# keeping the joint bounds itself (the default). Used by tests/app/held_task_run_test.cpp.
name: crook_carry_over
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 8.0
  log_rate: 100
avoidance:
  gain: 0.002
  rho0: 0.15
  priority: safety
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [-0.436848974, 0.210821356, 0.870842712]}
    motion: {type: linear, velocity: [0.061237244, -0.035355339, -0.070710678], start: 0.5, stop: 3.699999997}
