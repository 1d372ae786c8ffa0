# expect: :6: secondary_task.start_time: expected a time in [0, simulation.duration
simulation: {duration: 2.0}
secondary_task:
  link: panda_link4
  kind: sine
  start_time: 3.0
