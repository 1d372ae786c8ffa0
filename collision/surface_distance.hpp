#pragma once
// Exact distance from points to a triangle mesh and inside/outside classification, through a
// bounding-box tree over the triangles: what the concavity bound of a decomposition and the
// error of a simplification are measured with.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "collision/mesh.hpp"

namespace nsq::collision {

/// A triangle mesh prepared for point queries. Immutable after construction; keeps a copy of
/// the vertices and triangles it needs.
class SurfaceDistance {
 public:
  /// Builds the tree (median splits, a few triangles per leaf). `mesh` needs at least one
  /// triangle.
  explicit SurfaceDistance(const TriangleMesh& mesh);

  /// Distance from `point` to the nearest point of any triangle, m (unsigned).
  double distance(const Eigen::Vector3d& point) const { return nearest(point).distance; }
  /// The nearest triangle (its index in the mesh) and its distance, m.
  struct Nearest {
    double distance = 0.0;
    int triangle = -1;
  };
  Nearest nearest(const Eigen::Vector3d& point) const;
  /// Distance from `point` to triangle `triangle` of the mesh, m.
  double distance_to_triangle(const Eigen::Vector3d& point, int triangle) const;
  /// True when `point` lies inside the solid the (closed) mesh bounds: the majority of three
  /// rays in fixed, unrelated directions cross the surface an odd number of times.
  bool inside(const Eigen::Vector3d& point) const;
  /// Distance from `point` to the solid, m: 0 inside, distance() outside.
  double distance_to_solid(const Eigen::Vector3d& point) const;

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int first = 0;  // leaf: first triangle in order_; inner: index of the left child
    int count = 0;  // leaf: number of triangles; 0 for an inner node (right child = first + 1)
  };
  void build(int index, int begin, int end, int depth);
  int crossings(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  std::vector<Eigen::Vector3d> a_, b_, c_;  // triangle corners, in tree order
  std::vector<Node> nodes_;
  std::vector<int> order_;     // tree position → the mesh's triangle index
  std::vector<int> position_;  // the mesh's triangle index → tree position
  std::vector<Eigen::Vector3d> centroids_;
};

/// The point of triangle (a, b, c) nearest to `p` (Ericson, Real-Time Collision Detection,
/// §5.1.5: the Voronoi region of p among the triangle's vertices, edges and face).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace nsq::collision
