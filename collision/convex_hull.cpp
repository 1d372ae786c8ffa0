#include "collision/convex_hull.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>

namespace nsq::collision {
namespace {

struct Face {
  std::array<int, 3> v;
  Eigen::Vector3d normal;
  double offset = 0.0;
  bool alive = true;
  int state = 0;             // while adding a point: 0 untested, 1 visible, 2 hidden
  std::vector<int> outside;  // points in front of this face and assigned to it
};

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

// Quickhull: every face keeps the points in front of it; the farthest of them is added next,
// the faces it sees are found by a walk over neighbours (so they are connected and bounded by
// one horizon), and their points are handed to the new faces. Adding the farthest point first
// keeps near-coplanar points (a cut face, float-rounded coplanar vertices) from making slivers.
class HullBuilder {
 public:
  HullBuilder(const std::vector<Eigen::Vector3d>& points, double tolerance)
      : p_(points), eps_(tolerance) {}

  void start(const std::array<int, 4>& t) {
    const int triples[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
    for (const auto& q : triples) {
      int a = t[q[0]], b = t[q[1]], c = t[q[2]];
      const Eigen::Vector3d n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
      if (n.dot(p_[t[q[3]]] - p_[a]) > 0) std::swap(b, c);
      add_face(a, b, c);
    }
    std::vector<int> rest;
    for (int i = 0; i < static_cast<int>(p_.size()); ++i) {
      if (i != t[0] && i != t[1] && i != t[2] && i != t[3]) rest.push_back(i);
    }
    assign(rest, 0);
  }

  void run() {
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
      while (faces_[f].alive && !faces_[f].outside.empty())
        add_farthest(f);
    }
  }

  ConvexHull result() const {
    ConvexHull hull;
    std::vector<int> remap(p_.size(), -1);
    for (const Face& face : faces_) {
      if (!face.alive) continue;
      Eigen::Vector3i triangle;
      for (int e = 0; e < 3; ++e) {
        int& index = remap[face.v[e]];
        if (index < 0) {
          index = static_cast<int>(hull.vertices.size());
          hull.vertices.push_back(p_[face.v[e]]);
        }
        triangle[e] = index;
      }
      hull.triangles.push_back(triangle);
    }
    return hull;
  }

 private:
  double distance(const Face& face, int point) const {
    return face.normal.dot(p_[point]) - face.offset;
  }

  void add_face(int a, int b, int c) {
    Face face;
    face.v = {a, b, c};
    const Eigen::Vector3d n = (p_[b] - p_[a]).cross(p_[c] - p_[a]);
    const double length = n.norm();
    face.normal = length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
    face.offset = face.normal.dot(p_[a]);
    const int index = static_cast<int>(faces_.size());
    faces_.push_back(std::move(face));
    edges_[edge_key(a, b)] = index;
    edges_[edge_key(b, c)] = index;
    edges_[edge_key(c, a)] = index;
  }

  // Gives each point to the alive face from `first_face` on that it is farthest in front of.
  void assign(const std::vector<int>& points, int first_face) {
    for (int i : points) {
      int best_face = -1;
      double best = eps_;
      for (int f = first_face; f < static_cast<int>(faces_.size()); ++f) {
        if (!faces_[f].alive) continue;
        const double d = distance(faces_[f], i);
        if (d > best) best = d, best_face = f;
      }
      if (best_face >= 0) faces_[best_face].outside.push_back(i);
    }
  }

