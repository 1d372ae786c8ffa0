# expect: :5: expect[1].ee_drift_below: expected a distance > 0 (m), got -0.001
robot: {}
expect:
  - {modes: [none], contact: true}
  - {modes: [projected], ee_drift_below: -0.001}
