# expect: :4: controller.projector_stiffness: expected the joint stiffness K_q (required with projector: stiffness)
robot: {}
controller:
  projector: stiffness
