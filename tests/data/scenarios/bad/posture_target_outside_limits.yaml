# expect: controller.posture.target: joint panda_joint4 = 0.500000 is outside its limits
robot: {}
controller:
  posture: {target: [0, 0, 0, 0.5, 0, 1.5, 0]}
