#pragma once
// The scene query of one control tick (DESIGN.md §7 step 3): for every robot link with
// collision geometry and every obstacle, the signed distance, both witness points and the
// normal, and per link the nearest obstacle. Scene is the immutable geometry (one per robot
// and obstacle set, shared between runs); SceneData is one run's scratch and results.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <utility>
#include <vector>

#include "collision/geometry.hpp"
#include "core/model.hpp"

namespace nsq::collision {

/// One link–obstacle result. World frame throughout.
struct LinkObstacleDistance {
  int link = -1;      ///< index into core::Model::links
  int obstacle = -1;  ///< index into the scene's obstacles; -1 in SceneData::nearest when none
  /// True when the distance is within the cutoff and computed; false when the pair is beyond
  /// the cutoff (distance +inf, witness points and normal meaningless).
  bool computed = false;
  double distance = std::numeric_limits<double>::infinity();  ///< m, < 0 when interpenetrating
  Eigen::Vector3d p_link_W = Eigen::Vector3d::Zero();         ///< witness point on the link, m
  Eigen::Vector3d p_obstacle_W = Eigen::Vector3d::Zero();     ///< witness point on the obstacle, m
  /// Unit normal from the obstacle to the link: the direction that increases the distance
  /// (∂ρ/∂x of the repulsive field, DESIGN.md §4). Equals (p_link − p_obstacle)/distance.
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  /// The narrow phase fell back (FCL's EPA failed at near-touching contact): distance 0,
  /// witness points and normal approximate.
  bool degenerate = false;
  /// The link's collision element the witness point is on (index in the link's elements).
  int element = 0;
};

/// Loads every mesh the model's collision elements name (with their scales), so that a broken
/// one is reported before anything runs. Throws MeshError naming the model's file, the link and
/// the mesh file.
void check_link_meshes(const core::Model& model);

struct SceneData;
struct QueryOptions;

/// The collision geometry of a robot and its obstacles.
class Scene {
 public:
  /// Builds geometry for the collision elements of every link of `model` (meshes through
  /// load_mesh with the element's scale, primitives as FCL primitives, each at its origin in
  /// the link frame) and for every obstacle shape (in the obstacle's own frame). Throws
  /// MeshError naming the file when a link's mesh cannot be used.
  Scene(const core::Model& model, const std::vector<Shape>& obstacles,
        const GeometryOptions& options = {});

  /// Links that have collision geometry, in model order.
  int link_count() const { return static_cast<int>(links_.size()); }
  /// The model link index of the `slot`-th link with geometry.
  int link(int slot) const { return links_[slot].link; }
  /// Number of collision elements of the `slot`-th link with geometry.
  int element_count(int slot) const { return static_cast<int>(links_[slot].elements.size()); }
  /// Number of links of the model the scene was built from.
  int model_link_count() const { return model_links_; }
  int obstacle_count() const { return static_cast<int>(obstacles_.size()); }
  /// The geometry of obstacle `index`, in its own frame.
  const Geometry& obstacle(int index) const { return obstacles_[index]; }

