# expect: :8: controller.projector_stiffness: expected a list of 7 numbers, got 6 items
robot: {}
controller:
  projector: stiffness
  projector_stiffness:
    - [600, 0, 0, 0, 0, 0, 0]
    - [0, 600, 0, 0, 0, 0, 0]
    - [0, 0, 600, 0, 0, 0]
    - [0, 0, 0, 600, 0, 0, 0]
    - [0, 0, 0, 0, 250, 0, 0]
    - [0, 0, 0, 0, 0, 150, 0]
    - [0, 0, 0, 0, 0, 0, 50]
