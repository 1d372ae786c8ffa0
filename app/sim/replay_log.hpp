#pragma once
// What the replay page (`nsq view`) needs besides the time series, written next to it:
// - poses.csv, one row per logged sample: the world pose of every link with collision geometry
//   and of every obstacle, the end effector and its target, the nearest obstacle, the control
//   point with the null-space-quality ellipsoid there (σ_i and V_i, eq. 13), and Bullet's
//   contact points;
// - geometry.json, once: the links' collision elements and the obstacles' meshes, each in its
//   body's frame.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"

namespace nsq::app {

class ClosedLoop;

/// Layout version of poses.csv and geometry.json (geometry.json's "replay_format"); nsq view
/// refuses folders without it or with another one.
inline constexpr int kReplayFormat = 1;

/// Contact points logged per sample (the first ones Bullet reports); `contacts` counts them all.
inline constexpr int kReplayContactPoints = 4;

class ReplayLog {
 public:
  /// Writes the header and reserves room for `samples` rows, so that record() does not
  /// allocate. The scenario and the loop must outlive the log.
  ReplayLog(const Scenario& scenario, const ClosedLoop& loop, long samples);

  /// Appends the row of the loop's last tick, taken at time t (s).
  void record(double t);

  /// Writes DIR/poses.csv and DIR/geometry.json (each atomically). Throws MeshError when a
  /// link mesh can no longer be read.
  void write(const std::filesystem::path& dir) const;

 private:
  const Scenario& scenario_;
  const ClosedLoop& loop_;
  int ee_ = -1;
  std::string csv_;
  // Per obstacle, the formatted pose of a static one (empty for a moving one): formatted
  // once, so that a sample costs nothing per static obstacle but an append.
  std::vector<std::string> static_poses_;
  Eigen::MatrixXd j_s_;  // scratch: the control point's Jacobian
};

}  // namespace nsq::app
