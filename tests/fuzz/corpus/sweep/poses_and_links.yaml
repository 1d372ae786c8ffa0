# Poses and links: 200 random approaches nobody tuned. Five arm poses (neither the ready pose
# nor Fig. 5's), three links (the upper arm's capsule centre, the elbow, the forearm's capsule
# centre), four meshes, directions from all around (elevation within 60 deg of level) and speeds
# from 3 to 25 cm/s. Each obstacle starts 31 cm from the point it approaches and moves 23 cm
# towards it: it would end overlapping the link had the arm stayed still (unless it comes
# within 4 cm of the base or the shoulder first, where it stops: stop_before below).
#
# Run: nsq sweep scenarios/sweeps/poses_and_links.yaml --jobs N  (strict priority; the same
# variants under safety priority: sweeps/poses_and_links_safety.yaml). README ("Batches and
# sweeps") and scenarios/paper/README.md report the distributions.
name: poses_and_links
description: 200 random approaches over 5 poses, 3 links, 4 meshes, 3-25 cm/s
scenario: poses_and_links_base.yaml
modes: [unprojected, projected]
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
sample: {type: random, count: 200, seed: 20261215}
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
