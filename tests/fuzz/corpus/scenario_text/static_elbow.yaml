# Scripted approach: a static sphere 5 cm from link 4 (the elbow) at the start, inside rho_0.
#
# Why this pose: the paper's Fig. 5 pose (turned by 0.9 rad about joint 1). The field acts from
# the first tick (10.5 N): the arm must move its elbow away from standing still and settle,
# without a jolt that disturbs the end effector beyond a fraction of a millimetre. The sphere does
# not move, so without avoidance nothing touches; the check is clearance and drift.
name: static_elbow
description: "static sphere 5 cm from the elbow at the start"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 4.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    # 5 cm to the right (-y) of link 4's capsule
    pose: {position: [-0.1026, -0.3193, 0.6148]}
    motion: {type: static}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.045
    ee_drift_below: 0.0006
    max_saturated_steps: 0
  - modes: [none]  # the sphere does not move: nothing touches without avoidance either
    contact: false
    reaches_zone: true
