# expect: expect.posture_error_below: expected an angle > 0 (rad)
robot: {}
expect: {posture_error_below: -1}
