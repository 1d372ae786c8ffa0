#include "collision/capsule_fit.hpp"

#include <algorithm>
#include <cmath>

namespace nsq::collision {
namespace {

// The capsule along `axis` through the bounds' centre that encloses the vertices tightest:
// radius the largest distance from the axis, half-length the axial half-extent less it.
std::optional<CapsuleFit> candidate(const TriangleMesh& mesh, int axis,
                                    const CapsuleFitOptions& options) {
  const Eigen::Vector3d centre = 0.5 * (mesh.min_corner() + mesh.max_corner());
  double radius = 0.0, extent = 0.0;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    Eigen::Vector3d u = v - centre;
    extent = std::max(extent, std::abs(u[axis]));
    u[axis] = 0.0;
    radius = std::max(radius, u.norm());
  }
  const double half = extent - radius;
  if (!(radius > 0.0) || half < -options.surface_tolerance * extent) return std::nullopt;
  CapsuleFit fit;
  fit.radius = radius;
  fit.length = 2.0 * std::max(half, 0.0);
  // Every vertex on the surface: at distance `radius` from the core segment.
  for (const Eigen::Vector3d& v : mesh.vertices) {
    Eigen::Vector3d u = v - centre;
    u[axis] = std::max(std::abs(u[axis]) - 0.5 * fit.length, 0.0);
    if (std::abs(u.norm() - radius) > options.surface_tolerance * extent) return std::nullopt;
  }
  // The capsule frame: z along the axis (x, y, z → a rotation taking z there).
  fit.pose.translation() = centre;
  if (axis == 0)
    fit.pose.linear() = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()).matrix();
  if (axis == 1)
    fit.pose.linear() = Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitX()).matrix();
  return fit;
}

// The largest difference between the capsule's and the vertices' support functions over a
// Fibonacci sphere of directions (Hausdorff distance of two convex bodies, sampled).
double support_gap(const TriangleMesh& mesh, const CapsuleFit& fit, int directions) {
  const Eigen::Vector3d centre = fit.pose.translation();
  const Eigen::Vector3d axis = fit.pose.linear().col(2);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  double gap = 0.0;
  for (int k = 0; k < directions; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / directions;
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d d(s * std::cos(golden * k), s * std::sin(golden * k), z);
    double hull = -INFINITY;
    for (const Eigen::Vector3d& v : mesh.vertices)
      hull = std::max(hull, d.dot(v - centre));
    const double capsule = 0.5 * fit.length * std::abs(d.dot(axis)) + fit.radius;
    gap = std::max(gap, capsule - hull);
  }
  return gap;
}

}  // namespace

std::optional<CapsuleFit> fit_capsule(const TriangleMesh& mesh, const CapsuleFitOptions& options) {
  if (mesh.vertices.size() < 4) return std::nullopt;
  std::optional<CapsuleFit> best;
  for (int axis = 2; axis >= 0; --axis) {  // z first: the axis the shipped meshes use
    std::optional<CapsuleFit> fit = candidate(mesh, axis, options);
    if (!fit) continue;
    fit->gap = support_gap(mesh, *fit, options.directions);
    if (fit->gap > options.max_gap * fit->radius) continue;
    if (!best || fit->gap < best->gap) best = fit;
  }
  return best;
}

}  // namespace nsq::collision
