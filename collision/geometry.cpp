#include "collision/geometry.hpp"

#include <fcl/config.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/detail/convexity_based_algorithm/gjk_libccd.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

// The fast path calls FCL 0.7's GJK/EPA entry point (fcl::detail::GJKSignedDistance, what
// fcl::distance reaches for a shape pair when a DistanceRequest asks for signed distance with
// GST_LIBCCD) with support objects kept on the stack. It relies on that function's signature
// and on FCL's libccd support objects for primitives, so it is pinned to FCL 0.7.
static_assert(FCL_MAJOR_VERSION == 0 && FCL_MINOR_VERSION == 7,
              "collision/geometry.cpp calls FCL 0.7's GJK directly; check it on other versions");

namespace nsq::collision {
namespace internal {

// One convex part of a body in the body frame. GJK sees its core (a point for a sphere, a
// segment for a capsule, else the part itself) and `margin` is added around the core.
struct Part {
  enum class Core { kPoint, kSegment, kBox, kCylinder, kConvex, kBvh };
  Core core = Core::kConvex;
  double margin = 0.0;  // m
  // kConvex: hull vertices, their neighbours (CSR: adjacency_offset[v] .. [v + 1]) and the
  // extreme vertices along −x, +x, −y, +y, −z, +z, which seed the support function's walk.
  std::vector<Eigen::Vector3d> vertices;
  std::vector<int> adjacency_offset;
  std::vector<int> adjacency;
  std::array<int, 6> seeds{};
  // For hulls with more than kSeedMapMinVertices vertices: a cube map of directions (6 faces
  // of kSeedGrid × kSeedGrid cells) holding the vertex extreme along each cell's centre
  // direction, so that the walk starts next to its end (seed_cell() indexes it).
  std::vector<int> seed_map;
  // The FCL shapes: the whole part (fcl::distance path, BVH) and the cores of the fast path.
  std::shared_ptr<fcl::CollisionGeometryd> fcl_shape;
  std::shared_ptr<fcl::Sphered> fcl_point;
  std::shared_ptr<fcl::Capsuled> fcl_segment;
  // Bounds in the body frame, margin included.
  Eigen::Vector3d box_center = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_half = Eigen::Vector3d::Zero();
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();
  double sphere_radius = 0.0;

  // Sets the bounds from the core's box (margin and vertices set before).
  void set_bounds(const Eigen::AlignedBox3d& box) {
    box_center = box.center();
    box_half = 0.5 * box.sizes() + Eigen::Vector3d::Constant(margin);
    sphere_center = box.center();
    sphere_radius = 0.0;
    if (core == Core::kConvex) {
      for (const Eigen::Vector3d& v : vertices)
        sphere_radius = std::max(sphere_radius, (v - sphere_center).norm());
    } else {
      sphere_radius = 0.5 * box.sizes().norm();
    }
    sphere_radius += margin;
  }
};

}  // namespace internal

struct Geometry::Impl {
  std::vector<internal::Part> parts;
  bool convex = true;
  double concavity = 0.0;
  Eigen::AlignedBox3d bounds;
  std::string description;
  std::shared_ptr<const PreparedMesh> prepared;
};

using internal::Part;

namespace {

Eigen::Vector3d to_eigen(const ccd_vec3_t& v) {
  return {v.v[0], v.v[1], v.v[2]};
}

// Cube-map resolution of Part::seed_map, and the hull size from which it pays: a 642-vertex
// sphere hull's walk from the six axis seeds takes ~10 steps of ~6 neighbours, from the map
// one or two (BM_SceneQuery/3: 7.1 → 4.4 µs of CPU time); small hulls walk little anyway.
constexpr int kSeedGrid = 8;
constexpr int kSeedMapMinVertices = 64;

// The cube-map cell of direction d (part frame), or −1 when d has no largest component (zero
// or not finite).
int seed_cell(const Eigen::Vector3d& d) {
  const Eigen::Vector3d a = d.cwiseAbs();
  const int axis = a.x() >= a.y() ? (a.x() >= a.z() ? 0 : 2) : (a.y() >= a.z() ? 1 : 2);
  const double m = a[axis];
  if (!(m > 0) || !std::isfinite(m)) return -1;
  const auto cell = [m](double c) {
    return std::clamp(static_cast<int>((c / m + 1.0) * (0.5 * kSeedGrid)), 0, kSeedGrid - 1);
  };
  const int face = 2 * axis + (d[axis] > 0 ? 1 : 0);
  return (face * kSeedGrid + cell(d[(axis + 1) % 3])) * kSeedGrid + cell(d[(axis + 2) % 3]);
}

// The centre direction of cube-map cell `index` (the inverse of seed_cell).
Eigen::Vector3d seed_direction(int index) {
  const int v = index % kSeedGrid, u = (index / kSeedGrid) % kSeedGrid;
  const int face = index / (kSeedGrid * kSeedGrid), axis = face / 2;
  Eigen::Vector3d d;
  d[axis] = face % 2 == 1 ? 1.0 : -1.0;
  d[(axis + 1) % 3] = (u + 0.5) * (2.0 / kSeedGrid) - 1.0;
  d[(axis + 2) % 3] = (v + 0.5) * (2.0 / kSeedGrid) - 1.0;
  return d;
}

// libccd support object of a convex part at a pose: hill climbing over the hull's vertex
// adjacency from the seed-map vertex of the direction's cell (or the best of six axis-extreme
// seeds). On a convex polytope the walk ends at a global maximum wherever it starts; the seed
// only shortens it. fcl::Convex::findExtremeVertex does the same walk but allocates its
// visited list on every call.
struct ConvexSupport {
  const Part* part;
  Eigen::Matrix3d R;  // part frame → world
  Eigen::Vector3d t;
};

// The vertex of a convex part extreme along d (part frame).
int extreme_vertex(const Part& part, const Eigen::Vector3d& d) {
  const int cell = part.seed_map.empty() ? -1 : seed_cell(d);
  int best = cell >= 0 ? part.seed_map[cell] : part.seeds[0];
  double best_value = d.dot(part.vertices[best]);
  for (int k = 0; cell < 0 && k < 6; ++k) {
    const double value = d.dot(part.vertices[part.seeds[k]]);
    if (value > best_value) best_value = value, best = part.seeds[k];
  }
  // On a convex polytope a vertex no neighbour improves on is a global maximum.
  for (int current = -1; current != best;) {
    current = best;
    for (int k = part.adjacency_offset[current]; k < part.adjacency_offset[current + 1]; ++k) {
      const int next = part.adjacency[k];
      const double value = d.dot(part.vertices[next]);
      if (value > best_value) best_value = value, best = next;
    }
  }
  return best;
}

void support_convex(const void* object, const ccd_vec3_t* direction, ccd_vec3_t* out) {
  const ConvexSupport& s = *static_cast<const ConvexSupport*>(object);
  const Part& part = *s.part;
  const Eigen::Vector3d d = s.R.transpose() * to_eigen(*direction);
  const Eigen::Vector3d p = s.R * part.vertices[extreme_vertex(part, d)] + s.t;
  out->v[0] = p.x();
  out->v[1] = p.y();
  out->v[2] = p.z();
}

// The libccd object and support function of one part's core at a pose, on the caller's stack.
struct CoreObject {
  fcl::detail::ccd_sphere_t point;
  fcl::detail::ccd_cap_t segment;
  fcl::detail::ccd_box_t box;
  fcl::detail::ccd_cyl_t cylinder;
  ConvexSupport convex;
  void* object = nullptr;
  ccd_support_fn support = nullptr;

