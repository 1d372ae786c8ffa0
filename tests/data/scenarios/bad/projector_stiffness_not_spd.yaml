# expect: :6: controller.projector_stiffness: expected a 7x7 symmetric positive-definite matrix, but it is not positive definite
# Symmetric, but joints 1 and 2 are coupled more strongly than they are stiff (eigenvalue -100).
robot: {}
controller:
  projector: stiffness
  projector_stiffness:
    - [600, 700, 0, 0, 0, 0, 0]
    - [700, 600, 0, 0, 0, 0, 0]
    - [0, 0, 600, 0, 0, 0, 0]
    - [0, 0, 0, 600, 0, 0, 0]
    - [0, 0, 0, 0, 250, 0, 0]
    - [0, 0, 0, 0, 0, 150, 0]
    - [0, 0, 0, 0, 0, 0, 50]
