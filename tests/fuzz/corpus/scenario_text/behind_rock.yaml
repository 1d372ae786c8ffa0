# Scripted approach: the irregular convex rock mesh comes at link 4 from behind (-x, moving
# towards +x) at 5 cm/s.
#
# Why this pose: joint 3 at -0.8 rad swings the elbow the other way, giving link 4 the
# controllable direction (0.51, 0.70, 0.51); an approach from behind meets it at a large angle,
# where the unprojected force is mostly wasted (it needs far more force for less clearance). The
# rock tests a mesh obstacle (OBJ, a convex hull with uneven faces). Without avoidance it hits
# link 4.
name: behind_rock
description: "rock mesh from behind, elbow swung out (q3 = -0.8), 5 cm/s"
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, -0.8, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 6.0
  log_rate: 100
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: rock
    mesh: ../../assets/obstacles/rock.obj
    pose: {position: [-0.4928, -0.0592, 0.5971]}
    motion: {type: linear, velocity: [0.0500, 0.0000, 0.0000], start: 0.5, stop: 5.1}
# What the runs must show (nsq check; ctest runs it, label `scenario`).
expect:
  - modes: [unprojected, projected]
    contact: false
    reaches_zone: true
    min_clearance_above: 0.025
    ee_drift_below: 0.0015
    max_saturated_steps: 0
  - modes: [projected]  # unprojected needs 31 N for half the clearance
    min_clearance_above: 0.05
    ee_drift_below: 0.0005
    peak_force_below: 6.0
  - modes: [none]  # without avoidance the rock hits link 4
    contact: true
