#include "collision/mesh.hpp"

#include "collision/assimp_reader.hpp"
#include "collision/cache_file.hpp"
#include "collision/convex_hull.hpp"
#include "collision/mesh_file.hpp"
#include "collision/mesh_preparation.hpp"

#include <dlfcn.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include "core/notes.hpp"

namespace nsq::collision {
namespace {

namespace fs = std::filesystem;

// Joins vertices at exactly the same position. assimp joins only vertices that agree in every
// attribute, so a file with per-face normals (every STL, many OBJ exports) comes out as a
// triangle soup; welded, its triangles share their edges, which simplification needs.
void weld(TriangleMesh& mesh) {
  std::map<std::array<double, 3>, int> index;
  std::vector<int> remap(mesh.vertices.size());
  std::vector<Eigen::Vector3d> kept;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    const auto [it, fresh] =
        index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<int>(kept.size()));
    if (fresh) kept.push_back(p);
    remap[v] = it->second;
  }
  for (Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k)
      if (t[k] >= 0 && t[k] < static_cast<int>(remap.size())) t[k] = remap[t[k]];
  }
  mesh.vertices.swap(kept);
}

// Removes the vertices no triangle uses and renumbers the triangles.
void drop_unused_vertices(TriangleMesh& mesh) {
  std::vector<int> index(mesh.vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  for (Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      int& slot = index[static_cast<size_t>(t[k])];
      if (slot < 0) {
        slot = static_cast<int>(kept.size());
        kept.push_back(mesh.vertices[static_cast<size_t>(t[k])]);
      }
      t[k] = slot;
    }
  }
  mesh.vertices.swap(kept);
}

// The triangle count a binary STL declares (bytes 80-83, little-endian) when the file's size is
// exactly that of a binary STL with that many triangles (84 + 50 n bytes), else -1. It lets an
// over-large file be refused before assimp reads it.
long binary_stl_triangles(const fs::path& path, std::uintmax_t bytes) {
  if (bytes < 84) return -1;
  std::ifstream in(path, std::ios::binary);
  unsigned char header[84];
  if (!in.read(reinterpret_cast<char*>(header), sizeof header)) return -1;
  const std::uint64_t count = std::uint64_t{header[80]} | std::uint64_t{header[81]} << 8 |
                              std::uint64_t{header[82]} << 16 | std::uint64_t{header[83]} << 24;
  return bytes == 84 + 50 * count ? static_cast<long>(count) : -1;
}

// Files assimp 5.2 (Debian 12) does not survive, refused before it sees them; each was found by
// tests/fuzz/fuzz_mesh and is frozen in tests/data/mesh/bad/. A format is known by the file's
// extension or, as assimp itself does for an unknown extension, by its first bytes.
// - COLLADA: a letter in a <p> index list makes the reader loop for ever (collada_p_letter.dae),
//   and a polylist without its <vcount> crashes it (collada_polylist_no_vcount.dae, found by
//   hand next to the first); no shipped mesh is COLLADA, so none is read.
// - PLY: the reader never returns on a header with no line starting with the word end_header
//   (ply_no_end_header.ply, ply_end_header_glued.ply).
void refuse_formats_assimp_fails_on(const fs::path& path, const std::string& source) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  std::ifstream in(path, std::ios::binary);
  std::string start(256, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<size_t>(in.gcount()));
  std::string lower = start;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".dae" || extension == ".zae" || lower.find("<collada") != std::string::npos) {
    throw MeshError(source +
                    ": COLLADA files are not read (assimp 5.2's reader hangs or crashes on "
                    "malformed ones): convert it to OBJ, STL or PLY");
  }
  const size_t first = lower.find_first_not_of(" \t\r\n");
  const bool ply_magic = first != std::string::npos && lower.compare(first, 3, "ply") == 0;
  if (extension != ".ply" && !ply_magic) return;
  std::istringstream lines(
      start + std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string word;
    if (words >> word && word == "end_header") return;
  }
  throw MeshError(source + ": a PLY file whose header has no end_header line");
}

}  // namespace

Eigen::Vector3d TriangleMesh::min_corner() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY);
  for (const Eigen::Vector3d& v : vertices)
    lo = lo.cwiseMin(v);
  return lo;
}

