#include "collision/surface_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace nsq::collision {
namespace {

constexpr int kLeafTriangles = 4;

double box_distance_squared(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0).squaredNorm();
}

// Slab test: does the ray origin + t·direction (t ≥ 0) meet the box?
bool ray_meets_box(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& origin,
                   const Eigen::Vector3d& inverse_direction) {
  double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis) {
    double t0 = (box.min()[axis] - origin[axis]) * inverse_direction[axis];
    double t1 = (box.max()[axis] - origin[axis]) * inverse_direction[axis];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
  }
  return t_near <= t_far;
}

// Möller–Trumbore: does the ray cross the triangle at a parameter t > 0?
bool ray_crosses_triangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return false;  // parallel to the plane
  const double inverse = 1.0 / det;
  const Eigen::Vector3d s = origin - a;
  const double u = s.dot(p) * inverse;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = direction.dot(q) * inverse;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(q) * inverse > 0.0;
}

}  // namespace

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;  // vertex a
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;  // vertex b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));  // edge ab
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;  // vertex c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));  // edge bc
  }
  const double denominator = 1.0 / (va + vb + vc);  // inside the face
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.triangles.size());
  order_.resize(n);
  centroids_.resize(n);
  a_.resize(n);
  b_.resize(n);
  c_.resize(n);
  for (int t = 0; t < n; ++t) {
    order_[t] = t;
    const Eigen::Vector3i& f = mesh.triangles[t];
    a_[t] = mesh.vertices[f[0]];
    b_[t] = mesh.vertices[f[1]];
    c_[t] = mesh.vertices[f[2]];
    centroids_[t] = (a_[t] + b_[t] + c_[t]) / 3.0;
  }
  nodes_.reserve(4 * static_cast<size_t>(n) / kLeafTriangles + 2);
  nodes_.emplace_back();
  build(0, 0, n, 0);
  // Corners in leaf order, so that a leaf's triangles are contiguous.
  std::vector<Eigen::Vector3d> a(n), b(n), c(n);
  for (int k = 0; k < n; ++k) {
    a[k] = a_[order_[k]];
    b[k] = b_[order_[k]];
    c[k] = c_[order_[k]];
  }
  a_.swap(a);
  b_.swap(b);
  c_.swap(c);
  position_.resize(n);
  for (int k = 0; k < n; ++k)
    position_[order_[k]] = k;
  centroids_ = {};
}

// Builds the subtree of order_[begin, end) into nodes_[index]: a leaf, or two children at the
// end of nodes_ split at the median centroid along the longest axis of the centroids' box.
void SurfaceDistance::build(int index, int begin, int end, int depth) {
  Eigen::AlignedBox3d box, centres;
  for (int k = begin; k < end; ++k) {
    const int t = order_[k];
    box.extend(a_[t]);
    box.extend(b_[t]);
    box.extend(c_[t]);
    centres.extend(centroids_[t]);
  }
  nodes_[index].box = box;
  if (end - begin <= kLeafTriangles || depth > 60) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return;
  }
  int axis = 0;
  centres.sizes().maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int x, int y) { return centroids_[x][axis] < centroids_[y][axis]; });
  const int left = static_cast<int>(nodes_.size());
  nodes_[index].first = left;
  nodes_[index].count = 0;
  nodes_.emplace_back();
  nodes_.emplace_back();
  build(left, begin, middle, depth + 1);
  build(left + 1, middle, end, depth + 1);
}

double SurfaceDistance::distance_to_triangle(const Eigen::Vector3d& point, int triangle) const {
  const int t = position_[triangle];
  return (closest_point_on_triangle(point, a_[t], b_[t], c_[t]) - point).norm();
}

SurfaceDistance::Nearest SurfaceDistance::nearest(const Eigen::Vector3d& point) const {
  double best = std::numeric_limits<double>::infinity();
  int best_triangle = -1;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (box_distance_squared(node.box, point) >= best) continue;
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k) {
        const double d =
            (closest_point_on_triangle(point, a_[k], b_[k], c_[k]) - point).squaredNorm();
        if (d < best) best = d, best_triangle = k;
      }
      continue;
    }
    // Nearer child last, so that it is searched first.
    const int l = node.first, r = node.first + 1;
    const bool left_first =
        box_distance_squared(nodes_[l].box, point) < box_distance_squared(nodes_[r].box, point);
    stack[top++] = left_first ? r : l;
    stack[top++] = left_first ? l : r;
  }
  return {std::sqrt(best), best_triangle < 0 ? -1 : order_[best_triangle]};
}

int SurfaceDistance::crossings(const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d inverse = direction.cwiseInverse();
  int count = 0;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!ray_meets_box(node.box, origin, inverse)) continue;
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k)
        count += ray_crosses_triangle(origin, direction, a_[k], b_[k], c_[k]) ? 1 : 0;
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.first + 1;
  }
  return count;
}

bool SurfaceDistance::inside(const Eigen::Vector3d& point) const {
  // Directions with no simple relation to the axes or to each other, so that a ray rarely
  // passes exactly through an edge of a mesh built on a grid.
  static const Eigen::Vector3d kDirections[3] = {
      Eigen::Vector3d(0.5773, 0.6412, 0.5057).normalized(),
      Eigen::Vector3d(-0.7071, 0.1234, 0.6963).normalized(),
      Eigen::Vector3d(0.2113, -0.9027, -0.3747).normalized()};
  int votes = 0;
  for (const Eigen::Vector3d& d : kDirections)
    votes += crossings(point, d) % 2;
  return votes >= 2;
}

double SurfaceDistance::distance_to_solid(const Eigen::Vector3d& point) const {
  return inside(point) ? 0.0 : distance(point);
}

}  // namespace nsq::collision
