# Approach directions: a sphere comes at link 4 (the elbow) from 12 azimuths x 3 elevations at
# 3 speeds (108 variants, 216 runs), projected against unprojected on every one. README
# ("Batches and sweeps") quotes the result.
#
# Base: sweeps/approach_base.yaml (the arm of approaches/above_sphere.yaml, 8 s), the ready pose
# with joint 3 at 1.0 rad, where
# link 4's one controllable direction is (0.60, -0.54, 0.60): tilted out of every coordinate
# plane, so that directions from all around meet it at every angle from 0 to 90 deg. Its
# obstacle's path is replaced by a straight approach: the sphere starts 40 cm from the elbow's
# origin (so that no direction starts it inside the forearm, as 31 cm did) on the side the
# azimuth and elevation give, and moves 32 cm towards it (ending 3 cm inside the capsule had the
# arm stayed still), starting at 0.5 s. Some directions cross the forearm or the upper arm first.
#
# Run: nsq sweep scenarios/sweeps/approach_directions.yaml --jobs N [--shard I/N]
name: approach_directions
description: sphere at link 4 from 36 directions at 5, 10 and 20 cm/s
scenario: approach_base.yaml
modes: [unprojected, projected]
approach:
  target: [-0.1919, 0.0694, 0.5880]   # link 4's origin at q0, m
  distance: 0.40
  travel: 0.32
  start: 0.5
  clearance: 0.16      # m: starts beyond rho0 of every link (moved out along its line if need be)
sample: {type: grid}
parameters:
  azimuth_deg: {from: 0, to: 330, count: 12}   # 0: from the front (+x), 90: from the left (+y)
  elevation_deg: [-30, 0, 45]                   # below, level with, above the elbow
  speed: [0.05, 0.1, 0.2]                       # m/s
