# expect: :5: controller.projector_stiffness: expected a 7x7 symmetric positive-definite matrix, but it is not symmetric
robot: {}
controller:
  projector: stiffness
  projector_stiffness:
    - [600, 10, 0, 0, 0, 0, 0]
    - [0, 600, 0, 0, 0, 0, 0]
    - [0, 0, 600, 0, 0, 0, 0]
    - [0, 0, 0, 600, 0, 0, 0]
    - [0, 0, 0, 0, 250, 0, 0]
    - [0, 0, 0, 0, 0, 150, 0]
    - [0, 0, 0, 0, 0, 0, 50]
