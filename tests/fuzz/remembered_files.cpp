#include "remembered_files.hpp"

#include <sstream>

#include <utility>
#include "collision/mesh_file.hpp"

namespace nsq::fuzz {
namespace {

// The kept result under `key`, loading it first when it is not kept; a kept failure is thrown
// again as the same exception type with the same message.
template <typename Error, typename Kept, typename Load>
auto recall_kept(std::map<std::string, Kept>& memory, const std::string& key, Load load) {
  auto it = memory.find(key);
  if (it == memory.end()) {
    if (memory.size() >= RememberedFiles::kMaxKept) memory.clear();
    Kept kept;
    try {
      kept.value = load();
    } catch (const Error& e) {
      kept.error = e.what();
    }
    it = memory.emplace(key, std::move(kept)).first;
  }
  if (!it->second.value) throw Error(it->second.error);
  return *it->second.value;
}

// Numbers in keys are written exactly (hexadecimal floating point).
std::ostringstream key_stream() {
  std::ostringstream out;
  out << std::hexfloat;
  return out;
}

std::string urdf_key(const std::filesystem::path& path, const core::UrdfOptions& o) {
  std::ostringstream key = key_stream();
  key << path.string() << '\n' << o.ee.has_value() << (o.ee ? *o.ee : "") << '\n';
  for (const auto& [joint, value] : o.locked)
    key << joint << '=' << value << '\n';
  for (const std::filesystem::path& folder : o.package_path)
    key << folder.string() << '\n';
  key << o.require_meshes << ' ' << o.max_file_bytes;
  return key.str();
}

// What read_unscaled_mesh reads of the options (the scale is applied after it).
std::string mesh_key(const std::filesystem::path& path, const collision::MeshLoadOptions& o) {
  return path.string() + '\n' + std::to_string(o.max_file_bytes) + ' ' +
         std::to_string(o.max_triangles);
}

// What check_link_meshes reads of a model: each collision mesh's path and scale.
std::string link_meshes_key(const core::Model& model) {
  std::ostringstream key = key_stream();
  key << model.source << '\n';
  for (const core::Link& link : model.links) {
    for (const core::CollisionGeometry& g : link.collisions) {
      if (g.kind != core::CollisionGeometry::Kind::kMesh) continue;
      key << link.name << ' ' << g.mesh_path << ' ' << g.mesh_scale.x() << ' ' << g.mesh_scale.y()
          << ' ' << g.mesh_scale.z() << '\n';
    }
  }
  return key.str();
}

}  // namespace

app::FileLoaders RememberedFiles::loaders() {
  app::FileLoaders files;
  files.urdf = [this](const std::filesystem::path& path, const core::UrdfOptions& options) {
    return recall_kept<core::ModelError>(models_, urdf_key(path, options),
                                         [&] { return core::load_urdf(path, options); });
  };
  files.mesh = [this](const std::filesystem::path& path,
                      const collision::MeshLoadOptions& options) {
    // As load_mesh: the scale checked first, then the file read (kept unscaled), then scaled.
    if (!options.scale.allFinite() || !(options.scale.array() > 0).all()) {
      return collision::load_mesh(path, options);  // throws the scale's error
    }
    return collision::scale_mesh(recall_kept<collision::MeshError>(
                                     meshes_, mesh_key(path, options),
                                     [&] { return collision::read_unscaled_mesh(path, options); }),
                                 options.scale);
  };
  files.link_meshes = [this](const core::Model& model) {
    recall_kept<collision::MeshError>(link_meshes_, link_meshes_key(model), [&] {
      collision::check_link_meshes(model);
      return true;
    });
  };
  return files;
}

}  // namespace nsq::fuzz
