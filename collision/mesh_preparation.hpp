#pragma once
// What a mesh becomes before it is used for distances: its convex hull, or a set of convex
// parts (after simplification, for large meshes), with a certified bound of how far the parts
// reach beyond the mesh. Preparing is start-up work (milliseconds to a second), so results are
// kept per process (one preparation per mesh and settings, however many runs use it) and on
// disk (PreparationOptions::cache_directory), keyed by the mesh's content and the settings.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "collision/concavity_bound.hpp"
#include "collision/convex_decomposition.hpp"
#include "collision/hacd_decomposition.hpp"
#include "collision/mesh_simplification.hpp"

namespace nsq::collision {

/// Which decomposition a non-convex mesh gets (README, "Obstacle meshes": measured against
/// each other on the shipped and generated meshes).
enum class Decomposer { kPlaneCut, kHacd };

struct PreparationOptions {
  /// A mesh is convex when is_convex(mesh, convexity_tolerance) holds.
  double convexity_tolerance = kConvexityTolerance;
  Decomposer decomposer = Decomposer::kPlaneCut;
  DecompositionOptions plane_cut{3e-3, 64};  ///< for Decomposer::kPlaneCut (m, parts)
  HacdOptions hacd;                          ///< for Decomposer::kHacd
  /// Meshes with more triangles than this are simplified before they are decomposed.
  int simplify_above = 2500;
  SimplificationOptions simplification;
  ConcavityBoundOptions bound;
  /// Read and write the disk cache (the process-wide memory cache is always used).
  bool disk_cache = true;
};

/// A prepared mesh. Immutable; shared by every Geometry built from the same mesh and settings.
struct PreparedMesh {
  enum class Kind { kConvex, kDecomposed };
  Kind kind = Kind::kConvex;
  bool simplified = false;  ///< the parts were made from a simplified copy of the mesh
  /// The mesh the parts describe, for the physics engine: the simplified copy, or the mesh.
  TriangleMesh mesh;
  std::vector<ConvexHull> parts;  ///< one hull for a convex mesh; in the mesh's frame, m
  /// m, one per part: part i is parts[i] grown by margins[i] (a rounded hull). Zero unless the
  /// parts were made from a simplified copy: then it is the smallest growth with which the
  /// parts cover every triangle of the original mesh.
  std::vector<double> margins;
  /// m: no point of the parts' union's boundary is farther than this from the original mesh's
  /// solid (concavity_bound), so a distance to the parts falls short of the distance to the
  /// mesh by at most this much (for a body outside the parts). For a convex mesh, its
  /// convexity_defect.
  double concavity_bound = 0.0;
  /// m: SimplifiedMesh::error (0 when not simplified). The grown parts cover every triangle of
  /// the original mesh all the same (margins), and concavity_bound includes the growth.
  double simplification_error = 0.0;
  int source_triangles = 0;   ///< triangles of the original mesh
  double seconds = 0.0;       ///< s: time the preparation took when it was computed
  std::string decomposer;     ///< "plane_cut", "hacd", or "" for a convex mesh
  std::string key;            ///< the cache key: content hash and settings, in hex
  std::string origin;         ///< "computed" or "disk cache", for this process
  double load_seconds = 0.0;  ///< s: time to obtain it in this process (preparation or reading)

  /// "convex", "decomposed", or "simplified" (simplified, then convex or decomposed).
  std::string kind_name() const;
};

/// The cache folder: $NSQ_CACHE_DIR if set (empty or "off" switches the disk cache off), else
/// $XDG_CACHE_HOME/nsq, else $HOME/.cache/nsq; empty when there is none.
std::filesystem::path cache_directory();

/// The prepared form of `mesh`: from this process's memory, else from the disk cache, else
/// computed (and then written to the cache: a temporary file renamed into place, so that
/// concurrent processes never see a partial file). Thread-safe. Throws MeshError naming the
/// mesh's source when it spans no volume.
std::shared_ptr<const PreparedMesh> prepare_mesh(const TriangleMesh& mesh,
                                                 const PreparationOptions& options = {});

/// The same, always computed, touching no cache.
PreparedMesh prepare_mesh_uncached(const TriangleMesh& mesh,
                                   const PreparationOptions& options = {});

/// The cache key of `mesh` under `options`: a hash of the vertices and triangles (exact bits)
/// and of every setting, as hex.
std::string preparation_key(const TriangleMesh& mesh, const PreparationOptions& options);

/// Writes `prepared` to `file`: a temporary file in the same folder, renamed over `file`.
void write_prepared(const PreparedMesh& prepared, const std::filesystem::path& file);
/// Reads a cache file; false (and `out` untouched) when it is missing, truncated, corrupt or
/// holds another key.
bool read_prepared(const std::filesystem::path& file, const std::string& key, PreparedMesh& out);

}  // namespace nsq::collision
