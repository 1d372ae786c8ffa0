# expect: :5: controller.projector_stiffness: expected a joint stiffness > 0 (N m/rad)
robot: {}
controller:
  projector: stiffness
  projector_stiffness: [600, 600, 600, 0, 250, 150, 50]
