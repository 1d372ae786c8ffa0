# A sphere at 20 cm/s at link 4 from below-front (azimuth 0, elevation -30 deg), the elbow swung
# out (q3 = 1.0): variant 2 of scenarios/sweeps/approach_directions.yaml. The null space drives
# the arm at its velocity limits to dodge; tests/app/held_task_run_test.cpp switches each
# mechanism of the held task off in turn and checks that the run then breaks what it keeps.
name: fast_elbow
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
simulation:
  duration: 2.5
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [0.07657, 0.0694, 0.4330]}
    motion: {type: linear, velocity: [-0.17321, 0, 0.1], start: 0.5, stop: 1.65}
