# A sphere driven into the robot's base: it ends centred on joint 1's axis inside link 1, which
# every joint-1 angle leaves overlapping it by 0.109 m, so no motion within any limit avoids it.
# tests/app/escape_search_test.cpp checks that `nsq escape` finds none.
name: into_the_base
description: a sphere at 10 cm/s into link 1, ending on joint 1's axis
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  dt: 0.001
  duration: 6.5
avoidance:
  modes: [unprojected, projected]
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [0.6, 0.0, 0.25]}
    motion: {type: linear, velocity: [-0.1, 0, 0], start: 0.5, stop: 6.5}