Eigen::Vector3d TriangleMesh::max_corner() const {
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const Eigen::Vector3d& v : vertices)
    hi = hi.cwiseMax(v);
  return hi;
}

double TriangleMesh::volume() const {
  double six_volume = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    six_volume += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  }
  return six_volume / 6.0;
}

double convexity_defect(const TriangleMesh& mesh) {
  // The largest n·v over the vertices is the largest over their hull's vertices, found by hill
  // climbing over the hull's edges (on a convex polytope a local maximum is global).
  ConvexHull hull;
  try {
    hull = convex_hull(mesh.vertices);
  } catch (const DegenerateHullError&) {
    hull.vertices = mesh.vertices;  // flat: every vertex, each its own neighbour list below
  }
  const int n = static_cast<int>(hull.vertices.size());
  std::vector<std::vector<int>> neighbours(n);
  for (const Eigen::Vector3i& t : hull.triangles) {
    for (int e = 0; e < 3; ++e)
      neighbours[t[e]].push_back(t[(e + 1) % 3]);
  }
  const bool walk = !hull.triangles.empty();
  int start = 0;
  double defect = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d normal = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    const double length = normal.norm();
    if (length == 0.0) continue;
    const Eigen::Vector3d unit = normal / length;
    double best = unit.dot(hull.vertices[start]);
    if (walk) {
      for (int current = -1; current != start;) {
        current = start;
        for (int next : neighbours[current]) {
          const double value = unit.dot(hull.vertices[next]);
          if (value > best) best = value, start = next;
        }
      }
    } else {
      for (const Eigen::Vector3d& v : hull.vertices)
        best = std::max(best, unit.dot(v));
    }
    defect = std::max(defect, best - unit.dot(a));
  }
  return defect;
}

bool is_convex(const TriangleMesh& mesh, double relative_tolerance) {
  const double diagonal = (mesh.max_corner() - mesh.min_corner()).norm();
  return convexity_defect(mesh) <= relative_tolerance * diagonal;
}

// The disk cache of meshes read from files (the folder of collision::cache_directory()): one
// file per file content and kind (extension) and assimp version, holding what assimp_read
// gives. Only formats whose geometry is all in the file (OBJ, STL, PLY, OFF; a glTF file's
// buffers may be other files). Empty when the disk cache is off or the file cannot be read.
static fs::path read_cache_file(const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".obj" && extension != ".stl" && extension != ".ply" && extension != ".off")
    return {};
  const fs::path folder = cache_directory();
  if (folder.empty()) return {};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  cache_file::Fnv content;
  content.add(bytes.data(), bytes.size());
  const std::string kind = std::string("read v1 assimp ") + NSQ_ASSIMP_VERSION + " " + extension;
  cache_file::Fnv settings;
  settings.add(kind.data(), kind.size());
  return folder /
         ("mesh-" + cache_file::hex(content.h) + "-" + cache_file::hex(settings.h) + ".bin");
}

constexpr char kReadMagic[8] = {'N', 'S', 'Q', 'M', 'E', 'S', 'H', '1'};

static bool read_cached_mesh(const fs::path& file, TriangleMesh& out) {
  const std::optional<std::string> body = cache_file::read_body(file, kReadMagic);
  if (!body) return false;
  cache_file::Reader r(*body);
  TriangleMesh mesh;
  std::int64_t dropped = 0;
  if (!r.pod(dropped) || !r.vectors(mesh.vertices) || !r.triangles(mesh.triangles) ||
      r.remaining() != 0 || mesh.triangles.empty())
    return false;
  const auto count = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    if ((t.array() < 0).any() || (t.array() >= count).any()) return false;
  mesh.dropped_non_triangles = static_cast<int>(dropped);
  out = std::move(mesh);
  return true;
}

// A cache that cannot be written is no reason to fail: the mesh is still right.
static void write_cached_mesh(const TriangleMesh& mesh, const fs::path& file) {
  cache_file::Writer w(kReadMagic);
  w.pod<std::int64_t>(mesh.dropped_non_triangles);
  w.vectors(mesh.vertices);
  w.triangles(mesh.triangles);
  try {
    std::error_code error;
    fs::create_directories(file.parent_path(), error);
    cache_file::write_atomically(w.finish(), file);
  } catch (const std::exception&) {
  }
}

