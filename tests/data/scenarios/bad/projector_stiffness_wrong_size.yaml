# expect: :5: controller.projector_stiffness: expected a list of 7 joint stiffnesses > 0 (N m/rad) or a 7x7 symmetric positive-definite matrix (a list of 7 rows), got 3 items
robot: {}
controller:
  projector: stiffness
  projector_stiffness: [600, 600, 600]
