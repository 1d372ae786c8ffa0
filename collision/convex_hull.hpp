#pragma once
// The convex hull of a point set: the convex polytope FCL and Bullet use for a convex mesh or
// for one part of a decomposed non-convex mesh.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <vector>

#include "collision/mesh.hpp"

namespace nsq::collision {

/// A closed convex polytope as a triangle mesh: every vertex is extreme, every triangle is wound
/// counter-clockwise seen from outside, every edge is shared by exactly two triangles.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;   ///< m
  std::vector<Eigen::Vector3i> triangles;  ///< indices into vertices, outward winding

  /// Outward unit normal and offset of triangle `t`'s plane: n·x = offset on the plane.
  Eigen::Vector3d normal(int t) const;
  double offset(int t) const;
  /// Signed distance of `point` to the hull's boundary, m: negative inside, positive outside
  /// (exact inside; outside it is the largest face-plane distance, a lower bound).
  double plane_distance(const Eigen::Vector3d& point) const;
  /// Enclosed volume, m³.
  double volume() const;
};

/// Points that span no volume (fewer than four, or all within `tolerance` of a plane).
class DegenerateHullError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Convex hull of `points` (incremental algorithm; deterministic for a given input order).
/// Points within `tolerance` (m) of a face plane count as on it and do not become vertices;
/// a negative tolerance means 1e-9 of the points' bounding-box diagonal.
/// Throws DegenerateHullError when the points span no volume.
ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points, double tolerance = -1.0);

/// The convex hull of `mesh`'s vertices as a mesh, its source named "<source> (convex hull)".
/// Throws DegenerateHullError as convex_hull does.
TriangleMesh convex_hull_mesh(const TriangleMesh& mesh);

}  // namespace nsq::collision
