#pragma once
// Loading a core::Model from a URDF file through urdfdom.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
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
  /// The reduced model's end effector (as a planning group or Pinocchio's buildReducedModel):
  /// the joints on the path from the root to this link are the model's joints; every other
  /// joint is locked (its links become rigid parts of the chain body they hang from). An empty
  /// name picks the chain's end: the last link before the tree first branches into several
  /// movable joints. No value (the default) keeps every joint of the tree.
  std::optional<std::string> ee;
  /// Values of locked joints (rad or m), within their limits; an unnamed locked joint is held
  /// at 0 clamped into its limits, a mimic joint at multiplier * master + offset.
  std::map<std::string, double> locked;
  /// Folders searched for `package://NAME/...` before NSQ_PACKAGE_PATH and ROS_PACKAGE_PATH.
  std::vector<std::filesystem::path> package_path;
  /// Check that every mesh file a collision element names exists.
  bool require_meshes = true;
  /// Larger URDF files are refused before parsing (bytes; a robot description is KiB).
  std::uintmax_t max_file_bytes = 8ull << 20;
};

/// Loads the URDF at `path`. Revolute, continuous and prismatic joints become movable joints;
/// fixed and locked joints (options.ee) merge their child into the parent's body. A link with
/// mass 0 is massless (its inertia is ignored; a note says so). Throws ModelError naming `path`
/// for a missing, unreadable or too large file, invalid XML or URDF, unsupported joints
/// (floating, planar; a mimic joint on the chain or in a full tree), a zero or non-finite axis,
/// non-finite origins, limits or damping, invalid inertials (mass negative or not finite,
/// inertia not positive definite or breaking the triangle inequality), bad `locked` entries
/// (unknown joint, on the chain, a mimic joint, outside the limits), and mesh URIs that do not
/// resolve to an existing file.
Model load_urdf(const std::filesystem::path& path, const UrdfOptions& options = {});

/// Same, from URDF text; `source` names it in errors and relative mesh URIs resolve from
/// `base_dir`.
Model load_urdf_string(const std::string& xml, const std::string& source,
                       const std::filesystem::path& base_dir, const UrdfOptions& options = {});

/// Resolves a URDF mesh URI: a path relative to `base_dir`, an absolute path, `file://PATH`,
/// or `package://NAME/REST` as ROS resolves it. The package is a folder holding a package.xml
/// whose <name> is NAME, searched to depth kPackageSearchDepth under each entry of
/// `options.package_path`, then the colon-separated NSQ_PACKAGE_PATH and ROS_PACKAGE_PATH;
/// then `share/NAME` under each AMENT_PREFIX_PATH entry; then an entry that is a folder named
/// NAME or holds one. When none matches, REST (then NAME/REST) is tried relative to `base_dir`
/// and each of its parents, as PyBullet does, and a note says so. Throws ModelError naming
/// `source`, the URI and every place it looked when nothing matches.
/// How deep below a package-path entry a package.xml is looked for (the entry itself is 0).
constexpr int kPackageSearchDepth = 4;

std::filesystem::path resolve_mesh_uri(const std::string& uri, const std::string& source,
                                       const std::filesystem::path& base_dir,
                                       const UrdfOptions& options = {});

}  // namespace nsq::core
