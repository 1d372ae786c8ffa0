#include "collision/mesh_preparation.hpp"

#include "collision/cache_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

namespace nsq::collision {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'N', 'S', 'Q', 'P', 'R', 'E', 'P', '1'};

using cache_file::Fnv;
using cache_file::hex;

std::string settings_text(const PreparationOptions& o) {
  std::ostringstream s;
  s.precision(17);
  s << "v1 convexity " << o.convexity_tolerance << " decomposer "
    << (o.decomposer == Decomposer::kHacd ? "hacd" : "plane_cut") << " plane_cut "
    << o.plane_cut.max_concavity << " " << o.plane_cut.max_parts << " hacd " << o.hacd.max_concavity
    << " " << o.hacd.min_clusters << " " << o.hacd.compacity_weight << " simplify "
    << o.simplify_above << " " << o.simplification.target_triangles << " "
    << o.simplification.max_error << " bound " << o.bound.tolerance << " "
    << o.bound.max_evaluations;
  return s.str();
}

// A part's face planes and box, for fast containment tests.
struct Planes {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  Eigen::AlignedBox3d box;

  explicit Planes(const ConvexHull& hull) {
    for (int f = 0; f < static_cast<int>(hull.triangles.size()); ++f) {
      normals.push_back(hull.normal(f));
      offsets.push_back(hull.offset(f));
    }
    for (const Eigen::Vector3d& v : hull.vertices)
      box.extend(v);
  }
  // The largest signed face-plane distance (≤ 0 inside), stopping once it exceeds `above`.
  double distance(const Eigen::Vector3d& p, double above) const {
    double d = -std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < normals.size() && d <= above; ++f)
      d = std::max(d, normals[f].dot(p) - offsets[f]);
    return d;
  }
};

// The part holding each triangle of `mesh`: the one least outside of at the centroid (≤ 0:
// containing it).
std::vector<int> part_of_triangles(const std::vector<Planes>& planes, const TriangleMesh& mesh) {
  std::vector<int> part(mesh.triangles.size(), 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Eigen::Vector3d centroid =
        (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < static_cast<int>(planes.size()) && best > 0; ++i) {
      const double d = planes[i].distance(centroid, best);
      if (d < best) best = d, part[t] = i;
    }
  }
  return part;
}

// Per part, how much it must grow to cover the triangles of `original` given to it: those whose
// centroid it contains, or else those nearest to a triangle of `simplified` it holds. The
// distance to a convex part is convex, so a triangle whose corners are within m of the part is
// within m everywhere.
std::vector<double> cover_margins(const std::vector<ConvexHull>& parts,
                                  const TriangleMesh& simplified, const TriangleMesh& original) {
  std::vector<Planes> planes;
  std::vector<SurfaceDistance> boundaries;
  for (const ConvexHull& hull : parts) {
    planes.emplace_back(hull);
    TriangleMesh boundary;
    boundary.vertices = hull.vertices;
    boundary.triangles = hull.triangles;
    boundaries.emplace_back(boundary);
  }
  const std::vector<int> holder = part_of_triangles(planes, simplified);
  const SurfaceDistance surface(simplified);
  std::vector<double> margins(parts.size(), 0.0);
  for (const Eigen::Vector3i& t : original.triangles) {
    const Eigen::Vector3d centroid =
        (original.vertices[t[0]] + original.vertices[t[1]] + original.vertices[t[2]]) / 3.0;
    int best = -1;
    for (int i = 0; i < static_cast<int>(parts.size()) && best < 0; ++i) {
      if (planes[i].box.contains(centroid) && planes[i].distance(centroid, 0.0) <= 0) best = i;
    }
    if (best < 0) best = holder[surface.nearest(centroid).triangle];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = original.vertices[t[k]];
      if (planes[best].distance(v, 0.0) > 0)
        margins[best] = std::max(margins[best], boundaries[best].distance(v));
    }
  }
  return margins;
}

std::vector<ConvexHull> decompose(const TriangleMesh& mesh, const PreparationOptions& options) {
  if (options.decomposer == Decomposer::kHacd) return hacd_decomposition(mesh, options.hacd).parts;
  return convex_decomposition(mesh, options.plane_cut).parts;
}

PreparedMesh compute(const TriangleMesh& mesh, const PreparationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PreparedMesh p;
  p.source_triangles = static_cast<int>(mesh.triangles.size());
  if (static_cast<int>(mesh.triangles.size()) > options.simplify_above) {
    SimplifiedMesh simplified = simplify_mesh(mesh, options.simplification);
    p.simplified = true;
    p.simplification_error = simplified.error;
    p.mesh = std::move(simplified.mesh);
  } else {
    p.mesh = mesh;
  }
  if (is_convex(p.mesh, options.convexity_tolerance)) {
    p.kind = PreparedMesh::Kind::kConvex;
    p.parts.push_back(convex_hull(mesh.vertices));  // the exact hull of the original
  } else {
    p.kind = PreparedMesh::Kind::kDecomposed;
    p.decomposer = options.decomposer == Decomposer::kHacd ? "hacd" : "plane_cut";
    p.parts = decompose(p.mesh, options);
  }
  p.margins.assign(p.parts.size(), 0.0);
  if (p.simplified && p.kind == PreparedMesh::Kind::kDecomposed)
    p.margins = cover_margins(p.parts, p.mesh, mesh);
  if (p.kind == PreparedMesh::Kind::kConvex) {
    // The hull of a mesh that bounds a convex solid up to its convexity defect.
    p.concavity_bound = convexity_defect(mesh);
  } else {
    // A boundary point of the grown parts lies within its margin of a hull's boundary.
    p.concavity_bound = concavity_bound(p.parts, SurfaceDistance(mesh), options.bound).bound +
                        *std::max_element(p.margins.begin(), p.margins.end());
  }
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  p.load_seconds = p.seconds;
  p.origin = "computed";
  return p;
}