// What can be refused before assimp reads the file: missing, not regular, empty, too large, a
// binary STL declaring too many triangles. MeshError says what, without the file.
static std::string too_many_triangles(long triangles, const MeshLoadOptions& options) {
  return "it has " + std::to_string(triangles) + " triangles, more than the limit of " +
         std::to_string(options.max_triangles) +
         " (nsq simplifies large meshes itself, but not beyond this)";
}

static void check_before_reading(const fs::path& path, const MeshLoadOptions& options) {
  std::error_code error;
  if (!fs::exists(path, error)) throw MeshError("no such mesh file");
  if (!fs::is_regular_file(path, error)) throw MeshError("not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw MeshError("cannot read the file size: " + error.message());
  if (bytes == 0) throw MeshError("the file is empty");
  if (bytes > options.max_file_bytes) {
    throw MeshError("the file has " + std::to_string(bytes) + " bytes, more than the limit of " +
                    std::to_string(options.max_file_bytes));
  }
  if (const long declared = binary_stl_triangles(path, bytes); declared > options.max_triangles)
    throw MeshError(too_many_triangles(declared, options));
}

// The reader module (collision/assimp_reader.hpp), opened once: beside the program or library
// this code is in (an installed Python module has it beside itself), else where the build put
// it. Throws MeshError when it is nowhere.
static assimp_reader::ReadFunction reader() {
  static const std::pair<assimp_reader::ReadFunction, std::string> loaded = [] {
    constexpr const char* kName = "libnsq_assimp_reader.so";
    std::vector<fs::path> candidates;
    Dl_info info;
    if (dladdr(reinterpret_cast<void*>(&read_unscaled_mesh), &info) != 0 &&
        info.dli_fname != nullptr && std::string(info.dli_fname).find('/') != std::string::npos)
      candidates.push_back(fs::path(info.dli_fname).parent_path() / kName);
    std::error_code error;
    const fs::path program = fs::read_symlink("/proc/self/exe", error);
    if (!error) candidates.push_back(program.parent_path() / kName);
    candidates.emplace_back(NSQ_ASSIMP_READER_BUILD_PATH);
    std::string tried;
    for (const fs::path& candidate : candidates) {
      if (!fs::exists(candidate, error)) {
        tried += " " + candidate.string();
        continue;
      }
      void* module = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      void* entry = module != nullptr ? dlsym(module, assimp_reader::kEntryPoint) : nullptr;
      if (entry != nullptr)
        return std::make_pair(reinterpret_cast<assimp_reader::ReadFunction>(entry), std::string());
      const char* why = dlerror();
      return std::make_pair(assimp_reader::ReadFunction{nullptr},
                            "the mesh reader " + candidate.string() +
                                " cannot be opened: " + (why != nullptr ? why : "no entry point"));
    }
    return std::make_pair(
        assimp_reader::ReadFunction{nullptr},
        std::string("the mesh reader ") + kName + " is not installed (looked for" + tried + ")");
  }();
  if (loaded.first == nullptr) throw MeshError(loaded.second);
  return loaded.first;
}

// The file's triangles through assimp, with points and lines dropped (counted) and the checks
// that need no options. Throws MeshError naming the file.
static TriangleMesh assimp_read(const std::string& source) {
  const auto fail = [&](const std::string& what) { return MeshError(source + ": " + what); };
  assimp_reader::ReadResult read;
  try {
    reader()(source.c_str(), read);
  } catch (const MeshError& e) {
    throw fail(e.what());
  }
  if (!read.error.empty()) throw fail(read.error);
  if (read.bad_indices > 0) {
    throw fail(std::to_string(read.bad_indices) + " faces name vertices that do not exist");
  }
  if (read.triangles.empty()) {
    throw fail(read.non_triangles > 0 ? "the file holds no triangles, only " +
                                            std::to_string(read.non_triangles) + " points or lines"
                                      : std::string("the file holds no triangles"));
  }
  TriangleMesh mesh;
  mesh.source = source;
  mesh.vertices = std::move(read.vertices);
  mesh.triangles = std::move(read.triangles);
  if (read.non_triangles > 0) {
    // Points and lines bound no solid: drop them and the vertices only they used.
    mesh.dropped_non_triangles = read.non_triangles;
    drop_unused_vertices(mesh);
  }
  return mesh;
}

TriangleMesh read_unscaled_mesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string source = path.string();
  const auto fail = [&](const std::string& what) { return MeshError(source + ": " + what); };
  try {
    check_before_reading(path, options);
  } catch (const MeshError& e) {
    throw fail(e.what());
  }
  refuse_formats_assimp_fails_on(path, source);

  // What assimp read from a file of the same bytes and kind, in an earlier process: assimp's
  // OBJ reader alone clears and fills a 16 MiB buffer per file, most of a short run's start-up.
  const fs::path cached = read_cache_file(path);
  TriangleMesh mesh;
  if (cached.empty() || !read_cached_mesh(cached, mesh)) {
    mesh = assimp_read(source);
    if (!cached.empty()) write_cached_mesh(mesh, cached);
  }
  mesh.source = source;
  if (mesh.dropped_non_triangles > 0) {
    core::say_once(source + ": " + std::to_string(mesh.dropped_non_triangles) +
                   " point or line elements dropped; the " + std::to_string(mesh.triangles.size()) +
                   " triangles are used");
  }
  if (static_cast<long>(mesh.triangles.size()) > options.max_triangles)
    throw fail(too_many_triangles(static_cast<long>(mesh.triangles.size()), options));
  return mesh;
}

