# expect: :4: secondary_task.link: required: the link carrying the point
robot: {}
secondary_task:
  axis: y
