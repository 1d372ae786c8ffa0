#include "collision/mesh.hpp"

#include "collision/mesh_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/notes.hpp"

namespace nsq::collision {
namespace {

// An internal check of assimp's that a file broke (ai_assert).
class AssimpAssertion : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace
}  // namespace nsq::collision

// Debian's assimp 5.2 is built with its internal checks on (ASSIMP_BUILD_DEBUG), and the
// library's handler for a failed one aborts the process: a malformed PLY face list trips one in
// the triangulation step (found by tests/fuzz/fuzz_mesh: tests/data/mesh/bad/
// ply_face_list_assert.ply). This definition takes the library's place (the program's own
// symbol is the one the dynamic linker binds) and throws instead, so that load_mesh refuses
// the file like any other it cannot read.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw nsq::collision::AssimpAssertion(std::string("assimp's check '") + expression +
                                        "' failed (" + file + ":" + std::to_string(line) + ")");
}
}  // namespace Assimp

namespace nsq::collision {
namespace {

namespace fs = std::filesystem;

// Collects the meshes of the node tree; vertices are transformed by the node's world matrix.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             const Eigen::Vector3d& scale, TriangleMesh& out, int& non_triangles, int& bad_indices,
             int depth = 0) {
  constexpr int kMaxNodeDepth = 256;  // a scene graph this deep is not a collision mesh
  if (depth > kMaxNodeDepth) {
    throw MeshError(std::string("its scene graph is nested deeper than ") +
                    std::to_string(kMaxNodeDepth) + " levels");
  }
  const aiMatrix4x4 world = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = world * mesh.mVertices[v];
      out.vertices.emplace_back(scale.x() * p.x, scale.y() * p.y, scale.z() * p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++non_triangles;
        continue;
      }
      if (face.mIndices[0] >= mesh.mNumVertices || face.mIndices[1] >= mesh.mNumVertices ||
          face.mIndices[2] >= mesh.mNumVertices) {
        ++bad_indices;
        continue;
      }
      out.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                 offset + static_cast<int>(face.mIndices[1]),
                                 offset + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    collect(scene, *node.mChildren[c], world, scale, out, non_triangles, bad_indices, depth + 1);
  }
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
  double defect = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    const double length = n.norm();
    if (length == 0.0) continue;
    const Eigen::Vector3d unit = n / length;
    for (const Eigen::Vector3d& v : mesh.vertices) {
      defect = std::max(defect, unit.dot(v - a));
    }
  }
  return defect;
}

bool is_convex(const TriangleMesh& mesh, double relative_tolerance) {
  const double diagonal = (mesh.max_corner() - mesh.min_corner()).norm();
  return convexity_defect(mesh) <= relative_tolerance * diagonal;
}

TriangleMesh read_unscaled_mesh(const std::filesystem::path& path, const MeshLoadOptions& options) {
  const std::string source = path.string();
  const auto fail = [&](const std::string& what) { return MeshError(source + ": " + what); };
  std::error_code error;
  if (!fs::exists(path, error)) throw fail("no such mesh file");
  if (!fs::is_regular_file(path, error)) throw fail("not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw fail("cannot read the file size: " + error.message());
  if (bytes == 0) throw fail("the file is empty");
  if (bytes > options.max_file_bytes) {
    throw fail("the file has " + std::to_string(bytes) + " bytes, more than the limit of " +
               std::to_string(options.max_file_bytes));
  }
  refuse_formats_assimp_fails_on(path, source);

  Assimp::Importer importer;
  // Points and lines are kept apart (SortByPType) so that they can be reported.
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(source, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                          aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  } catch (const AssimpAssertion& e) {
    throw fail(std::string("cannot be read as a mesh: ") + e.what());
  }
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw fail(std::string("cannot be read as a mesh: ") + importer.GetErrorString());
  }

  TriangleMesh mesh;
  mesh.source = source;
  int non_triangles = 0, bad_indices = 0;
  try {
    collect(*scene, *scene->mRootNode, aiMatrix4x4(), Eigen::Vector3d::Ones(), mesh, non_triangles,
            bad_indices);
  } catch (const MeshError& e) {
    throw fail(e.what());
  }
  if (bad_indices > 0) {
    throw fail(std::to_string(bad_indices) + " faces name vertices that do not exist");
  }
  if (mesh.triangles.empty()) {
    throw fail(non_triangles > 0 ? "the file holds no triangles, only " +
                                       std::to_string(non_triangles) + " points or lines"
                                 : std::string("the file holds no triangles"));
  }
  if (non_triangles > 0) {
    // Points and lines bound no solid: drop them and the vertices only they used.
    mesh.dropped_non_triangles = non_triangles;
    drop_unused_vertices(mesh);
    core::say_once(source + ": " + std::to_string(non_triangles) +
                   " point or line elements dropped; the " + std::to_string(mesh.triangles.size()) +
                   " triangles are used");
  }
  if (static_cast<long>(mesh.triangles.size()) > options.max_triangles) {
    throw fail("it has " + std::to_string(mesh.triangles.size()) +
               " triangles, more than the limit of " + std::to_string(options.max_triangles) +
               ": simplify it (a collision mesh needs hundreds)");
  }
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
  if (!options.scale.allFinite() || !(options.scale.array() > 0).all()) {
    throw MeshError(path.string() + ": the scale must be finite and > 0 on every axis");
  }
  return scale_mesh(read_unscaled_mesh(path, options), options.scale);
}

}  // namespace nsq::collision
