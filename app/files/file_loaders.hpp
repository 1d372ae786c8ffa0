#pragma once
// The file boundary of the scenario and sweep readers: every file a scenario names (the URDF,
// the robot's collision meshes, obstacle meshes) is opened through a FileLoaders. The readers
// use the real loaders; the fuzz targets (tests/fuzz) pass loaders that remember each file's
// result, so that an input costs the reading of its text, not the parsing of the Panda and
// its meshes again.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/files/sweep.hpp"
#include "collision/mesh.hpp"
#include "collision/scene.hpp"
#include "core/urdf_loader.hpp"

namespace nsq::app {

/// How the readers open the files a scenario names. Each function throws as the loader it
/// stands for does (core::ModelError, collision::MeshError).
struct FileLoaders {
  std::function<core::Model(const std::filesystem::path&, const core::UrdfOptions&)> urdf =
      [](const std::filesystem::path& path, const core::UrdfOptions& options) {
        return core::load_urdf(path, options);
      };
  std::function<collision::TriangleMesh(const std::filesystem::path&,
                                        const collision::MeshLoadOptions&)>
      mesh = [](const std::filesystem::path& path, const collision::MeshLoadOptions& options) {
        return collision::load_mesh(path, options);
      };
  /// collision::check_link_meshes: every collision mesh of the model loads.
  std::function<void(const core::Model&)> link_meshes = [](const core::Model& model) {
    collision::check_link_meshes(model);
  };
};

/// load_scenario on the file's text, opening the files it names through `files`. `path` names
/// the file in errors and its folder is where relative paths start; it is not read.
Scenario parse_scenario(const std::string& content, const std::filesystem::path& path,
                        const FileLoaders& files);

/// load_scenario, opening the files the scenario names through `files`.
Scenario load_scenario(const std::filesystem::path& path, const FileLoaders& files);

/// load_sweep on the sweep file's text; the base scenario is read from its file, and the files
/// both name are opened through `files`.
Sweep parse_sweep(const std::string& content, const std::filesystem::path& path,
                  const FileLoaders& files);

struct ScenarioOverride;
/// parse_sweep with `base_overrides` applied to the base scenario (load_sweep's overload).
Sweep parse_sweep(const std::string& content, const std::filesystem::path& path,
                  const FileLoaders& files, const std::vector<ScenarioOverride>& base_overrides);

/// sweep_variant, loading a changed obstacle mesh through `files`.
Scenario sweep_variant(const Sweep& sweep, const std::vector<SweepValue>& point, size_t index,
                       const FileLoaders& files);

}  // namespace nsq::app
