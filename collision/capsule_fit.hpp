#pragma once
// Recognising a capsule in a mesh. The robot descriptions the project ships give their links
// capsule collision geometry (PANDA.md §3.1; the iiwa's and the Gen3's) as closed capsule
// meshes, because URDF has no capsule element; an engine with a capsule primitive (Bullet's
// btCapsuleShape, MuJoCo's capsule geom) can use the capsule those meshes tessellate.

#include <Eigen/Geometry>
#include <optional>

#include "collision/mesh.hpp"

namespace nsq::collision {

/// A capsule found in a mesh: the points within `radius` of the segment of `length` along the
/// z axis of `pose`, centred at its origin.
struct CapsuleFit {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< capsule frame in the mesh frame
  double radius = 0.0;                                     ///< m
  double length = 0.0;  ///< distance between the hemisphere centres, m (0: a sphere)
  /// m: the largest gap between the capsule and the mesh's convex hull over the sampled
  /// directions (their support functions' difference; the hull lies inside the capsule).
  double gap = 0.0;
};

struct CapsuleFitOptions {
  /// Every vertex lies within this fraction of the capsule's half-extent of its surface.
  double surface_tolerance = 1e-6;
  /// The hull reaches the capsule's surface within this fraction of the radius in every
  /// sampled direction (the shipped tessellations: 1.7 %).
  double max_gap = 0.03;
  int directions = 1000;  ///< directions sampled for the gap (a Fibonacci sphere)
};

/// The capsule whose surface carries every vertex of `mesh` and whose hull the mesh's hull
/// fills to within options.max_gap, with its axis along the mesh frame's x, y or z axis; nullopt
/// when there is none. O(vertices × directions).
std::optional<CapsuleFit> fit_capsule(const TriangleMesh& mesh,
                                      const CapsuleFitOptions& options = {});

}  // namespace nsq::collision
