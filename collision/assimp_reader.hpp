#pragma once
// The part of the mesh loader that reads files through assimp. It is built as a module of its
// own (libnsq_assimp_reader.so) that collision/mesh.cpp opens on the first file the disk caches
// do not hold, so that a process whose meshes all come from the caches never loads assimp:
// loading and relocating it is about 9 ms of every process's start on this project's machine,
// measured with `perf stat -e task-clock` on an empty program linked with and without it (README
// "Performance").

#include <Eigen/Core>
#include <string>
#include <vector>

namespace nsq::collision::assimp_reader {

/// What the reader found in a file: every triangle of every mesh of its scene graph (vertices
/// transformed to the file's frame), the faces that were points or lines and those naming
/// vertices that do not exist, counted; `error` is non-empty when assimp could not read it.
struct ReadResult {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  int non_triangles = 0;
  int bad_indices = 0;
  std::string error;  ///< what went wrong, without the file's name
};

/// The module's entry point, `nsq_assimp_read`: reads `source`, never throws.
using ReadFunction = void (*)(const char* source, ReadResult& out);
inline constexpr const char* kEntryPoint = "nsq_assimp_read";

}  // namespace nsq::collision::assimp_reader
