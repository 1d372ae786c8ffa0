# expect: controller.posture.form: expected one of
robot: {}
controller:
  posture: {form: pid}
