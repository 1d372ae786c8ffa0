# Base of sweeps/unknown_payload.yaml: scenarios/approaches/above_sphere.yaml with a 0.5 kg
# payload 5 cm beyond the flange that the controller does not know, and a controller whose link
# masses and inertias are each off by up to 5 % (seeded). The plant is Bullet with the payload;
# the controller holds the flange with its own, wrong model.
name: payload_base
description: the above_sphere approach with an unknown 0.5 kg payload and 5 % mass errors
robot:
  urdf: ../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [0, -0.7853981633974483, 1.0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]
  payload: {mass: 0.5, com: [0, 0, 0.05], inertia: [0.0005, 0.0005, 0.0005]}
simulation:
  dt: 0.001
  duration: 8.0
controller:
  # The gravity this controller gets wrong drives a self-motion that no posture task holds;
  # the inertia-shaped damping keeps it slow (with 0, the default, joint 2 can coast into its
  # limit).
  null_inertia_damping: 10
  model_error: 0.05
  model_error_seed: 7
avoidance:
  modes: [unprojected, projected]
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: sphere
    mesh: ../../assets/obstacles/sphere.obj
    pose: {position: [-0.1919, 0.0694, 0.8980]}
    motion: {type: linear, velocity: [0.0000, 0.0000, -0.0500], start: 0.5, stop: 5.1}
