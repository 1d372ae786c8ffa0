// libnsq_assimp_reader.so: a mesh file's triangles through assimp (collision/assimp_reader.hpp).

#include "collision/assimp_reader.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <stdexcept>

namespace {

// An internal check of assimp's that a file broke (ai_assert).
class AssimpAssertion : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace

// Debian's assimp 5.2 is built with its internal checks on (ASSIMP_BUILD_DEBUG), and the
// library's handler for a failed one aborts the process: a malformed PLY face list trips one in
// the triangulation step (found by tests/fuzz/fuzz_mesh: tests/data/mesh/bad/
// ply_face_list_assert.ply). This definition takes the library's place (the module comes before
// libassimp in the scope the dynamic linker binds libassimp's references in, as the program does
// when the reader is linked in) and throws instead, so that the file is refused like any other
// that cannot be read.
namespace Assimp {
void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char* file, int line) {
  throw AssimpAssertion(std::string("assimp's check '") + expression + "' failed (" + file + ":" +
                        std::to_string(line) + ")");
}
}  // namespace Assimp

namespace {

using nsq::collision::assimp_reader::ReadResult;

constexpr int kMaxNodeDepth = 256;  // a scene graph this deep is not a collision mesh

// Collects the meshes of the node tree; vertices are transformed by the node's world matrix.
// False when the tree is nested deeper than kMaxNodeDepth.
bool collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, ReadResult& out,
             int depth = 0) {
  if (depth > kMaxNodeDepth) return false;
  const aiMatrix4x4 world = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int offset = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = world * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) {
        ++out.non_triangles;
        continue;
      }
      if (face.mIndices[0] >= mesh.mNumVertices || face.mIndices[1] >= mesh.mNumVertices ||
          face.mIndices[2] >= mesh.mNumVertices) {
        ++out.bad_indices;
        continue;
      }
      out.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                                 offset + static_cast<int>(face.mIndices[1]),
                                 offset + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    if (!collect(scene, *node.mChildren[c], world, out, depth + 1)) return false;
  }
  return true;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void nsq_assimp_read(const char* source,
                                                                       ReadResult& out) {
  out = ReadResult{};
  try {
    Assimp::Importer importer;
    // Points and lines are kept apart (SortByPType) so that they can be reported.
    const aiScene* scene = nullptr;
    try {
      scene =
          importer.ReadFile(source, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                        aiProcess_SortByPType | aiProcess_ValidateDataStructure);
    } catch (const AssimpAssertion& e) {
      out.error = std::string("cannot be read as a mesh: ") + e.what();
      return;
    }
    if (scene == nullptr || scene->mRootNode == nullptr) {
      out.error = std::string("cannot be read as a mesh: ") + importer.GetErrorString();
      return;
    }
    if (!collect(*scene, *scene->mRootNode, aiMatrix4x4(), out)) {
      out = ReadResult{};
      out.error =
          "its scene graph is nested deeper than " + std::to_string(kMaxNodeDepth) + " levels";
    }
  } catch (const std::exception& e) {  // out of memory, say: the file is refused, not the run
    out = ReadResult{};
    out.error = std::string("cannot be read as a mesh: ") + e.what();
  }
}