TriangleMesh scale_mesh(TriangleMesh mesh, const Eigen::Vector3d& scale) {
  const auto fail = [&](const std::string& what) { return MeshError(mesh.source + ": " + what); };
  if (!scale.allFinite() || !(scale.array() > 0).all()) {
    throw fail("the scale must be finite and > 0 on every axis");
  }
  for (Eigen::Vector3d& v : mesh.vertices) {
    v = scale.cwiseProduct(v);
    if (!v.allFinite()) throw fail("a vertex is not finite (NaN or infinite)");
  }

  weld(mesh);
  // Zero-area triangles carry no surface; drop them and keep count.
  const Eigen::Vector3d extent = mesh.max_corner() - mesh.min_corner();
  const double area_tolerance = 1e-14 * extent.squaredNorm();
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const double twice_area = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm();
    if (twice_area > area_tolerance) {
      kept.push_back(t);
    } else {
      ++mesh.dropped_degenerate;
    }
  }
  mesh.triangles.swap(kept);
  if (mesh.triangles.empty()) throw fail("degenerate: every triangle has zero area");
  if ((extent.array() <= 1e-9 * extent.maxCoeff()).any()) {
    throw fail("degenerate: the mesh is flat (no extent along some axis)");
  }
  return mesh;
}

TriangleMesh load_mesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  // The same file with the same options is read once per process (a run reads each link mesh
  // for the checks, the physics and the distances; assimp clears a 16 MB buffer per OBJ file).
  // The key holds the file's size and modification time, so an edited file is read again.
  if (!options.scale.allFinite() || !(options.scale.array() > 0).all()) {
    throw MeshError(path.string() + ": the scale must be finite and > 0 on every axis");
  }
  std::error_code error;
  const auto bytes = fs::file_size(path, error);
  const auto modified = fs::last_write_time(path, error);
  if (error) return scale_mesh(read_unscaled_mesh(path, options), options.scale);
  std::string key = fs::absolute(path).lexically_normal().string();
  const auto add = [&key](const void* data, size_t size) {
    key.append(static_cast<const char*>(data), size);
  };
  add(&bytes, sizeof bytes);
  const auto ticks = modified.time_since_epoch().count();
  add(&ticks, sizeof ticks);
  add(options.scale.data(), 3 * sizeof(double));
  add(&options.max_file_bytes, sizeof options.max_file_bytes);
  add(&options.max_triangles, sizeof options.max_triangles);
  static std::mutex mutex;
  static std::map<std::string, TriangleMesh> loaded;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto found = loaded.find(key);
    if (found != loaded.end()) {
      TriangleMesh copy = found->second;
      copy.source = path.string();
      return copy;
    }
  }
  TriangleMesh mesh = scale_mesh(read_unscaled_mesh(path, options), options.scale);
  const std::lock_guard<std::mutex> lock(mutex);
  loaded.emplace(key, mesh);
  return mesh;
}

}  // namespace nsq::collision
