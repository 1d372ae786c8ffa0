#pragma once
// File loaders for the fuzz targets that load each file once per process: the result of a
// load (the model, the mesh, or the error's message) is kept under a key made of the path and
// every option the loader takes, so that an input naming the Panda costs a lookup and a copy
// instead of urdfdom and assimp under AddressSanitizer. A mesh is kept as read, before its scale
// (collision/mesh_file.hpp), so that an input changing an obstacle's scale costs no new read. The
// files do not change while a fuzzer runs (the inputs are the scenario and sweep texts), so a kept
// result is the result.

#include <map>
#include <optional>
#include <string>

#include "app/files/file_loaders.hpp"

namespace nsq::fuzz {

/// Loads that are kept; one instance lives for the whole fuzzing process.
class RememberedFiles {
 public:
  /// Loaders reading through this object (which must outlive them).
  app::FileLoaders loaders();

  /// At most this many results of each kind are kept (a fuzzer makes up paths and options
  /// without end); past it the memory starts again empty.
  static constexpr size_t kMaxKept = 256;

 private:
  template <typename T>
  struct Kept {
    std::optional<T> value;  ///< the load's result, or none when it threw
    std::string error;       ///< the exception's message when it threw
  };
  std::map<std::string, Kept<core::Model>> models_;
  std::map<std::string, Kept<collision::TriangleMesh>> meshes_;
  std::map<std::string, Kept<bool>> link_meshes_;
};

}  // namespace nsq::fuzz