  CoreObject(const Part& part, const Eigen::Isometry3d& X_WP) {
    const fcl::Transform3d tf(X_WP.matrix());
    switch (part.core) {
      case Part::Core::kPoint:
        fcl::detail::sphereToGJK(*part.fcl_point, tf, &point);
        object = &point;
        support = fcl::detail::GJKInitializer<double, fcl::Sphered>::getSupportFunction();
        break;
      case Part::Core::kSegment:
        fcl::detail::capToGJK(*part.fcl_segment, tf, &segment);
        object = &segment;
        support = fcl::detail::GJKInitializer<double, fcl::Capsuled>::getSupportFunction();
        break;
      case Part::Core::kBox:
        fcl::detail::boxToGJK(static_cast<const fcl::Boxd&>(*part.fcl_shape), tf, &box);
        object = &box;
        support = fcl::detail::GJKInitializer<double, fcl::Boxd>::getSupportFunction();
        break;
      case Part::Core::kCylinder:
        fcl::detail::cylToGJK(static_cast<const fcl::Cylinderd&>(*part.fcl_shape), tf, &cylinder);
        object = &cylinder;
        support = fcl::detail::GJKInitializer<double, fcl::Cylinderd>::getSupportFunction();
        break;
      case Part::Core::kConvex:
        convex.part = &part;
        convex.R = X_WP.linear();
        convex.t = X_WP.translation();
        object = &convex;
        support = &support_convex;
        break;
      case Part::Core::kBvh:
        throw std::logic_error("a BVH part has no GJK support function");
    }
  }
};

// The largest n·x over a part at pose X_WP (margin included), n a unit world direction; +∞
// for a BVH part, which has no support function.
double support_value(const Part& part, const Eigen::Isometry3d& X_WP, const Eigen::Vector3d& n) {
  if (part.core == Part::Core::kBvh) return std::numeric_limits<double>::infinity();
  if (part.core == Part::Core::kConvex) {
    const Eigen::Vector3d& v = part.vertices[extreme_vertex(part, X_WP.linear().transpose() * n)];
    return n.dot(X_WP * v) + part.margin;
  }
  CoreObject object(part, X_WP);
  ccd_vec3_t direction{{n.x(), n.y(), n.z()}}, point;
  object.support(object.object, &direction, &point);
  return n.dot(to_eigen(point)) + part.margin;
}

// A second lower bound for the part pairs left once a pair has been evaluated: the gap
// between the parts' projections on a unit direction n (from B to A), the least n·a over part
// A minus the largest n·b over part B. The projections of two sets on any direction are at
// most their distance apart (and overlap when the sets do). Along the best pair's normal, or
// the direction along which GJK proved a pair beyond the cutoff, the parts of B beside or
// behind that pair's are proven farther with one support point each, where GJK takes two per
// iteration and a simplex.
class ProjectionBound {
 public:
  ProjectionBound(const std::vector<Part>& a, const Eigen::Isometry3d& X_WA,
                  const std::vector<Part>& b, const Eigen::Isometry3d& X_WB)
      : a_(a), b_(b), X_WA_(X_WA), X_WB_(X_WB) {}

