# A cylinder at 18.9 cm/s that ends 5 cm deep in link 4, which it pushes for a second: variant 97
# of scenarios/sweeps/poses_and_links.yaml. The push drives joint 1 at its velocity bound while
# joint 6 nears its own; the joint-space override brakes both. Applied as A Δq̈ on every motor,
# the torque-rate clamp cut some of its shares and not others, and what was left drove joint 1
# past its velocity limit (1.05 of it); through the braked joints' own motors it keeps it.
name: elbow_crush
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [-0.3, 0.1, -0.9, -1.8, 0.9, 2.0, -0.5]
simulation:
  dt: 0.001
  duration: 9.0
  log_rate: 100
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: obstacle
    mesh: ../../../../assets/obstacles/cylinder.obj
    pose: {position: [0.327241155, 0.000746232, 0.842162974]}
    motion: {type: linear, velocity: [-0.146447437, -0.047575914, -0.109436735], start: 0.5, stop: 1.902789696}