std::mutex memory_mutex;
std::map<std::string, std::shared_ptr<const PreparedMesh>>& memory() {
  static std::map<std::string, std::shared_ptr<const PreparedMesh>> cache;
  return cache;
}

}  // namespace

std::string PreparedMesh::kind_name() const {
  if (simplified) return "simplified";
  return kind == Kind::kConvex ? "convex" : "decomposed";
}

fs::path cache_directory() {
  if (const char* dir = std::getenv("NSQ_CACHE_DIR")) {
    const std::string value = dir;
    if (value.empty() || value == "off") return {};
    return value;
  }
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return fs::path(xdg) / "nsq";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return fs::path(home) / ".cache" / "nsq";
  return {};
}

std::string preparation_key(const TriangleMesh& mesh, const PreparationOptions& options) {
  Fnv content;
  for (const Eigen::Vector3d& v : mesh.vertices)
    content.add(v.data(), 3 * sizeof(double));
  for (const Eigen::Vector3i& t : mesh.triangles)
    content.add(t.data(), 3 * sizeof(int));
  Fnv settings;
  const std::string text = settings_text(options);
  settings.add(text.data(), text.size());
  return hex(content.h) + "-" + hex(settings.h);
}

void write_prepared(const PreparedMesh& p, const fs::path& file) {
  cache_file::Writer w(kMagic);
  w.text(p.key);
  w.pod<std::uint8_t>(p.kind == PreparedMesh::Kind::kConvex ? 0 : 1);
  w.pod<std::uint8_t>(p.simplified ? 1 : 0);
  w.pod(p.concavity_bound);
  w.pod(p.simplification_error);
  w.pod(p.seconds);
  w.pod<std::int64_t>(p.source_triangles);
  w.text(p.decomposer);
  w.vectors(p.mesh.vertices);
  w.triangles(p.mesh.triangles);
  w.pod<std::uint64_t>(p.parts.size());
  for (const ConvexHull& hull : p.parts) {
    w.vectors(hull.vertices);
    w.triangles(hull.triangles);
  }
  for (double margin : p.margins)
    w.pod(margin);
  cache_file::write_atomically(w.finish(), file);
}

bool read_prepared(const fs::path& file, const std::string& key, PreparedMesh& out) {
  const std::optional<std::string> body = cache_file::read_body(file, kMagic);
  if (!body) return false;
  cache_file::Reader r(*body);
  PreparedMesh p;
  std::uint8_t kind = 0, simplified = 0;
  std::int64_t triangles = 0;
  std::uint64_t parts = 0;
  if (!r.text(p.key) || p.key != key || !r.pod(kind) || !r.pod(simplified) ||
      !r.pod(p.concavity_bound) || !r.pod(p.simplification_error) || !r.pod(p.seconds) ||
      !r.pod(triangles) || !r.text(p.decomposer) || !r.vectors(p.mesh.vertices) ||
      !r.triangles(p.mesh.triangles) || !r.pod(parts) || parts > r.remaining())
    return false;
  p.parts.resize(parts);
  for (ConvexHull& hull : p.parts) {
    if (!r.vectors(hull.vertices) || !r.triangles(hull.triangles)) return false;
  }
  p.margins.resize(parts);
  for (double& margin : p.margins)
    if (!r.pod(margin)) return false;
  if (r.remaining() != 0 || kind > 1) return false;
  p.kind = kind == 0 ? PreparedMesh::Kind::kConvex : PreparedMesh::Kind::kDecomposed;
  p.simplified = simplified != 0;
  p.source_triangles = static_cast<int>(triangles);
  out = std::move(p);
  return true;
}

PreparedMesh prepare_mesh_uncached(const TriangleMesh& mesh, const PreparationOptions& options) {
  try {
    PreparedMesh p = compute(mesh, options);
    p.key = preparation_key(mesh, options);
    return p;
  } catch (const DegenerateHullError& error) {
    const std::string source = mesh.source.empty() ? std::string("mesh") : mesh.source;
    throw MeshError(source + ": cannot make collision geometry: " + error.what());
  }
}

std::shared_ptr<const PreparedMesh> prepare_mesh(const TriangleMesh& mesh,
                                                 const PreparationOptions& options) {
  const std::string key = preparation_key(mesh, options);
  // One preparation at a time: a batch's threads asking for the same mesh wait for the first.
  const std::lock_guard<std::mutex> lock(memory_mutex);
  if (const auto found = memory().find(key); found != memory().end()) return found->second;
  const auto start = std::chrono::steady_clock::now();
  const fs::path folder = options.disk_cache ? cache_directory() : fs::path();
  const fs::path file = folder.empty() ? fs::path() : folder / (key + ".bin");
  auto prepared = std::make_shared<PreparedMesh>();
  if (!file.empty() && read_prepared(file, key, *prepared)) {
    prepared->origin = "disk cache";
    prepared->mesh.source = mesh.source + (prepared->simplified ? " (simplified)" : "");
    prepared->load_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  } else {
    *prepared = prepare_mesh_uncached(mesh, options);
    if (!file.empty()) {
      // A cache that cannot be written is no reason to fail: the result is still right.
      try {
        std::error_code error;
        fs::create_directories(folder, error);
        write_prepared(*prepared, file);
      } catch (const std::exception&) {
      }
    }
  }
  memory()[key] = prepared;
  return prepared;
}

}  // namespace nsq::collision