  // True when the projection gap of pair (i, j) along n (unit) exceeds `threshold`; false
  // when n is not a direction. B's projection is first bounded by its bounding sphere's, which
  // costs no support point.
  bool exceeds(int i, int j, const Eigen::Vector3d& n, double threshold) {
    if (!(std::abs(n.squaredNorm() - 1.0) < 1e-6)) return false;
    if (n != n_ || i != i_) {
      n_ = n;
      i_ = i;
      lowest_a_ = -support_value(a_[i], X_WA_, -n);
    }
    const Part& b = b_[j];
    if (lowest_a_ - (n.dot(X_WB_ * b.sphere_center) + b.sphere_radius) > threshold) return true;
    return lowest_a_ - support_value(b, X_WB_, n) > threshold;
  }

 private:
  const std::vector<Part>& a_;
  const std::vector<Part>& b_;
  const Eigen::Isometry3d& X_WA_;
  const Eigen::Isometry3d& X_WB_;
  Eigen::Vector3d n_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int i_ = -1;
  double lowest_a_ = 0.0;
};

// Bounding-sphere and bounding-box gap between two parts at world poses (a lower bound).
double part_lower_bound(const Part& a, const Eigen::Isometry3d& X_WA, const Part& b,
                        const Eigen::Isometry3d& X_WB) {
  const Eigen::Vector3d ca = X_WA * a.box_center, cb = X_WB * b.box_center;

  const Eigen::Vector3d ha = X_WA.linear().cwiseAbs() * a.box_half,
                        hb = X_WB.linear().cwiseAbs() * b.box_half;
  const double box_gap =
      ((ca - cb).cwiseAbs() - ha - hb).cwiseMax(0.0).norm();  // AABB–AABB distance
  const double sphere_gap =
      (X_WA * a.sphere_center - X_WB * b.sphere_center).norm() - a.sphere_radius - b.sphere_radius;
  return std::max(box_gap, sphere_gap);
}

// Separating direction when the witness points coincide: between the parts' centres.
Eigen::Vector3d fallback_normal(const Part& a, const Eigen::Isometry3d& X_WA, const Part& b,
                                const Eigen::Isometry3d& X_WB) {
  const Eigen::Vector3d d = X_WA * a.sphere_center - X_WB * b.sphere_center;
  const double length = d.norm();
  return length > 0 ? Eigen::Vector3d(d / length) : Eigen::Vector3d::UnitZ();
}

// One vertex of the GJK simplex: w = a − b with a = s_A(−v), b = s_B(v).
struct SimplexVertex {
  Eigen::Vector3d w, a, b;
};

SimplexVertex minkowski_support(const CoreObject& A, const CoreObject& B,
                                const Eigen::Vector3d& direction) {
  ccd_vec3_t d, out;
  d.v[0] = direction.x();
  d.v[1] = direction.y();
  d.v[2] = direction.z();
  SimplexVertex s;
  A.support(A.object, &d, &out);
  s.a = to_eigen(out);
  d.v[0] = -d.v[0];
  d.v[1] = -d.v[1];
  d.v[2] = -d.v[2];
  B.support(B.object, &d, &out);
  s.b = to_eigen(out);
  s.w = s.a - s.b;
  return s;
}

// Closest point of the simplex to the origin (Ericson, Real-Time Collision Detection §5.1),
// as barycentric weights; the simplex is reduced to the vertices with weight. Returns false
// when the origin lies inside a tetrahedron.
class Simplex {
 public:
  void reset(const SimplexVertex& v) {
    size_ = 1;
    v_[0] = v;
    weight_[0] = 1.0;
  }
  void add(const SimplexVertex& v) { v_[size_++] = v; }
  int size() const { return size_; }
  const SimplexVertex& vertex(int i) const { return v_[i]; }

  bool reduce() {
    switch (size_) {
      case 2:
        segment(0, 1);
        return true;
      case 3:
        triangle(0, 1, 2);
        return true;
      default:
        return tetrahedron();
    }
  }

  Eigen::Vector3d closest() const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int i = 0; i < size_; ++i)
      p += weight_[i] * v_[i].w;
    return p;
  }
  void witnesses(Eigen::Vector3d& a, Eigen::Vector3d& b) const {
    a.setZero();
    b.setZero();
    for (int i = 0; i < size_; ++i) {
      a += weight_[i] * v_[i].a;
      b += weight_[i] * v_[i].b;
    }
  }

 private:
  struct Result {
    std::array<int, 3> index;
    std::array<double, 3> weight;
    int count;
    double distance2;
  };

  void keep(const Result& r) {
    std::array<SimplexVertex, 3> kept;
    for (int i = 0; i < r.count; ++i)
      kept[i] = v_[r.index[i]];
    for (int i = 0; i < r.count; ++i) {
      v_[i] = kept[i];
      weight_[i] = r.weight[i];
    }
    size_ = r.count;
  }

