# A sphere at 20 cm/s at link 4 from the front left (azimuth 30 deg, level): variant 14 of
# scenarios/sweeps/approach_directions_safety.yaml. Under strict priority the null space cannot
# take the elbow out of its way and the sphere touches it; under safety priority the yield, an
# acceleration task on the elbow above the end-effector task, planned from the closing speed,
# keeps it clear within the joint limits. With almost no yield acceleration it touches.
name: fast_front
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  duration: 5.0
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [0.41864791, 0.4219, 0.588]}
    motion: {type: linear, velocity: [-0.173205, -0.1, 0], start: 0.5, stop: 3.625}
