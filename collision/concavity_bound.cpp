#include "collision/concavity_bound.hpp"

#include <algorithm>
#include <array>
#include <queue>

namespace nsq::collision {
namespace {

struct Candidate {
  std::array<Eigen::Vector3d, 3> corners;
  int part = 0;
  double value = 0.0;  // distance to the solid at the centroid, m
  double upper = 0.0;  // value + radius: no point of the triangle is farther from the solid
};

struct ByUpper {
  bool operator()(const Candidate& x, const Candidate& y) const { return x.upper < y.upper; }
};

// Face planes of every part, for the strict-containment test.
struct PartPlanes {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  Eigen::AlignedBox3d box;
};

bool strictly_inside(const PartPlanes& part, const Eigen::Vector3d& p, double margin) {
  if (!part.box.contains(p)) return false;
  for (size_t f = 0; f < part.normals.size(); ++f)
    if (part.normals[f].dot(p) - part.offsets[f] > -margin) return false;
  return true;
}

}  // namespace

ConcavityBound concavity_bound(const std::vector<ConvexHull>& parts, const SurfaceDistance& solid,
                               const ConcavityBoundOptions& options) {
  std::vector<PartPlanes> planes(parts.size());
  Eigen::AlignedBox3d all;
  for (size_t i = 0; i < parts.size(); ++i) {
    for (int f = 0; f < static_cast<int>(parts[i].triangles.size()); ++f) {
      planes[i].normals.push_back(parts[i].normal(f));
      planes[i].offsets.push_back(parts[i].offset(f));
    }
    for (const Eigen::Vector3d& v : parts[i].vertices)
      planes[i].box.extend(v);
    all.extend(planes[i].box);
  }
  const double margin = 1e-9 * all.diagonal().norm();

  ConcavityBound result;
  std::priority_queue<Candidate, std::vector<Candidate>, ByUpper> open;
  const auto push = [&](const std::array<Eigen::Vector3d, 3>& corners, int part) {
    for (int j = 0; j < static_cast<int>(parts.size()); ++j) {
      if (j != part && strictly_inside(planes[j], corners[0], margin) &&
          strictly_inside(planes[j], corners[1], margin) &&
          strictly_inside(planes[j], corners[2], margin))
        return;  // inside part j (convex): not on the union's boundary
    }
    Candidate c{corners, part, 0.0, 0.0};
    const Eigen::Vector3d centroid = (corners[0] + corners[1] + corners[2]) / 3.0;
    const SurfaceDistance::Nearest nearest = solid.nearest(centroid);
    // Signed distance to the surface at the centroid (negative inside): it is 1-Lipschitz too,
    // so a triangle deep inside the solid is closed at once.
    const double signed_value = solid.inside(centroid) ? -nearest.distance : nearest.distance;
    c.value = std::max(signed_value, 0.0);
    // Two upper bounds of the distance to the solid over the triangle: the value at the centroid
    // plus the farthest corner's distance (1-Lipschitz), and the largest corner distance to the
    // mesh triangle nearest the centroid (the distance to a triangle, a convex subset of the
    // solid, is convex, so its maximum over our triangle is at a corner).
    double radius = 0.0, to_triangle = 0.0;
    for (const Eigen::Vector3d& p : corners) {
      radius = std::max(radius, (p - centroid).norm());
      to_triangle = std::max(to_triangle, solid.distance_to_triangle(p, nearest.triangle));
    }
    c.upper = std::max(0.0, std::min(signed_value + radius, to_triangle));
    ++result.evaluations;
    result.largest = std::max(result.largest, c.value);
    open.push(c);
  };
  for (int i = 0; i < static_cast<int>(parts.size()); ++i) {
    for (const Eigen::Vector3i& t : parts[i].triangles)
      push({parts[i].vertices[t[0]], parts[i].vertices[t[1]], parts[i].vertices[t[2]]}, i);
  }
  while (!open.empty() && open.top().upper > result.largest + options.tolerance &&
         result.evaluations < options.max_evaluations) {
    const Candidate c = open.top();
    open.pop();
    const std::array<Eigen::Vector3d, 3>& p = c.corners;
    const Eigen::Vector3d ab = 0.5 * (p[0] + p[1]), bc = 0.5 * (p[1] + p[2]),
                          ca = 0.5 * (p[2] + p[0]);
    push({p[0], ab, ca}, c.part);
    push({ab, p[1], bc}, c.part);
    push({ca, bc, p[2]}, c.part);
    push({ab, bc, ca}, c.part);
  }
  // The largest upper bound still open (or the largest value, if every triangle is closed).
  result.bound = open.empty() ? result.largest : std::max(result.largest, open.top().upper);
  return result;
}

}  // namespace nsq::collision
