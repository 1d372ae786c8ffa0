# Unknown payload: the approach-direction sweep's level approaches (12 azimuths at 5 and 20
# cm/s) with a 0.5 kg payload the controller does not know and 5 % errors in its own masses
# (sweeps/payload_base.yaml). Drift then measures robustness too: without integral action the
# unknown weight sags the end effector by a steady few millimetres before any obstacle comes.
#
# Run: nsq sweep scenarios/sweeps/unknown_payload.yaml --jobs N
name: unknown_payload
description: 24 approaches at link 4 with an unknown 0.5 kg payload and 5 % mass errors
scenario: payload_base.yaml
modes: [unprojected, projected]
approach:
  target: [-0.1919, 0.0694, 0.5880]   # link 4's origin at q0, m
  distance: 0.40
  travel: 0.32
  start: 0.5
  clearance: 0.16      # m: starts beyond rho0 of every link (moved out along its line if need be)
sample: {type: grid}
parameters:
  azimuth_deg: {from: 0, to: 330, count: 12}
  speed: [0.05, 0.2]