  void add_farthest(int start) {
    const std::vector<int>& candidates = faces_[start].outside;
    int eye = candidates[0];
    for (int i : candidates)
      if (distance(faces_[start], i) > distance(faces_[start], eye)) eye = i;

    // The faces the eye sees, connected to `start`, and the horizon around them.
    std::vector<int> visible{start}, touched{start};
    std::vector<std::array<int, 2>> horizon;
    faces_[start].state = 1;
    for (size_t k = 0; k < visible.size(); ++k) {
      const std::array<int, 3> v = faces_[visible[k]].v;
      for (int e = 0; e < 3; ++e) {
        const int a = v[e], b = v[(e + 1) % 3];
        const auto twin = edges_.find(edge_key(b, a));
        if (twin == edges_.end()) continue;
        Face& g = faces_[twin->second];
        if (g.state == 0) {
          touched.push_back(twin->second);
          g.state = distance(g, eye) > eps_ ? 1 : 2;
          if (g.state == 1) visible.push_back(twin->second);
        }
        if (g.state == 2) horizon.push_back({a, b});
      }
    }
    std::vector<int> orphans;
    for (int f : visible) {
      Face& face = faces_[f];
      face.alive = false;
      for (int i : face.outside)
        if (i != eye) orphans.push_back(i);
      face.outside.clear();
      face.outside.shrink_to_fit();
      for (int e = 0; e < 3; ++e) {
        const auto it = edges_.find(edge_key(face.v[e], face.v[(e + 1) % 3]));
        if (it != edges_.end() && it->second == f) edges_.erase(it);
      }
    }
    for (int f : touched)
      faces_[f].state = 0;
    const int first_new = static_cast<int>(faces_.size());
    for (const auto& edge : horizon)
      add_face(edge[0], edge[1], eye);
    assign(orphans, first_new);
  }

  const std::vector<Eigen::Vector3d>& p_;
  const double eps_;
  std::vector<Face> faces_;
  std::unordered_map<std::uint64_t, int> edges_;  // directed edge → the face holding it
};

double line_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p) {
  return (b - a).cross(p - a).norm() / (b - a).norm();
}

}  // namespace

Eigen::Vector3d ConvexHull::normal(int t) const {
  const Eigen::Vector3i& f = triangles[t];
  return (vertices[f[1]] - vertices[f[0]]).cross(vertices[f[2]] - vertices[f[0]]).normalized();
}

double ConvexHull::offset(int t) const {
  return normal(t).dot(vertices[triangles[t][0]]);
}

double ConvexHull::plane_distance(const Eigen::Vector3d& point) const {
  double distance = -std::numeric_limits<double>::infinity();
  for (int t = 0; t < static_cast<int>(triangles.size()); ++t) {
    distance = std::max(distance, normal(t).dot(point) - offset(t));
  }
  return distance;
}

double ConvexHull::volume() const {
  double six_volume = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    six_volume += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  }
  return six_volume / 6.0;
}

ConvexHull convex_hull(const std::vector<Eigen::Vector3d>& points, double tolerance) {
  const int n = static_cast<int>(points.size());
  if (n < 4) {
    throw DegenerateHullError("a convex hull needs at least 4 points, got " + std::to_string(n));
  }
  Eigen::Vector3d lo = points[0], hi = points[0];
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) throw DegenerateHullError("a point is not finite");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diagonal = (hi - lo).norm();
  const double eps = tolerance < 0 ? 1e-9 * diagonal : tolerance;

  // A large first tetrahedron: extreme in x, then farthest from it, from the line, the plane.
  std::array<int, 4> t{0, 0, 0, 0};
  for (int i = 1; i < n; ++i)
    if (points[i].x() < points[t[0]].x()) t[0] = i;
  double best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double d = (points[i] - points[t[0]]).norm();
    if (d > best) best = d, t[1] = i;
  }
  if (best <= eps) throw DegenerateHullError("the points coincide");
  best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double d = line_distance(points[t[0]], points[t[1]], points[i]);
    if (d > best) best = d, t[2] = i;
  }
  if (best <= eps) throw DegenerateHullError("the points are collinear");
  best = -1.0;
  const Eigen::Vector3d normal =
      (points[t[1]] - points[t[0]]).cross(points[t[2]] - points[t[0]]).normalized();
  for (int i = 0; i < n; ++i) {
    const double d = std::abs(normal.dot(points[i] - points[t[0]]));
    if (d > best) best = d, t[3] = i;
  }
  if (best <= eps) throw DegenerateHullError("the points are coplanar");

  HullBuilder builder(points, eps);
  builder.start(t);
  builder.run();
  return builder.result();
}

TriangleMesh convex_hull_mesh(const TriangleMesh& mesh) {
  const ConvexHull hull = convex_hull(mesh.vertices);
  TriangleMesh convex;
  convex.source = mesh.source + " (convex hull)";
  convex.vertices = hull.vertices;
  convex.triangles = hull.triangles;
  return convex;
}

}  // namespace nsq::collision
