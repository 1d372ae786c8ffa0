#include "app/report/obstacle_preparation_json.hpp"

namespace nsq::app {

nlohmann::json obstacle_preparations(const collision::Scene& scene) {
  nlohmann::json list = nlohmann::json::array();
  for (int o = 0; o < scene.obstacle_count(); ++o) {
    const collision::Geometry& geometry = scene.obstacle(o);
    const collision::PreparedMesh* p = geometry.preparation();
    if (p == nullptr) {
      list.push_back(
          {{"kind", geometry.convex() ? "convex" : "bvh"}, {"parts", geometry.part_count()}});
      continue;
    }
    list.push_back({{"kind", p->kind_name()},
                    {"decomposer", p->decomposer},
                    {"parts", p->parts.size()},
                    {"concavity_bound_m", p->concavity_bound},
                    {"simplification_error_m", p->simplification_error},
                    {"source_triangles", p->source_triangles},
                    {"triangles", p->mesh.triangles.size()},
                    {"preparation_s", p->seconds},
                    {"load_s", p->load_seconds},
                    {"origin", p->origin},
                    {"cache_key", p->key}});
  }
  return list;
}

}  // namespace nsq::app
