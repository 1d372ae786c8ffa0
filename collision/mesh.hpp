#pragma once
// Triangle meshes loaded through assimp: the one loader both FCL and Bullet geometry use, so
// that distances and contacts describe the same bodies.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace nsq::collision {

/// A mesh file that cannot be used. The message names the file and what is wrong.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An indexed triangle mesh in metres, in the frame of the file (after scaling).
struct TriangleMesh {
  std::string source;                      ///< the file it was loaded from
  std::vector<Eigen::Vector3d> vertices;   ///< m
  std::vector<Eigen::Vector3i> triangles;  ///< vertex indices, counter-clockwise seen from outside
  int dropped_degenerate = 0;              ///< zero-area triangles removed while loading
  int dropped_non_triangles = 0;           ///< point and line elements removed while loading

  /// Axis-aligned bounds of the vertices.
  Eigen::Vector3d min_corner() const;
  Eigen::Vector3d max_corner() const;
  /// Signed volume enclosed by the triangles (positive for outward winding), m³.
  double volume() const;
};

struct MeshLoadOptions {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< applied per axis to every vertex
  /// Larger files are refused before parsing (bytes): 256 MiB holds a binary STL of 5 million
  /// triangles or an OBJ of about 10⁶, so that max_triangles is the limit that speaks.
  std::uintmax_t max_file_bytes = 256ull << 20;
  /// Meshes with more triangles are refused. Up to this many load; meshes above
  /// PreparationOptions::simplify_above are simplified before they are decomposed.
  int max_triangles = 1000000;
};

/// Loads every mesh of a file assimp reads (OBJ, STL, PLY, OFF, ...; not COLLADA, refused: see
/// mesh.cpp), with node transforms applied and identical vertices joined (also those at the same
/// position). Point and line elements are dropped with the vertices only they use, counted in
/// `dropped_non_triangles` and said once on stderr. Throws MeshError naming the file when it is
/// missing, unreadable, empty, holds no triangle, has non-finite vertices, or is degenerate (no
/// triangle with area, or no extent along some axis). A file is read once per process and options
/// (again when its size or modification time changes), and what assimp reads from an OBJ, STL,
/// PLY or OFF file is kept in the disk cache (collision::cache_directory(), keyed by the file's
/// bytes, extension and assimp's version), so that later processes do not run assimp on it.
TriangleMesh load_mesh(const std::filesystem::path& path, const MeshLoadOptions& options = {});

/// How far the mesh is from bounding a convex solid, m: the largest distance by which a vertex
/// lies in front of (outside) the plane of a triangle; 0 (up to rounding) for a convex mesh.
/// Each triangle's farthest vertex is found by a walk over the vertices' convex hull, so this
/// costs O(n log n) rather than O(n²).
double convexity_defect(const TriangleMesh& mesh);

/// The relative tolerance of is_convex: assimp stores vertices in single precision, so a convex
/// mesh's coplanar or nearly coplanar faces put vertices up to ~1e-7 of its size in front of
/// their neighbours' planes.
constexpr double kConvexityTolerance = 1e-5;

/// True when every vertex lies on or behind the plane of every triangle within
/// `relative_tolerance` of the bounding-box diagonal: the mesh bounds a convex solid (for a
/// closed, outward-wound mesh such as load_mesh returns for a valid file).
bool is_convex(const TriangleMesh& mesh, double relative_tolerance = kConvexityTolerance);

}  // namespace nsq::collision