  Result segment_result(int ia, int ib) const {
    const Eigen::Vector3d& a = v_[ia].w;
    const Eigen::Vector3d ab = v_[ib].w - a;
    const double t = std::clamp(-a.dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    if (t <= 0.0) return {{ia, 0, 0}, {1.0, 0, 0}, 1, a.squaredNorm()};
    if (t >= 1.0) return {{ib, 0, 0}, {1.0, 0, 0}, 1, v_[ib].w.squaredNorm()};
    return {{ia, ib, 0}, {1.0 - t, t, 0}, 2, (a + t * ab).squaredNorm()};
  }
  void segment(int ia, int ib) { keep(segment_result(ia, ib)); }

  Result triangle_result(int ia, int ib, int ic) const {
    const Eigen::Vector3d& a = v_[ia].w;
    const Eigen::Vector3d& b = v_[ib].w;
    const Eigen::Vector3d& c = v_[ic].w;
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = -a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return {{ia, 0, 0}, {1, 0, 0}, 1, a.squaredNorm()};
    const Eigen::Vector3d bp = -b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return {{ib, 0, 0}, {1, 0, 0}, 1, b.squaredNorm()};
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
      const double t = d1 / (d1 - d3);
      return {{ia, ib, 0}, {1 - t, t, 0}, 2, (a + t * ab).squaredNorm()};
    }
    const Eigen::Vector3d cp = -c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return {{ic, 0, 0}, {1, 0, 0}, 1, c.squaredNorm()};
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
      const double t = d2 / (d2 - d6);
      return {{ia, ic, 0}, {1 - t, t, 0}, 2, (a + t * ac).squaredNorm()};
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
      const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      return {{ib, ic, 0}, {1 - t, t, 0}, 2, (b + t * (c - b)).squaredNorm()};
    }
    const double denominator = va + vb + vc;
    if (!(std::abs(denominator) > 0)) return segment_result(ia, ib);  // degenerate triangle
    const double v = vb / denominator, w = vc / denominator;
    return {{ia, ib, ic}, {1 - v - w, v, w}, 3, (a + v * ab + w * ac).squaredNorm()};
  }
  void triangle(int ia, int ib, int ic) { keep(triangle_result(ia, ib, ic)); }

  bool tetrahedron() {
    // The origin is inside unless it lies beyond one of the faces; the closest point is on
    // the nearest of the faces it lies beyond.
    static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
    Result best{{0, 0, 0}, {0, 0, 0}, 0, std::numeric_limits<double>::infinity()};
    for (const auto& f : kFaces) {
      const Eigen::Vector3d& a = v_[f[0]].w;
      const Eigen::Vector3d n = (v_[f[1]].w - a).cross(v_[f[2]].w - a);
      const double origin_side = n.dot(-a), other_side = n.dot(v_[f[3]].w - a);
      if (origin_side * other_side >= 0) continue;  // origin on the inner side of this face
      const Result r = triangle_result(f[0], f[1], f[2]);
      if (r.distance2 < best.distance2) best = r;
    }
    if (best.count == 0) return false;
    keep(best);
    return true;
  }

  std::array<SimplexVertex, 4> v_;
  std::array<double, 4> weight_{};
  int size_ = 0;
};

// GJK distance between two separated cores with the duality-gap stopping rule
// ‖v‖ − v̂·w ≤ tolerance. FCL 0.7's libccd distance (_ccdDist) instead stops when a new support
// point is as far from the origin as the current closest point, which happens at symmetric
// configurations and then returns a vertex distance (FCL issue #508: two unit boxes 3 m apart
// reported 3.162 m). Gives up (kBeyond) as soon as the support plane proves the distance
// larger than `give_up_above`, with `pa` the plane's unit normal (from B to A).
enum class Gjk { kSeparated, kIntersecting, kBeyond };

Gjk gjk_distance(const CoreObject& A, const CoreObject& B, const Eigen::Vector3d& guess,
                 const DistanceOptions& options, double give_up_above, double& distance,
                 Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  Simplex simplex;
  Eigen::Vector3d v = guess.squaredNorm() > 0 ? guess : Eigen::Vector3d::UnitX();
  simplex.reset(minkowski_support(A, B, -v.normalized()));
  v = simplex.closest();
  const double kTouching = 1e-12;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    const double length = v.norm();
    if (length <= kTouching) return Gjk::kIntersecting;
    const Eigen::Vector3d direction = v / length;
    const SimplexVertex w = minkowski_support(A, B, -direction);
    // Duality gap: the support plane along −v bounds the distance from below by v̂·w.
    const double lower = direction.dot(w.w);
    if (lower > give_up_above) {
      pa = direction;  // A − B lies beyond the plane direction·x = lower
      return Gjk::kBeyond;
    }
    const bool converged = length - lower <= options.tolerance;
    bool repeated = false;
    for (int i = 0; i < simplex.size(); ++i)
      repeated = repeated || (simplex.vertex(i).w - w.w).squaredNorm() <= kTouching * kTouching;
    if (converged || repeated) break;
    simplex.add(w);
    if (!simplex.reduce()) return Gjk::kIntersecting;  // the origin is inside the simplex
    v = simplex.closest();
    if (v.norm() >= length) break;  // no progress left in floating point
  }
  distance = simplex.closest().norm();
  simplex.witnesses(pa, pb);
  return distance > kTouching ? Gjk::kSeparated : Gjk::kIntersecting;
}

