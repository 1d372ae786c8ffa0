# A sphere at 10 cm/s, level, from 60 deg azimuth at the elbow of the ready arm: variant 22 of
# scenarios/sweeps/approach_directions.yaml. The avoidance drives a self-motion with joint 1 at
# 0.9 of its velocity limit towards its upper position limit; in the one-dimensional null space
# every joint must brake with it. With the position bound planned on the braking time of the
# slowest joint and the null-space brake within every joint's acceleration bounds, the projected
# run holds the end effector to 0.09 mm within 0.90 of the acceleration limits and never needs
# the override; with joint 1's own braking time alone the override pushed joint 1 back from its
# limit (101 ticks, 1.75 mm of drift), and with the brake bounded by the speed bounds only the
# other joints reached 2.7 times their acceleration limits.
name: self_motion_limit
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
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [0.1631, 0.684278040, 0.588]}
    motion: {type: linear, velocity: [-0.05, -0.086602540, 0.0], start: 0.5, stop: 6.8}
