#pragma once
// `nsq quality-map`: the null-space quality Q (eq. 12), the singular values σ_i of J_Nᵀ (eq. 8)
// and Yoshikawa's manipulability w of a point on a link over a grid of two joint angles, the
// other joints fixed, under each null-space projector (kinematic, dynamic, stiffness; paper
// §2.4): one CSV and one heat map (gnuplot) per projector, and where the projectors differ.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/nullspace_projector.hpp"

namespace nsq::app {

struct QualityMapOptions {
  Eigen::VectorXd q;  ///< the pose (rad or m, one per joint); the two swept joints vary from it
  int link = -1;      ///< link carrying the point
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< the point in the link's frame, m
  int ee = -1;                                       ///< primary-task frame (6-D pose)
  std::array<int, 2> joints = {0, 1};                ///< the swept joints (indices), distinct
  /// lower and upper bound of each swept joint (rad or m), lower < upper
  std::array<Eigen::Vector2d, 2> ranges = {Eigen::Vector2d(-1, 1), Eigen::Vector2d(-1, 1)};
  int steps = 61;  ///< grid points per axis, ≥ 2, bounds included
  std::vector<core::ProjectorKind> projectors = {core::ProjectorKind::kKinematic,
                                                 core::ProjectorKind::kDynamic};
  core::ProjectorOptions projector_options;  ///< K_q for the stiffness kind
};

/// One projector's map: row i of each matrix is the first joint's i-th value, column j the
/// second joint's j-th value.
struct QualityMap {
  core::ProjectorKind kind = core::ProjectorKind::kKinematic;
  Eigen::VectorXd axis_a, axis_b;      ///< the grid values of the two joints (rad or m)
  Eigen::MatrixXd quality;             ///< Q (m^k for a point on a revolute arm)
  std::vector<Eigen::MatrixXd> sigma;  ///< σ_1 … σ_k of J_Nᵀ (m), k = the rank (eq. 9)
  Eigen::MatrixXd manipulability;      ///< w of J_S (m³), the same under every projector
};

/// The maps, one per options.projectors entry in that order. Preconditions: options checked
/// as documented there, options.q has model.nq() entries, the stiffness kind has a valid
/// projector weight in projector_options.stiffness.
std::vector<QualityMap> compute_quality_maps(const core::Model& model,
                                             const QualityMapOptions& options);

/// Where two projectors' Q differ most over the grid.
struct QualityMapDifference {
  core::ProjectorKind first = core::ProjectorKind::kKinematic, second = first;
  double largest = 0.0;                          ///< max |Q_first − Q_second| (units of Q)
  double a = 0.0, b = 0.0;                       ///< the joint values there
  double value_first = 0.0, value_second = 0.0;  ///< Q of each there
  double mean = 0.0;                             ///< mean |Q_first − Q_second| over the grid
};

/// Every pair (i < j) of `maps`, in order. Precondition: the maps share their grid.
std::vector<QualityMapDifference> compare_quality_maps(const std::vector<QualityMap>& maps);

/// Writes `map` as CSV: a header `<joint_a>,<joint_b>,quality,sigma_1,…,sigma_k,manipulability`
/// and one row per grid point, the second joint varying fastest, with a blank line after each
/// value of the first joint (gnuplot's grid blocks; CSV readers skip it). Throws
/// std::runtime_error when the file cannot be written.
void write_quality_map_csv(const QualityMap& map, const std::array<std::string, 2>& joint_names,
                           const std::filesystem::path& file);

/// Heat maps of Q, one per map, on a common colour scale (the lowest to the highest Q of all
/// maps), with the pose's two joint values
/// marked: writes `dir`/quality_map.gp and runs gnuplot on it (PlotError when that fails);
/// each map's CSV must already be `dir`/quality_map_<projector>.csv. `format` is png or svg.
/// Returns the figures' paths in the maps' order.
std::vector<std::filesystem::path> plot_quality_maps(
    const std::vector<QualityMap>& maps, const std::array<std::string, 2>& joint_names,
    const std::string& point_label, const Eigen::Vector2d& pose, const std::filesystem::path& dir,
    const std::string& format, const std::string& gnuplot);

}  // namespace nsq::app
