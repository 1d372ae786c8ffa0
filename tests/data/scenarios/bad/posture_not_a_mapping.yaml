# expect: controller.posture: expected a mapping {target, kp, kv, form} or false
robot: {}
controller:
  posture: 3