// GJK on the cores (EPA through FCL when they intersect), then the margins (sphere and
// capsule radii). kBeyondCutoff when the distance is proven larger than `limit`.
SignedDistance core_distance(const Part& a, const Eigen::Isometry3d& X_WA, const Part& b,
                             const Eigen::Isometry3d& X_WB, const DistanceOptions& options,
                             double limit) {
  CoreObject oa(a, X_WA), ob(b, X_WB);
  SignedDistance result;
  double d = 0.0;
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  const Eigen::Vector3d guess = X_WA * a.sphere_center - X_WB * b.sphere_center;
  const Gjk outcome = gjk_distance(oa, ob, guess, options, limit + a.margin + b.margin, d, pa, pb);
  if (outcome == Gjk::kBeyond) {
    result.nhat_BA_W = pa;  // kBeyondCutoff, with the direction that proved it
    return result;
  }
  result.status = SignedDistance::Status::kComputed;
  if (outcome == Gjk::kIntersecting) {
    // Intersecting cores: FCL's signed distance runs its GJK again and EPA for the depth.
    fcl::Vector3d qa = fcl::Vector3d::Zero(), qb = fcl::Vector3d::Zero();
    try {
      fcl::detail::GJKSignedDistance(oa.object, oa.support, ob.object, ob.support,
                                     static_cast<unsigned>(options.max_iterations),
                                     options.tolerance, &d, &qa, &qb);
      pa = qa;
      pb = qb;
      d = std::min(d, 0.0);  // we found them intersecting or touching
    } catch (const std::exception&) {
      // FCL's EPA throws at (near-)touching contact ("The origin is outside of the polytope").
      result.status = SignedDistance::Status::kDegenerate;
      d = 0.0;
      pa = pb = 0.5 * (X_WA * a.sphere_center + X_WB * b.sphere_center);
    }
  }
  const Eigen::Vector3d gap = pa - pb;
  const Eigen::Vector3d n = std::abs(d) > 1e-12 && gap.norm() > 0
                                ? Eigen::Vector3d(gap.normalized() * (d > 0 ? 1 : -1))
                                : fallback_normal(a, X_WA, b, X_WB);
  result.distance = d - a.margin - b.margin;
  result.nhat_BA_W = n;
  result.p_A_W = pa - a.margin * n;
  result.p_B_W = pb + b.margin * n;
  return result;
}

// The reference path: fcl::distance with the DistanceRequest the project always uses.
SignedDistance fcl_distance(const Part& a, const Eigen::Isometry3d& X_WA, const Part& b,
                            const Eigen::Isometry3d& X_WB, const DistanceOptions& options) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = true;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  request.distance_tolerance = options.tolerance;
  fcl::DistanceResultd out;
  const fcl::Transform3d ta(X_WA.matrix()), tb(X_WB.matrix());
  fcl::distance(a.fcl_shape.get(), ta, b.fcl_shape.get(), tb, request, out);
  Eigen::Vector3d pa = out.nearest_points[0], pb = out.nearest_points[1];
  // FCL 0.7 evaluates a (shape, BVH) pair as (BVH, shape) and does not swap the nearest
  // points back: they come out as (point on the BVH, point on the shape).
  if (a.fcl_shape->getObjectType() == fcl::OT_GEOM && b.fcl_shape->getObjectType() == fcl::OT_BVH)
    std::swap(pa, pb);
  SignedDistance result;
  result.status = SignedDistance::Status::kComputed;
  result.distance = out.min_distance;
  result.p_A_W = pa;
  result.p_B_W = pb;
  const Eigen::Vector3d gap = pa - pb;
  // Penetrating BVHs report one contact point for both (no surface witness points).
  result.nhat_BA_W = std::abs(out.min_distance) > 1e-12 && gap.norm() > 0
                         ? Eigen::Vector3d(gap.normalized() * (out.min_distance > 0 ? 1 : -1))
                         : fallback_normal(a, X_WA, b, X_WB);
  return result;
}

void require_positive(double value, const char* what) {
  if (!(value > 0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + " must be finite and > 0, got " +
                                std::to_string(value));
  }
}

