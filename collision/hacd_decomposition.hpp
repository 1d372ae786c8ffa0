#pragma once
// Approximate convex decomposition by Bullet's HACD (Mamou & Ghorbel, "A simple and efficient
// approach for 3D mesh approximate convex decomposition", ICIP 2009): the triangles' dual graph
// is simplified by merging neighbouring clusters while the merged cluster's concavity stays
// below a limit; each cluster's vertices give one convex part.

#include "collision/convex_decomposition.hpp"

namespace nsq::collision {

struct HacdOptions {
  double max_concavity = 3e-3;    ///< m: HACD's concavity limit for merging two clusters
  int min_clusters = 1;           ///< HACD does not merge below this many clusters
  double compacity_weight = 0.1;  ///< HACD's alpha (favours compact clusters)
};

/// Decomposes `mesh` with HACD. The parts are the convex hulls of the clusters' vertices, so
/// their union covers every triangle. `concavity` of the result is HACD's own limit (its
/// measure is sampled along vertex normals, not a bound). Throws DegenerateHullError when the
/// mesh spans no volume.
ConvexDecomposition hacd_decomposition(const TriangleMesh& mesh, const HacdOptions& options = {});

}  // namespace nsq::collision
