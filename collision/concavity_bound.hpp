#pragma once
// How far convex parts reach beyond the solid they stand for: a certified upper bound of the
// distance from the boundary of their union to the solid, by branch and bound over the parts'
// faces. It is what `distance to the parts` falls short of `distance to the solid` by at most,
// for a body outside the parts: the point of the parts nearest to the body lies on that
// boundary and outside the solid, so the solid is at most this much farther away.

#include <vector>

#include "collision/convex_hull.hpp"
#include "collision/surface_distance.hpp"

namespace nsq::collision {

struct ConcavityBoundOptions {
  /// m: the bound is at most this much above the largest distance actually found.
  double tolerance = 3e-4;
  /// Distance evaluations before giving up refining; the bound stays certified (it is the
  /// largest upper bound still open), only looser.
  int max_evaluations = 40000;
};

struct ConcavityBound {
  double bound = 0.0;    ///< m: no boundary point of the parts' union is farther from the solid
  double largest = 0.0;  ///< m: the largest distance found at a sample (bound − largest ≤ slack)
  int evaluations = 0;   ///< distance evaluations made
};

/// The bound for `parts` (convex hulls in the solid's frame) against the solid `solid` bounds.
/// The distance to the solid is 1-Lipschitz, so over a triangle it is at most its value at the
/// centroid plus the centroid's distance to the farthest corner; triangles whose upper bound
/// exceeds the best value found are split in four until the bound is within `tolerance`.
/// Triangles strictly inside another part are not on the union's boundary and are skipped.
ConcavityBound concavity_bound(const std::vector<ConvexHull>& parts, const SurfaceDistance& solid,
                               const ConcavityBoundOptions& options = {});

}  // namespace nsq::collision
