# expect: :6: secondary_task.kind: expected one of step, sine
robot: {}
secondary_task:
  link: panda_link4
  axis: z
  kind: ramp
