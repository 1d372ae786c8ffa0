# expect: :4: expect[0]: expected at least one check
robot: {}
expect:
  - modes: [projected]
