#pragma once
// The setting every tick benchmark shares (tests/bench/three_obstacles.yaml): the Panda at its
// ready pose with a sphere, a box and a rock, each within ρ_0 of one link.

#include <Eigen/Geometry>
#include <cmath>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"
#include "core/kinematics.hpp"

namespace nsq::bench {

inline std::string source_path(const std::string& relative) {
  return std::string(NSQ_SOURCE_DIR) + "/" + relative;
}

/// The three-obstacle scenario, loaded once.
inline const app::Scenario& three_obstacles() {
  static const app::Scenario scenario =
      app::load_scenario(source_path("tests/bench/three_obstacles.yaml"));
  return scenario;
}

/// The scenario with its first `count` obstacles only.
inline app::Scenario first_obstacles(int count) {
  app::Scenario scenario = three_obstacles();
  scenario.obstacles.resize(count);
  return scenario;
}

/// The three-obstacle scenario with `far` static obstacles added 1.2–1.8 m from the base (far
/// beyond ρ_0 and out of the arm's reach), cycling through the box, rock and sphere meshes:
/// far obstacle i (from 1) at radius 1.2 + 0.1 (i mod 7) m, azimuth i times the golden angle,
/// height 0.1 (i mod 9) m, as tests/bench/far_obstacles.sh places them around Fig. 5.
inline app::Scenario with_far_obstacles(int far) {
  const app::Scenario& near = three_obstacles();
  app::Scenario scenario = near;
  const int meshes[3] = {1, 2, 0};  // box, rock, sphere
  for (int i = 1; i <= far; ++i) {
    app::ObstacleSpec obstacle = near.obstacles[meshes[i % 3]];
    obstacle.name = "far_" + std::to_string(i);
    obstacle.motion = app::ObstacleMotion{};  // static
    const double r = 1.2 + 0.1 * (i % 7), a = 2.39996 * i;
    obstacle.pose = Eigen::Isometry3d::Identity();
    obstacle.pose.translation() = Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.1 * (i % 9));
    scenario.obstacles.push_back(std::move(obstacle));
  }
  return scenario;
}

/// World poses of every model link at the scenario's q0.
inline std::vector<Eigen::Isometry3d> initial_link_poses(const app::Scenario& scenario) {
  core::Data data(scenario.model);
  core::forward_kinematics(scenario.model, data, scenario.robot.q0);
  std::vector<Eigen::Isometry3d> poses;
  for (int l = 0; l < static_cast<int>(scenario.model.links.size()); ++l)
    poses.push_back(core::link_pose(scenario.model, data, l));
  return poses;
}

/// The obstacles' poses at t = 0.
inline std::vector<Eigen::Isometry3d> initial_obstacle_poses(const app::Scenario& scenario) {
  std::vector<Eigen::Isometry3d> poses;
  for (const app::ObstacleSpec& obstacle : scenario.obstacles) {
    Eigen::Isometry3d pose = obstacle.pose;
    pose.translation() = obstacle.motion.position(0.0, obstacle.pose.translation());
    poses.push_back(pose);
  }
  return poses;
}

}  // namespace nsq::bench
