# expect: :3: expect: expected a mapping of checks or a list of them, got 'yes'
robot: {}
expect: yes
