# The benchmarks' setting (tests/bench, `make bench`): the Panda at its ready pose with three
# convex obstacles near the arm, each within ρ_0 = 0.15 m of exactly one link, so that a tick
# has three active link–obstacle pairs: the sphere 8.2 cm from link 4, the box 5.5 cm from
# link 7 and the rock 6.5 cm from link 3. Each oscillates by 1 cm so that the closed loop sees
# moving obstacles. The torus is left out on purpose: its 65-part convex decomposition costs
# ~20 µs a scene query by itself (BM_SceneQueryTorus), more than the rest of a tick.
name: bench_three_obstacles
description: Panda at the ready pose, sphere, box and rock each near one link
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 1.0
  log_rate: 100
controller:
  projector: dynamic
avoidance:
  modes: [projected]
  gain: 0.002
  rho0: 0.15
  rho_min: 0.005
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [-0.15, -0.25, 0.6]}
    motion: {type: sinusoid, amplitude: [0, 0.01, 0], period: 0.5}
  - name: box
    mesh: ../../assets/obstacles/box.obj
    pose: {position: [0.45, 0, 0.55]}
    motion: {type: sinusoid, amplitude: [0.01, 0, 0], period: 0.7}
  - name: rock
    mesh: ../../assets/obstacles/rock.obj
    pose: {position: [-0.3, 0, 0.4]}
    motion: {type: sinusoid, amplitude: [0.01, 0, 0], period: 0.9}
