# expect: :4: controller.projector: expected one of kinematic, dynamic, stiffness, got 'stiff'
robot: {}
controller:
  projector: stiff
