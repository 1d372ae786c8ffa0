# An obstacle that starts inside a link: a sphere (r 5 cm), static, 15 cm to the right (-y) of
# link 4's origin at the ready pose, 2 cm deep in link 4's capsule. The first query finds the pair
# interpenetrating (negative signed distance); the field pushes with its bounded maximum (its
# value at rho_min, far above what the torque limits allow: the torques saturate) along the
# signed-distance normal, and the run must complete with finite values throughout in every mode
# (tests/app/run_test.cpp, Robustness.ObstacleStartingInsideALinkRunsToCompletion).
name: obstacle_inside_link
robot:
  q0: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  duration: 0.5
obstacles:
  - name: sphere
    mesh: ../../../assets/obstacles/sphere.obj
    pose: {position: [-0.16510943340705883, -0.15, 0.6147820523028392]}
