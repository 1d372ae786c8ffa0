# A sphere at 13 cm/s from below, aimed at the forearm, driving 5-6 cm into links 1 and 2 (which
# no self-motion moves out of its way): variant 94 of scenarios/sweeps/poses_and_links.yaml,
# strict priority. The contact pushes the end effector 6-7 cm off; when it lets go, the task's
# return (its error clamped to 1 cm) would whip joint 3 past its velocity limit. Scaled to the
# joint bounds while it recovers (controller.limits.recovery_share) it stays within them.
name: base_push
robot:
  urdf: ../../../../assets/panda/panda.urdf
  ee: panda_link8
  q0: [-0.7, -0.2, 0.4, -2.3, -0.4, 2.1, 1.0]
simulation:
  duration: 9.0
avoidance:
  gain: 0.002
  rho0: 0.15
obstacles:
  - name: obstacle
    mesh: ../../../../assets/obstacles/sphere.obj
    pose: {position: [-0.282017507, 0.17687144, -0.0126911275]}
    motion: {type: linear, velocity: [0.070322566, -0.031679144, 0.104914148], start: 0.5, stop: 6.3365}
