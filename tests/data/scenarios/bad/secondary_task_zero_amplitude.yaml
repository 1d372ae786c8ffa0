# expect: :5: secondary_task.amplitude: expected a non-zero offset with |amplitude| <= 0.5 (m)
robot: {}
secondary_task:
  link: panda_link4
  amplitude: 0
