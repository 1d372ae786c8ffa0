#include "collision/convex_decomposition.hpp"

#include "collision/surface_distance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace nsq::collision {
namespace {

// A convex polygon of the mesh's surface (a triangle, possibly clipped by cutting planes).
struct Polygon {
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d normal;  // outward unit normal of the original triangle
};

struct Plane {
  Eigen::Vector3d normal;
  double offset = 0.0;
};

// A piece of the solid: the solid ∩ the half-spaces n·x ≤ offset of its cuts, known by its share
// of the surface. The cut faces are not stored. Their corners are either corners of the clipped
// polygons or points where three cut planes meet inside the solid, and the hull of those points
// is the hull of the piece.
struct Piece {
  std::vector<Polygon> polygons;
  std::vector<Plane> cuts;
  ConvexHull hull;
  double concavity = 0.0;
  std::vector<int> deepest;  // polygons holding the deepest samples, deepest first
  bool final = false;        // no candidate plane splits it
};

// Lexicographic order, so that an edge shared by two polygons is cut at the same point.
bool less(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

double polygon_area(const Polygon& polygon) {
  Eigen::Vector3d twice = Eigen::Vector3d::Zero();
  for (size_t i = 1; i + 1 < polygon.points.size(); ++i) {
    twice +=
        (polygon.points[i] - polygon.points[0]).cross(polygon.points[i + 1] - polygon.points[0]);
  }
  return 0.5 * twice.norm();
}

class Decomposer {
 public:
  Decomposer(const TriangleMesh& mesh, const DecompositionOptions& options)
      : mesh_(mesh), options_(options), surface_(mesh) {
    const double diagonal = (mesh.max_corner() - mesh.min_corner()).norm();
    eps_ = 1e-9 * diagonal;
    // A corner of three cut planes that lies on the surface is already a polygon point, up to
    // rounding (nanometres); such near-duplicates would make sliver triangles in the hull.
    weld_ = 1e-7 * diagonal;
    min_area_ = 1e-14 * diagonal * diagonal;
  }

  // Splits `polygon` by `plane` into the parts behind (n·x ≤ d) and in front of it.
  void split(const Polygon& polygon, const Plane& plane, std::vector<Polygon>& below,
             std::vector<Polygon>& above) const {
    const size_t n = polygon.points.size();
    side_.resize(n);
    bool any_below = false, any_above = false;
    for (size_t i = 0; i < n; ++i) {
      side_[i] = plane.normal.dot(polygon.points[i]) - plane.offset;
      any_below |= side_[i] < -eps_;
      any_above |= side_[i] > eps_;
    }
    if (!any_below && !any_above) {
      // In the plane: it bounds the solid on the side it faces away from.
      (polygon.normal.dot(plane.normal) > 0 ? below : above).push_back(polygon);
      return;
    }
    if (!any_above) return below.push_back(polygon);
    if (!any_below) return above.push_back(polygon);
    Polygon lower{{}, polygon.normal}, upper{{}, polygon.normal};
    for (size_t i = 0; i < n; ++i) {
      const size_t j = (i + 1) % n;
      const Eigen::Vector3d& p = polygon.points[i];
      if (side_[i] <= eps_) lower.points.push_back(p);
      if (side_[i] >= -eps_) upper.points.push_back(p);
      if ((side_[i] < -eps_ && side_[j] > eps_) || (side_[i] > eps_ && side_[j] < -eps_)) {
        Eigen::Vector3d a = p, b = polygon.points[j];
        double sa = side_[i], sb = side_[j];
        if (less(b, a)) std::swap(a, b), std::swap(sa, sb);
        const Eigen::Vector3d x = a + (b - a) * (sa / (sa - sb));
        lower.points.push_back(x);
        upper.points.push_back(x);
      }
    }
    if (lower.points.size() >= 3 && polygon_area(lower) > min_area_) below.push_back(lower);
    if (upper.points.size() >= 3 && polygon_area(upper) > min_area_) above.push_back(upper);
  }

  // Points where three of the piece's cut planes meet inside the piece.
  void add_cut_corners(const Piece& piece) const {
    const int n = static_cast<int>(piece.cuts.size());
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        for (int k = j + 1; k < n; ++k) {
          Eigen::Matrix3d a;
          a << piece.cuts[i].normal.transpose(), piece.cuts[j].normal.transpose(),
              piece.cuts[k].normal.transpose();
          if (std::abs(a.determinant()) < 1e-9) continue;
          const Eigen::Vector3d x = a.partialPivLu().solve(
              Eigen::Vector3d(piece.cuts[i].offset, piece.cuts[j].offset, piece.cuts[k].offset));
          bool inside = true;
          for (const Plane& cut : piece.cuts)
            inside = inside && cut.normal.dot(x) - cut.offset <= eps_;
          if (!inside || !surface_.inside(x)) continue;
          points_.push_back(x);
        }
      }
    }
  }

