# expect: controller.posture.target: expected a list of 7 numbers, got 3 items
robot: {}
controller:
  posture: {target: [0, 0, 0]}
