#pragma once
// How each obstacle of a scene was prepared (collision::PreparedMesh), as `nsq inspect --json`
// reports it under "obstacles".

#include <nlohmann/json.hpp>

#include "collision/scene.hpp"

namespace nsq::app {

/// One object per obstacle: kind ("convex", "decomposed", "simplified"), decomposer, parts,
/// concavity_bound_m, simplification_error_m, source_triangles, triangles (after
/// simplification), preparation_s (when computed), load_s (this process), origin ("computed",
/// "disk cache"), cache_key.
nlohmann::json obstacle_preparations(const collision::Scene& scene);

}  // namespace nsq::app
