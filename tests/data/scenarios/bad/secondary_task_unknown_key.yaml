# expect: :7: secondary_task.gain: unknown key
robot: {}
secondary_task:
  link: panda_link4
  kind: step
  amplitude: 0.03
  gain: 50
