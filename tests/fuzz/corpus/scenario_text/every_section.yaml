# Fuzz seed: every section and most keys, paths as from scenarios/approaches/.
name: every_section
description: every section
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  locked: {}
  q0: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
  v0: [0, 0, 0, 0, 0, 0, 0.1]
  payload: {mass: 0.5, com: [0, 0, 0.05], inertia: [0.0005, 0.0005, 0.0005]}
  limits: {acceleration: [15, 7.5, 10, 12.5, 15, 20, 20], torque_rate: 1000}
simulation:
  dt: 0.002
  duration: 1.5
  gravity: [0, 0, -9.81]
  log_rate: 50
  joint_limits: true
  contact_stiffness: 5000
  contact_damping: 500
controller:
  kp_position: 400
  kd_position: 40
  kp_orientation: 400
  kd_orientation: 40
  projector: stiffness
  projector_stiffness: [600, 600, 600, 600, 250, 150, 50]
  null_damping: 2.0
  null_inertia_damping: 1
  cancel_bias: true
  torque_limits: [87, 87, 87, 87, 12, 12, 12]
  limits: {velocity: 0.9, acceleration: off, position: 0.05}
  urdf: ../../assets/panda/panda.urdf
  model_error: 0.05
  model_error_seed: 7
avoidance:
  modes: [none, unprojected, projected, full]
  gain: 0.1
  rho_min: 0.01
  rho0: 0.2
  priority: safety
  critical_distance: 0.05
  transition: 0.02
  sign_band: 0.1
  links: [panda_link4, panda_link5]
secondary_task:
  link: panda_link4
  point: [0, 0.05, 0]
  axis: y
  kind: sine
  amplitude: 0.01
  period: 2.0
  start_time: 0.5
  kp: 2000
  kv: 110
obstacles:
  - name: ball
    mesh: ../../assets/obstacles/sphere.obj
    scale: 0.5
    pose: {position: [0.0, -0.4, 0.6]}
    motion: {type: linear, start: 0.5, velocity: [0, 0.05, 0], stop: 1.0}
  - name: brick
    mesh: ../../assets/obstacles/box.stl
    scale: [1, 2, 0.5]
    convex: true
    pose: {position: [0.5, 0.3, 0.2], rpy: [0, 0, 0.5]}
    motion:
      type: waypoints
      points:
        - {t: 0.0, position: [0.5, 0.3, 0.2]}
        - {t: 1.0, position: [0.5, 0.1, 0.2]}
  - name: swing
    mesh: ../../assets/obstacles/bracket.obj
    convex: false
    pose: {position: [0.3, 0.0, 1.0]}
    motion: {type: sinusoid, amplitude: [0, 0.1, 0], period: 2.0, phase: 0.5, start: 0.1}
expect:
  - {modes: [projected], contact: false, reaches_zone: true, min_clearance_above: 0.01}
  - {ee_drift_below: 0.01, ee_rot_drift_below: 0.05, peak_force_below: 50, max_saturated_steps: 0}