// Adjacency, seeds and bounds of a convex part from its hull.
Part convex_part(const ConvexHull& hull, double margin = 0.0) {
  Part part;
  part.core = Part::Core::kConvex;
  part.margin = margin;
  part.vertices = hull.vertices;
  const int n = static_cast<int>(hull.vertices.size());
  std::vector<std::vector<int>> neighbours(n);
  for (const Eigen::Vector3i& t : hull.triangles) {
    for (int e = 0; e < 3; ++e) {
      neighbours[t[e]].push_back(t[(e + 1) % 3]);
      neighbours[t[e]].push_back(t[(e + 2) % 3]);
    }
  }
  part.adjacency_offset.push_back(0);
  for (std::vector<int>& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    part.adjacency.insert(part.adjacency.end(), list.begin(), list.end());
    part.adjacency_offset.push_back(static_cast<int>(part.adjacency.size()));
  }
  for (int axis = 0; axis < 3; ++axis) {
    int lo = 0, hi = 0;
    for (int i = 1; i < n; ++i) {
      if (hull.vertices[i][axis] < hull.vertices[lo][axis]) lo = i;
      if (hull.vertices[i][axis] > hull.vertices[hi][axis]) hi = i;
    }
    part.seeds[2 * axis] = lo;
    part.seeds[2 * axis + 1] = hi;
  }
  if (n > kSeedMapMinVertices) {
    part.seed_map.resize(6 * kSeedGrid * kSeedGrid);
    for (int cell = 0; cell < static_cast<int>(part.seed_map.size()); ++cell) {
      const Eigen::Vector3d d = seed_direction(cell);
      int best = 0;
      double best_value = d.dot(hull.vertices[0]);
      for (int i = 1; i < n; ++i) {
        const double value = d.dot(hull.vertices[i]);
        if (value > best_value) best_value = value, best = i;
      }
      part.seed_map[cell] = best;
    }
  }
  auto vertices =
      std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const Eigen::Vector3i& t : hull.triangles) {
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  }
  part.fcl_shape = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()),
                                                  faces, /*throw_if_invalid=*/true);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : hull.vertices)
    box.extend(v);
  part.set_bounds(box);
  return part;
}

Part bvh_part(const TriangleMesh& mesh) {
  Part part;
  part.core = Part::Core::kBvh;
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  for (const Eigen::Vector3i& t : mesh.triangles)
    triangles.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  part.fcl_shape = model;
  part.set_bounds(Eigen::AlignedBox3d(mesh.min_corner(), mesh.max_corner()));
  return part;
}

}  // namespace

Shape Shape::sphere(double radius) {
  Shape shape;
  shape.kind = Kind::kSphere;
  shape.radius = radius;
  return shape;
}

Shape Shape::box(const Eigen::Vector3d& size) {
  Shape shape;
  shape.kind = Kind::kBox;
  shape.size = size;
  return shape;
}

Shape Shape::cylinder(double radius, double length) {
  Shape shape;
  shape.kind = Kind::kCylinder;
  shape.radius = radius;
  shape.length = length;
  return shape;
}

Shape Shape::capsule(double radius, double length) {
  Shape shape;
  shape.kind = Kind::kCapsule;
  shape.radius = radius;
  shape.length = length;
  return shape;
}

Shape Shape::from_mesh(TriangleMesh mesh) {
  Shape shape;
  shape.kind = Kind::kMesh;
  shape.mesh = std::move(mesh);
  return shape;
}

