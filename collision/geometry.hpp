#pragma once
// The collision geometry of one rigid body (a robot link's collision element, an obstacle) and
// the signed distance between two bodies with their witness points. FCL stays inside
// geometry.cpp: this header speaks Eigen and our own structs.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>

#include "collision/mesh.hpp"
#include "collision/mesh_preparation.hpp"

namespace nsq::collision {

/// What a body is made of, in the body's own frame.
struct Shape {
  enum class Kind { kSphere, kBox, kCylinder, kCapsule, kMesh };
  Kind kind = Kind::kSphere;
  double radius = 0.0;  ///< kSphere, kCylinder, kCapsule: m
  /// kCylinder: full length; kCapsule: distance between the hemisphere centres; along z, m
  double length = 0.0;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< kBox: full edge lengths, m
  TriangleMesh mesh;  ///< kMesh: a closed, outward-wound mesh (as load_mesh returns), m

  /// A sphere of `radius` m centred at the origin.
  static Shape sphere(double radius);
  /// A box with full edge lengths `size` m, centred, axis-aligned.
  static Shape box(const Eigen::Vector3d& size);
  /// A cylinder of `radius` m and full `length` m along z, centred.
  static Shape cylinder(double radius, double length);
  /// A capsule: the points within `radius` m of the segment z ∈ [−length/2, length/2].
  static Shape capsule(double radius, double length);
  /// A triangle mesh (convex or not).
  static Shape from_mesh(TriangleMesh mesh);
};

/// How a non-convex mesh becomes FCL geometry. Measured on this machine (Release, one core,
/// tests/bench: the link-4 capsule mesh 5 cm from the obstacle): a BVH (fcl::BVHModel<OBBRSS>
/// through fcl::distance) costs 29 µs a pair for the L-bracket and 31 µs for the torus, and
/// when penetrating gives a depth but no witness points on the surfaces; the convex
/// decomposition costs 1.1 µs (bracket, 2 exact parts) and 3.8 µs (torus, 65 parts within
/// 1 mm) with exact signed distance per part. The decomposition is the default; the BVH is
/// there for comparison and for meshes that decompose badly.
enum class NonConvexMesh { kConvexDecomposition, kBvh };

struct GeometryOptions {
  NonConvexMesh non_convex = NonConvexMesh::kConvexDecomposition;
  /// How a mesh becomes convex parts (convexity test, decomposer, simplification, cache).
  PreparationOptions preparation;
};

struct SignedDistance;
struct DistanceOptions;

/// A body's collision geometry in its own frame: FCL primitives for spheres, boxes, cylinders
/// and capsules; an fcl::Convex for a convex mesh (its hull) and for each part of a decomposed
/// non-convex mesh; or an fcl::BVHModel. Immutable after construction, so one Geometry serves
/// many queries and threads.
class Geometry {
 public:
  /// Builds the geometry. Throws MeshError naming the mesh's source when a mesh spans no
  /// volume, and std::invalid_argument for a primitive with non-positive or non-finite sizes.
  explicit Geometry(const Shape& shape, const GeometryOptions& options = {});
  ~Geometry();
  Geometry(Geometry&&) noexcept;
  Geometry& operator=(Geometry&&) noexcept;

  /// Number of convex parts (1 for a primitive or a convex mesh; 1 for a BVH).
  int part_count() const;
  /// True for a primitive and for a mesh classified convex.
  bool convex() const;
  /// m: how far the parts may reach beyond the mesh (PreparedMesh::concavity_bound; 0 for a
  /// primitive or a BVH).
  double concavity() const;
  /// The mesh's preparation (null for a primitive or a BVH).
  const PreparedMesh* preparation() const;
  /// Axis-aligned bounds in the body frame, m.
  Eigen::AlignedBox3d bounds() const;
  /// A short human-readable description, e.g. "convex mesh (642 vertices)".
  std::string description() const;

 private:
  friend SignedDistance signed_distance(const Geometry&, const Eigen::Isometry3d&, const Geometry&,
                                        const Eigen::Isometry3d&, const DistanceOptions&);
  friend double distance_lower_bound(const Geometry&, const Eigen::Isometry3d&, const Geometry&,
                                     const Eigen::Isometry3d&);
  struct Impl;  // FCL objects, defined in geometry.cpp
  std::unique_ptr<Impl> impl_;
};

/// Signed distance between bodies A and B and its witness points (Drake's SignedDistancePair).
struct SignedDistance {
  enum class Status {
    kComputed,      ///< distance and witness points are exact up to the GJK tolerance
    kBeyondCutoff,  ///< the distance is larger than the cutoff (not computed further)
    /// FCL's EPA failed (it does at near-touching contact): distance 0, witness points and
    /// normal approximate (between the parts' centres)
    kDegenerate,
  };
  Status status = Status::kBeyondCutoff;
  double distance = std::numeric_limits<double>::infinity();  ///< m, < 0 interpenetrating
  Eigen::Vector3d p_A_W = Eigen::Vector3d::Zero();  ///< witness point on A, world frame, m
  Eigen::Vector3d p_B_W = Eigen::Vector3d::Zero();  ///< witness point on B, world frame, m
  /// Unit normal from B to A: the direction in which moving A increases the distance. Equal
  /// to (p_A_W − p_B_W) / distance whenever distance ≠ 0.
  Eigen::Vector3d nhat_BA_W = Eigen::Vector3d::UnitZ();
};

struct DistanceOptions {
  /// m: distances beyond this are not computed (kBeyondCutoff): part pairs whose bounding
  /// volumes are farther apart are skipped, and GJK stops once it proves a pair farther.
  double cutoff = std::numeric_limits<double>::infinity();
  /// m: GJK stops when an iteration improves the distance by less (FCL's distance_tolerance;
  /// also EPA's). Polytopes, points and segments converge exactly; a cylinder's curved side
  /// converges to about this in distance.
  double tolerance = 1e-9;
  int max_iterations = 1000;  ///< GJK iterations
  /// Route every pair through fcl::distance with a DistanceRequest asking for signed distance
  /// and nearest points (GST_LIBCCD). The reference path: allocates, and its support function
  /// for fcl::Convex allocates on every call. BVH geometry always takes this path.
  bool use_fcl_distance = false;
  /// Evaluate every part pair, with none skipped by a bound: the reference the pruned search
  /// (the default) is tested against; the distance is the same.
  bool every_part_pair = false;
};

/// Signed distance between A at pose X_WA and B at pose X_WB (body frames in the world), with
/// witness points in the world frame: the minimum over all part pairs. Spheres and capsules
/// enter GJK as their core point or segment and their radius is subtracted afterwards (exact,
/// as Bullet's margins). Allocation-free unless BVH geometry or use_fcl_distance is involved,
/// or FCL's EPA runs (penetration of polytopes). Interpenetration depth of a decomposed body
/// is that of its deepest-penetrated part (a lower bound of the true depth).
SignedDistance signed_distance(const Geometry& a, const Eigen::Isometry3d& X_WA, const Geometry& b,
                               const Eigen::Isometry3d& X_WB, const DistanceOptions& options = {});

/// A lower bound of the distance between A and B from bounding spheres and boxes, m.
double distance_lower_bound(const Geometry& a, const Eigen::Isometry3d& X_WA, const Geometry& b,
                            const Eigen::Isometry3d& X_WB);

}  // namespace nsq::collision
