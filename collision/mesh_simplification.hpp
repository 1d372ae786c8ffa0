#pragma once
// Fewer triangles for a large mesh before it is decomposed: edge collapses under quadric error
// (meshoptimizer's meshopt_simplify, after Garland & Heckbert 1997), stopped at a triangle
// budget or an error limit, and the result's distance to the original measured exactly.

#include "collision/mesh.hpp"

namespace nsq::collision {

struct SimplificationOptions {
  int target_triangles = 1500;  ///< stop collapsing at this many triangles
  double max_error = 1e-3;      ///< m: and never move the surface by more than this (estimate)
};

struct SimplifiedMesh {
  TriangleMesh mesh;  ///< the simplified mesh (its source names the original and says so)
  /// m: the largest distance from a vertex of either mesh to the other mesh's surface
  /// (measured with SurfaceDistance, both ways).
  double error = 0.0;
};

/// Simplifies `mesh` (topology kept: meshopt_simplify only collapses edges that keep the
/// surface manifold) and measures the error. A mesh at or below the budget comes back as is.
SimplifiedMesh simplify_mesh(const TriangleMesh& mesh, const SimplificationOptions& options = {});

}  // namespace nsq::collision