namespace {

// A shape as collision parts: what Geometry::Impl holds, but for its bounds.
struct ShapeParts {
  std::vector<Part> parts;
  bool convex = true;
  double concavity = 0.0;
  std::string description;
  std::shared_ptr<const PreparedMesh> prepared;
};

// A sphere, capsule, box or cylinder: one part, its core and margin exact.
ShapeParts primitive_parts(const Shape& shape) {
  ShapeParts g;
  switch (shape.kind) {
    case Shape::Kind::kSphere: {
      require_positive(shape.radius, "sphere radius");
      Part part;
      part.core = Part::Core::kPoint;
      part.margin = shape.radius;
      part.fcl_point = std::make_shared<fcl::Sphered>(0.0);
      part.fcl_shape = std::make_shared<fcl::Sphered>(shape.radius);
      part.set_bounds(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
      g.parts.push_back(std::move(part));
      g.description = "sphere r " + std::to_string(shape.radius);
      break;
    }
    case Shape::Kind::kCapsule: {
      require_positive(shape.radius, "capsule radius");
      require_positive(shape.length, "capsule length");
      Part part;
      part.core = Part::Core::kSegment;
      part.margin = shape.radius;
      part.fcl_segment = std::make_shared<fcl::Capsuled>(0.0, shape.length);
      part.fcl_shape = std::make_shared<fcl::Capsuled>(shape.radius, shape.length);
      const Eigen::Vector3d h(0, 0, 0.5 * shape.length);
      part.set_bounds(Eigen::AlignedBox3d(-h, h));
      g.parts.push_back(std::move(part));
      g.description =
          "capsule r " + std::to_string(shape.radius) + " l " + std::to_string(shape.length);
      break;
    }
    case Shape::Kind::kBox: {
      for (int i = 0; i < 3; ++i)
        require_positive(shape.size[i], "box size");
      Part part;
      part.core = Part::Core::kBox;
      part.fcl_shape = std::make_shared<fcl::Boxd>(shape.size);
      part.set_bounds(Eigen::AlignedBox3d(-0.5 * shape.size, 0.5 * shape.size));
      g.parts.push_back(std::move(part));
      g.description = "box";
      break;
    }
    case Shape::Kind::kCylinder: {
      require_positive(shape.radius, "cylinder radius");
      require_positive(shape.length, "cylinder length");
      Part part;
      part.core = Part::Core::kCylinder;
      part.fcl_shape = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
      const Eigen::Vector3d h(shape.radius, shape.radius, 0.5 * shape.length);
      part.set_bounds(Eigen::AlignedBox3d(-h, h));
      g.parts.push_back(std::move(part));
      g.description =
          "cylinder r " + std::to_string(shape.radius) + " l " + std::to_string(shape.length);
      break;
    }
    case Shape::Kind::kMesh:
      break;  // mesh_parts
  }
  return g;
}

// A mesh: its hull when convex; otherwise a BVH of its triangles or the convex parts of its
// preparation (prepare_mesh: decomposed, simplified when large, cached), as options say.
ShapeParts mesh_parts(const TriangleMesh& mesh, const GeometryOptions& options) {
  ShapeParts g;
  if (options.non_convex == NonConvexMesh::kBvh &&
      !is_convex(mesh, options.preparation.convexity_tolerance)) {
    g.convex = false;
    g.parts.push_back(bvh_part(mesh));
    g.description =
        "non-convex mesh as a BVH (" + std::to_string(mesh.triangles.size()) + " triangles)";
    return g;
  }
  g.prepared = prepare_mesh(mesh, options.preparation);
  const PreparedMesh& p = *g.prepared;
  for (size_t i = 0; i < p.parts.size(); ++i)
    g.parts.push_back(convex_part(p.parts[i], p.margins[i]));
  g.convex = p.kind == PreparedMesh::Kind::kConvex;
  g.concavity = p.concavity_bound;
  std::ostringstream text;
  if (g.convex) {
    text << "convex mesh (" << g.parts[0].vertices.size() << " hull vertices)";
  } else {
    text << "non-convex mesh in " << p.parts.size() << " convex parts (" << p.decomposer
         << ", concavity bound " << p.concavity_bound * 1e3 << " mm)";
  }
  if (p.simplified) {
    text << ", simplified from " << p.source_triangles << " to " << p.mesh.triangles.size()
         << " triangles (error " << p.simplification_error * 1e3 << " mm)";
  }
  g.description = text.str();
  return g;
}

}  // namespace

Geometry::Geometry(const Shape& shape, const GeometryOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& g = *impl_;
  ShapeParts parts =
      shape.kind == Shape::Kind::kMesh ? mesh_parts(shape.mesh, options) : primitive_parts(shape);
  g.parts = std::move(parts.parts);
  g.convex = parts.convex;
  g.concavity = parts.concavity;
  g.description = std::move(parts.description);
  g.prepared = std::move(parts.prepared);
  for (const Part& part : g.parts) {
    g.bounds.extend(part.box_center - part.box_half);
    g.bounds.extend(part.box_center + part.box_half);
  }
}

Geometry::~Geometry() = default;
Geometry::Geometry(Geometry&&) noexcept = default;
Geometry& Geometry::operator=(Geometry&&) noexcept = default;

int Geometry::part_count() const {
  return static_cast<int>(impl_->parts.size());
}

bool Geometry::convex() const {
  return impl_->convex;
}

double Geometry::concavity() const {
  return impl_->concavity;
}

const PreparedMesh* Geometry::preparation() const {
  return impl_->prepared.get();
}

Eigen::AlignedBox3d Geometry::bounds() const {
  return impl_->bounds;
}

std::string Geometry::description() const {
  return impl_->description;
}

double distance_lower_bound(const Geometry& a, const Eigen::Isometry3d& X_WA, const Geometry& b,
                            const Eigen::Isometry3d& X_WB) {
  double bound = std::numeric_limits<double>::infinity();
  for (const Part& pa : a.impl_->parts)
    for (const Part& pb : b.impl_->parts)
      bound = std::min(bound, part_lower_bound(pa, X_WA, pb, X_WB));
  return bound;
}

namespace {

// A part's bounds in another body's frame: its box as an axis-aligned box there (grown by the
// rotation) and its bounding sphere.
struct BoundsInFrame {
  Eigen::Vector3d box_center, box_half, sphere_center;
  double sphere_radius = 0.0;
};

BoundsInFrame bounds_in_frame(const Part& a, const Eigen::Isometry3d& X_BA) {
  return {X_BA * a.box_center, X_BA.linear().cwiseAbs() * a.box_half, X_BA * a.sphere_center,
          a.sphere_radius};
}

// A lower bound of the distance between part a (bounds in B's frame) and part b of B: the
// larger of the gaps between the boxes (b's own box, exact in its frame, so tighter than
// part_lower_bound's world boxes) and between the spheres, less a slack over their rounding.
inline double lower_bound_in_frame(const BoundsInFrame& a, const Part& b) {
  constexpr double kSlack = 1e-12;  // m
  const double box_gap =
      ((a.box_center - b.box_center).cwiseAbs() - a.box_half - b.box_half).cwiseMax(0.0).norm();
  const double sphere_gap =
      (a.sphere_center - b.sphere_center).norm() - a.sphere_radius - b.sphere_radius;
  return std::max(box_gap, sphere_gap) - kSlack;
}

// The minimum over the part pairs of two bodies: branch and bound, nearest bound first.
class PartPairSearch {
 public:
  PartPairSearch(const std::vector<Part>& a, const Eigen::Isometry3d& X_WA,
                 const std::vector<Part>& b, const Eigen::Isometry3d& X_WB,
                 const DistanceOptions& options)
      : a_(a),
        b_(b),
        X_WA_(X_WA),
        X_WB_(X_WB),
        X_BA_(X_WB.inverse() * X_WA),
        options_(options),
        projection_(a, X_WA, b, X_WB) {}

