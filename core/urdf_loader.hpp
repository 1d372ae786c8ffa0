#pragma once
// Loading a core::Model from a URDF file through urdfdom.

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace nsq::core {

/// A robot description that cannot be loaded. The message names the file and what is wrong.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct UrdfOptions {
  /// Folders searched for `package://NAME/...` before NSQ_PACKAGE_PATH and ROS_PACKAGE_PATH.
  std::vector<std::filesystem::path> package_path;
  /// Check that every mesh file a collision element names exists.
  bool require_meshes = true;
  /// Larger URDF files are refused before parsing (bytes; a robot description is KiB).
  std::uintmax_t max_file_bytes = 8ull << 20;
};

/// Loads the URDF at `path`. Revolute, continuous and prismatic joints become movable joints;
/// fixed joints merge their child into the parent's body. Throws ModelError naming `path` for
/// a missing, unreadable or too large file, invalid XML or URDF, unsupported joints (floating,
/// planar, mimic), a zero or non-finite axis, non-finite origins, limits or damping, invalid
/// inertials (mass not > 0, inertia not positive definite or breaking the triangle
/// inequality), and mesh URIs that do not resolve to an existing file.
Model load_urdf(const std::filesystem::path& path, const UrdfOptions& options = {});

/// Same, from URDF text; `source` names it in errors and relative mesh URIs resolve from
/// `base_dir`.
Model load_urdf_string(const std::string& xml, const std::string& source,
                       const std::filesystem::path& base_dir, const UrdfOptions& options = {});

/// Resolves a URDF mesh URI: a path relative to `base_dir`, an absolute path, `file://PATH`,
/// or `package://NAME/REST` through `options.package_path`, then the colon-separated
/// NSQ_PACKAGE_PATH and ROS_PACKAGE_PATH. A search-path entry matches when it is the package
/// folder itself (its last component is NAME) or contains a NAME folder. Throws ModelError
/// naming `source` and the URI when nothing matches.
std::filesystem::path resolve_mesh_uri(const std::string& uri, const std::string& source,
                                       const std::filesystem::path& base_dir,
                                       const UrdfOptions& options = {});

}  // namespace nsq::core