  // Hull and concavity of a piece; false when the piece spans no volume.
  bool evaluate(Piece& piece) const {
    points_.clear();
    for (const Polygon& polygon : piece.polygons)
      points_.insert(points_.end(), polygon.points.begin(), polygon.points.end());
    add_cut_corners(piece);
    // Weld points closer than weld_ (cut points of neighbouring polygons, corners on the
    // surface): sorted by x, a point only has to be compared with those just after it.
    std::sort(points_.begin(), points_.end(), less);
    welded_.clear();
    for (size_t i = 0; i < points_.size(); ++i) {
      bool duplicate = false;
      for (size_t j = welded_.size(); j-- > 0 && points_[i].x() - welded_[j].x() < weld_;) {
        if ((points_[i] - welded_[j]).squaredNorm() < weld_ * weld_) {
          duplicate = true;
          break;
        }
      }
      if (!duplicate) welded_.push_back(points_[i]);
    }
    points_.swap(welded_);
    try {
      piece.hull = convex_hull(points_, eps_);
    } catch (const DegenerateHullError&) {
      return false;
    }
    const int faces = static_cast<int>(piece.hull.triangles.size());
    normals_.resize(faces);
    offsets_.resize(faces);
    for (int f = 0; f < faces; ++f) {
      normals_[f] = piece.hull.normal(f);
      offsets_[f] = piece.hull.offset(f);
    }
    // Depth of a surface sample p with outward normal n below the hull: how far p is from the
    // hull's boundary along n (HACD's concavity). It is 0 on a convex piece, and it sees a hole
    // that the hull covers, which the distance to the nearest hull face would miss next to a
    // cut. Only the deepest samples matter, so a sample stops once it is shallower than those.
    constexpr size_t kCandidates = 4;
    std::vector<std::pair<double, int>> ranked;
    const auto depth_of = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double floor) {
      double depth = std::numeric_limits<double>::infinity();
      for (int f = 0; f < faces && depth > floor; ++f) {
        const double along = normals_[f].dot(n);
        if (along > 1e-12) depth = std::min(depth, (offsets_[f] - normals_[f].dot(p)) / along);
      }
      return std::isfinite(depth) ? std::max(depth, 0.0) : 0.0;
    };
    for (int k = 0; k < static_cast<int>(piece.polygons.size()); ++k) {
      const Polygon& polygon = piece.polygons[k];
      const double floor = ranked.size() < kCandidates ? eps_ : ranked.back().first;
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      double deepest = 0.0;
      for (const Eigen::Vector3d& p : polygon.points) {
        centroid += p;
        deepest = std::max(deepest, depth_of(p, polygon.normal, std::max(floor, deepest)));
      }
      centroid /= static_cast<double>(polygon.points.size());
      deepest = std::max(deepest, depth_of(centroid, polygon.normal, std::max(floor, deepest)));
      if (deepest > floor) {
        ranked.emplace_back(deepest, k);
        std::sort(ranked.begin(), ranked.end(), std::greater<>());
        if (ranked.size() > kCandidates) ranked.pop_back();
      }
    }
    piece.deepest.clear();
    for (const auto& [depth, k] : ranked)
      piece.deepest.push_back(k);
    piece.concavity = ranked.empty() ? 0.0 : ranked.front().first;
    return true;
  }

  // Cuts `piece` by the best candidate plane; false when no candidate splits it.
  bool cut(const Piece& piece, Piece& below, Piece& above) const {
    std::vector<Plane> candidates;
    for (int k : piece.deepest) {
      const Polygon& polygon = piece.polygons[k];
      candidates.push_back({polygon.normal, polygon.normal.dot(polygon.points[0])});
    }
    Eigen::Vector3d lo = piece.hull.vertices[0], hi = lo;
    for (const Eigen::Vector3d& v : piece.hull.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d n = Eigen::Vector3d::Unit(axis);
      candidates.push_back({n, centre[axis]});
    }
    double best = std::numeric_limits<double>::infinity();
    for (const Plane& plane : candidates) {
      Piece a, b;
      for (const Polygon& polygon : piece.polygons)
        split(polygon, plane, a.polygons, b.polygons);
      a.cuts = piece.cuts;
      a.cuts.push_back(plane);
      b.cuts = piece.cuts;
      b.cuts.push_back({-plane.normal, -plane.offset});
      // A side without surface lies wholly inside the solid (or is empty). It is left out:
      // that changes no distance from outside, since the parts still cover the whole
      // surface, and such a cut only counts if it makes the other side better.
      if (a.polygons.empty() && b.polygons.empty()) continue;
      if (!a.polygons.empty() && !evaluate(a)) continue;
      if (!b.polygons.empty() && !evaluate(b)) continue;
      const bool one_sided = a.polygons.empty() || b.polygons.empty();
      const double score =
          (a.polygons.empty() ? 0.0 : a.concavity) + (b.polygons.empty() ? 0.0 : b.concavity);
      if (one_sided && score >= piece.concavity - eps_) continue;
      if (score < best - eps_) {
        best = score;
        below = std::move(a);
        above = std::move(b);
      }
    }
    return std::isfinite(best);
  }

  ConvexDecomposition run(const TriangleMesh& mesh) {
    Piece root;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      Polygon polygon{{mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]}, {}};
      polygon.normal = (polygon.points[1] - polygon.points[0])
                           .cross(polygon.points[2] - polygon.points[0])
                           .normalized();
      root.polygons.push_back(std::move(polygon));
    }
    if (!evaluate(root)) throw DegenerateHullError(mesh.source + ": the mesh spans no volume");
    std::vector<Piece> pieces;
    pieces.push_back(std::move(root));
    // Split the deepest piece first, so that a part budget goes where the error is.
    // One-sided cuts do not add a piece, so the loop is also bounded in rounds.
    for (int round = 0;
         static_cast<int>(pieces.size()) < options_.max_parts && round < 8 * options_.max_parts;
         ++round) {
      int worst = -1;
      for (int i = 0; i < static_cast<int>(pieces.size()); ++i) {
        if (pieces[i].final || pieces[i].concavity <= options_.max_concavity) continue;
        if (worst < 0 || pieces[i].concavity > pieces[worst].concavity) worst = i;
      }
      if (worst < 0) break;
      Piece below, above;
      if (!cut(pieces[worst], below, above)) {
        pieces[worst].final = true;
        continue;
      }
      if (below.polygons.empty()) {
        pieces[worst] = std::move(above);
      } else {
        pieces[worst] = std::move(below);
        if (!above.polygons.empty()) pieces.push_back(std::move(above));
      }
    }
    ConvexDecomposition result;
    for (Piece& piece : pieces) {
      result.concavity = std::max(result.concavity, piece.concavity);
      result.parts.push_back(std::move(piece.hull));
    }
    return result;
  }

 private:
  const TriangleMesh& mesh_;
  DecompositionOptions options_;
  SurfaceDistance surface_;  // inside test of cut corners (ray parity)
  double eps_ = 0.0;
  double weld_ = 0.0;
  double min_area_ = 0.0;
  mutable std::vector<double> side_;
  mutable std::vector<Eigen::Vector3d> points_;
  mutable std::vector<Eigen::Vector3d> welded_;
  mutable std::vector<Eigen::Vector3d> normals_;
  mutable std::vector<double> offsets_;
};

}  // namespace

ConvexDecomposition convex_decomposition(const TriangleMesh& mesh,
                                         const DecompositionOptions& options) {
  return Decomposer(mesh, options).run(mesh);
}

}  // namespace nsq::collision