  SignedDistance run() {
    const int na = static_cast<int>(a_.size()), nb = static_cast<int>(b_.size());
    if (options_.every_part_pair) {
      for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j)
          consider(i, j);
    } else if (na * nb <= kSorted) {
      sorted(na, nb);
    } else {
      unsorted(na, nb);
    }
    return best_;
  }

 private:
  static constexpr int kSorted = 512;  // pairs ordered on the stack; more are taken as they come

  // Evaluates pair (i, j), only a distance below `limit` mattering (the cutoff, then the best
  // so far), and keeps it if it is nearer (or, penetrating, deeper) than the best so far.
  void consider(int i, int j) {
    const Part& pa = a_[i];
    const Part& pb = b_[j];
    const double limit = std::min(options_.cutoff, std::max(best_.distance, 0.0));
    const SignedDistance candidate =
        options_.use_fcl_distance || pa.core == Part::Core::kBvh || pb.core == Part::Core::kBvh
            ? fcl_distance(pa, X_WA_, pb, X_WB_, options_)
            : core_distance(pa, X_WA_, pb, X_WB_, options_, limit);
    if (candidate.status != SignedDistance::Status::kBeyondCutoff &&
        candidate.distance < best_.distance) {
      best_ = candidate;
      direction_ = best_.nhat_BA_W;
    } else if (best_.status == SignedDistance::Status::kBeyondCutoff &&
               candidate.status == SignedDistance::Status::kBeyondCutoff) {
      direction_ = candidate.nhat_BA_W;  // GJK's proof (fcl_distance's never comes here)
    }
  }

  // A pair is evaluated only if its projection gap along direction_ allows it to beat the best
  // so far (or, with none yet, to be within the cutoff). GJK's distance is never below the true
  // one, which is never below the gap, so a pair left out could not have changed the result;
  // the slack covers the rounding of the gap and GJK's tolerance at the cutoff.
  void consider_if_bounds_allow(int i, int j) {
    const double threshold = std::min(options_.cutoff, std::max(best_.distance, 0.0));
    const double slack = options_.tolerance + 1e-12;
    if (!projection_.exceeds(i, j, direction_, threshold + slack)) consider(i, j);
  }

  void sorted(int na, int nb) {
    struct Candidate {
      double bound;
      int index;  // i * nb + j
    };
    Candidate order[kSorted];  // left uninitialised: only the first `count` are written
    int count = 0;
    for (int i = 0; i < na; ++i) {
      const BoundsInFrame bounds = bounds_in_frame(a_[i], X_BA_);
      for (int j = 0; j < nb; ++j) {
        const double bound = lower_bound_in_frame(bounds, b_[j]);
        if (bound <= options_.cutoff) order[count++] = {bound, i * nb + j};
      }
    }
    std::sort(order, order + count, [](const Candidate& x, const Candidate& y) {
      return x.bound < y.bound || (x.bound == y.bound && x.index < y.index);
    });
    for (int k = 0; k < count; ++k) {
      if (order[k].bound > std::max(best_.distance, 0.0)) break;
      consider_if_bounds_allow(order[k].index / nb, order[k].index % nb);
    }
  }

  void unsorted(int na, int nb) {
    int first_a = -1, first_b = -1;
    double first_bound = options_.cutoff;
    for (int i = 0; i < na; ++i) {
      const BoundsInFrame bounds = bounds_in_frame(a_[i], X_BA_);
      for (int j = 0; j < nb; ++j) {
        const double bound = lower_bound_in_frame(bounds, b_[j]);
        if (bound <= first_bound) first_bound = bound, first_a = i, first_b = j;
      }
    }
    if (first_a < 0) return;  // kBeyondCutoff
    consider(first_a, first_b);
    for (int i = 0; i < na; ++i) {
      const BoundsInFrame bounds = bounds_in_frame(a_[i], X_BA_);
      for (int j = 0; j < nb; ++j) {
        if (i == first_a && j == first_b) continue;
        const double bound = lower_bound_in_frame(bounds, b_[j]);
        if (bound <= std::max(best_.distance, 0.0) && bound <= options_.cutoff)
          consider_if_bounds_allow(i, j);
      }
    }
  }

  const std::vector<Part>& a_;
  const std::vector<Part>& b_;
  const Eigen::Isometry3d& X_WA_;
  const Eigen::Isometry3d& X_WB_;
  const Eigen::Isometry3d X_BA_;  // A's frame in B's, for the bounds
  const DistanceOptions& options_;
  ProjectionBound projection_;
  SignedDistance best_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();  // for projection_; zero: none yet
};

}  // namespace

SignedDistance signed_distance(const Geometry& a, const Eigen::Isometry3d& X_WA, const Geometry& b,
                               const Eigen::Isometry3d& X_WB, const DistanceOptions& options) {
  return PartPairSearch(a.impl_->parts, X_WA, b.impl_->parts, X_WB, options).run();
}

}  // namespace nsq::collision
