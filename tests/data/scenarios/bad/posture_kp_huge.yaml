# expect: controller.posture.kp: expected a stiffness in (0, 1e4] (N m/rad)
robot: {}
controller:
  posture: {kp: 1e300}
