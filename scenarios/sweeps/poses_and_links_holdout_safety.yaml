# Held-out sample under safety priority: the distribution of sweeps/poses_and_links_safety.yaml
# (5 poses, links 3-5, 4 meshes, any direction within 60 deg of level, 3-25 cm/s) drawn with
# another seed (777). The controller's defaults were chosen watching poses_and_links_safety.yaml;
# this sample was drawn afterwards (issue 14, tenth session) and is kept as the check nobody
# tunes on: report it beside the tuned one, and do not choose a default by it (draw a new seed
# instead, and say so).
#
# Run: nsq sweep scenarios/sweeps/poses_and_links_holdout_safety.yaml --jobs N. README
# ("Sweeps nobody tuned") reports it.
name: poses_and_links_holdout_safety
description: held-out sample under safety priority, 200 random approaches over 5 poses, 3 links, 4 meshes, 3-25 cm/s
scenario: poses_and_links_base.yaml
modes: [unprojected, projected]
priority: safety
approach:
  target: {link: panda_link4}
  distance: 0.31
  travel: 0.23
  start: 0.5
  clearance: 0.16      # m: starts beyond rho0 of every link (moved out along its line if need be)
  # The base and the shoulder (links 0-2), which only joint 1 moves, turning the whole arm: an
  # obstacle driven into them touches whatever the controller does (link 1's volume is the same
  # at every q), so it stops short of them, outside the safety yield's critical distance.
  stop_before: {links: [panda_link0, panda_link1, panda_link2], distance: 0.04}
sample: {type: random, count: 200, seed: 777}
parameters:
  azimuth_deg: {from: -180, to: 180}
  elevation_deg: {from: -60, to: 60}
  speed: {from: 0.03, to: 0.25}   # m/s
  mesh: [../../assets/obstacles/sphere.obj, ../../assets/obstacles/box.obj,
         ../../assets/obstacles/cylinder.obj, ../../assets/obstacles/rock.obj]
  q0:
    - [0.5, -0.4, -0.3, -2.1, 0.2, 1.8, 0.6]
    - [-0.7, -0.2, 0.4, -2.3, -0.4, 2.1, 1.0]
    - [1.1, -0.9, 0.7, -1.9, 0.6, 1.3, 0.2]
    - [-0.3, 0.1, -0.9, -1.8, 0.9, 2.0, -0.5]
    - [0.2, -0.6, 0.0, -2.5, 0.0, 1.9, 0.8]
  link:
    - {link: panda_link3, point: [0, 0, -0.145]}
    - panda_link4
    - {link: panda_link5, point: [0, 0, -0.26]}