 private:
  friend struct SceneQuery;  // compute_distances' steps, in scene.cpp
  struct LinkGeometry {
    LinkGeometry() = default;
    LinkGeometry(LinkGeometry&&) noexcept = default;
    LinkGeometry& operator=(LinkGeometry&&) noexcept = default;
    int link = -1;
    std::vector<Geometry> elements;
    std::vector<Eigen::Isometry3d> origins;  // element frame in the link frame
    Eigen::AlignedBox3d bounds;              // of all elements, link frame
  };
  std::vector<LinkGeometry> links_;
  std::vector<Geometry> obstacles_;
  int model_links_ = 0;
};

struct QueryOptions {
  /// m: link–obstacle pairs whose bounding volumes are farther apart are skipped. Infinity
  /// computes every pair (as `nsq inspect` does).
  double cutoff = 0.5;
  /// Also find every link's nearest obstacle at any distance (SceneData::nearest), as a logged
  /// sample's clearance columns need. Pairs within the cutoff are computed as without it; a
  /// pair beyond it is computed only when its bounding boxes do not prove it farther than the
  /// link's nearest obstacle so far. A computed pair's result is the one an infinite cutoff
  /// gives, bit for bit; a skipped pair is left as culled.
  bool nearest_per_link = false;
  /// Also report, for a pair whose link has several collision elements, each element other
  /// than the nearest one within the cutoff (SceneData::elements), as a contact solver keeps a
  /// contact per feature. Those elements are then computed to the cutoff, not only as far as
  /// they beat the nearest.
  bool per_element = false;
  DistanceOptions distance;  ///< narrow-phase settings (its cutoff is set from the one above)
};

/// One run's results and counters of the scene query, sized once from a Scene.
struct SceneData {
  explicit SceneData(const Scene& scene);

  /// pairs[slot * obstacle_count + obstacle] for every link with geometry and every obstacle.
  /// A pair the query did not evaluate has computed false and distance +inf.
  std::vector<LinkObstacleDistance> pairs;
  /// Indices into `pairs` of the pairs the last query evaluated (passed to the narrow phase),
  /// increasing: every computed pair is among them, so a reader need not scan all pairs.
  std::vector<int> evaluated;
  std::vector<char> evaluated_pair;  ///< scratch: 1 for the pairs listed in `evaluated`
  /// nearest[slot]: the link's pair with the smallest distance (obstacle −1 when none within
  /// the cutoff); on ties the lowest obstacle index.
  std::vector<LinkObstacleDistance> nearest;
  /// QueryOptions::per_element: the other elements' distances of the pairs evaluated (each with
  /// its `element`), pair by pair in `evaluated` order; empty otherwise.
  std::vector<LinkObstacleDistance> elements;
  int pairs_computed = 0;     ///< last query: pairs the broadphase passed to the narrow phase
  int pairs_culled = 0;       ///< last query: pairs the broadphase skipped
  long degenerate_total = 0;  ///< all queries: narrow-phase fallbacks (see degenerate)
  std::vector<Eigen::AlignedBox3d> link_boxes;      ///< scratch: world bounds per slot
  std::vector<Eigen::AlignedBox3d> obstacle_boxes;  ///< scratch: world bounds per obstacle
  std::vector<int> near_obstacles;  ///< scratch: obstacles within the cutoff of the arm's box
  /// scratch (QueryOptions::nearest_per_link): squared box gap and obstacle of one link's
  /// candidates
  std::vector<std::pair<double, int>> candidates;
};

/// The scene query. `link_poses_W[l]` is the world pose of model link l (core::link_pose after
/// forward kinematics), one per model link; `obstacle_poses_W[o]` the world pose of obstacle
/// o's frame. A link–obstacle distance is the minimum over the link's collision elements and
/// the obstacle's convex parts. Pairs whose world bounding boxes are farther apart than the
/// cutoff are skipped: first every obstacle whose box is farther than the cutoff from the box
/// around all links (one test per obstacle, so an obstacle far from the arm costs that test
/// alone), then per link and obstacle. The gap between two boxes is a lower bound of the
/// distance between what they contain, so a skipped pair is farther than the cutoff. With
/// QueryOptions::nearest_per_link, the pairs beyond the cutoff are visited per link in the
/// order of their box gaps until a gap exceeds the nearest distance found. No allocation in
/// steady state (see signed_distance).
/// Throws std::invalid_argument when the pose vectors have the wrong size.
void compute_distances(const Scene& scene, SceneData& data,
                       const std::vector<Eigen::Isometry3d>& link_poses_W,
                       const std::vector<Eigen::Isometry3d>& obstacle_poses_W,
                       const QueryOptions& options = {});

}  // namespace nsq::collision
