# expect: :5: expect.min_clearance: unknown key (expected one of:
robot: {}
expect:
  contact: false
  min_clearance: 0.02
