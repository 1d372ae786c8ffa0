# The sweep of the `cluster` test (tests/cluster/slurm_cluster.sh): a sphere comes at link 4
# from 3 azimuths at 2 speeds (6 variants, 12 runs of 1 s), starting 20 cm from the elbow's
# origin so that it comes within rho_0 inside the run. Small on purpose: what the test checks is
# that shards run as a Slurm job array merge into the one-process run's bytes.
name: cluster_sweep
description: sphere at link 4 from 3 azimuths at 2 speeds, 1 s runs
scenario: cluster_base.yaml
modes: [unprojected, projected]
approach:
  target: [-0.1919, 0.0694, 0.5880]   # link 4's origin at q0, m
  distance: 0.20
  travel: 0.15
  start: 0.1
sample: {type: grid}
parameters:
  azimuth_deg: [0, 120, 240]
  speed: [0.1, 0.2]
