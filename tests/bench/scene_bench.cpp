// Benchmarks of the scene query (DESIGN.md §7 step 3) and of single link–obstacle pairs:
// the fast path against fcl::distance, and a non-convex obstacle as a convex decomposition
// against a BVH. `make bench` runs them (Release) and writes build/bench.json.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bench_setting.hpp"
#include "collision/scene.hpp"
#include "dented_sphere.hpp"

namespace {

using namespace nsq;

std::string asset(const std::string& relative) {
  return std::string(NSQ_SOURCE_DIR) + "/assets/" + relative;
}

collision::Shape mesh(const std::string& relative) {
  return collision::Shape::from_mesh(collision::load_mesh(asset(relative)));
}

Eigen::Isometry3d at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

// One tick's query in the benchmarks' setting (three_obstacles.yaml): the first `count` of
// the sphere, box and rock at their initial poses, the Panda at q0, the cutoff at ρ_0 as in
// app::ClosedLoop::tick (or infinity: every pair, what `nsq inspect` does).
void scene_query(benchmark::State& state, const std::vector<collision::Shape>& shapes,
                 const std::vector<Eigen::Isometry3d>& obstacle_poses, double cutoff) {
  const app::Scenario& scenario = bench::three_obstacles();
  const std::vector<Eigen::Isometry3d> link_poses = bench::initial_link_poses(scenario);
  const collision::Scene scene(scenario.model, shapes);
  collision::SceneData data(scene);
  collision::QueryOptions options;
  options.cutoff = cutoff;
  for (auto _ : state) {
    collision::compute_distances(scene, data, link_poses, obstacle_poses, options);
    benchmark::DoNotOptimize(data.nearest.data());
  }
  double nearest = std::numeric_limits<double>::infinity();
  int within_rho0 = 0;
  for (const collision::LinkObstacleDistance& d : data.pairs) {
    nearest = std::min(nearest, d.distance);
    within_rho0 += d.computed && d.distance < scenario.controller.field.rho0;
  }
  state.counters["pairs_computed"] = data.pairs_computed;
  state.counters["pairs_culled"] = data.pairs_culled;
  state.counters["pairs_within_rho0"] = within_rho0;
  state.counters["nearest_m"] = nearest;
}

void setting_query(benchmark::State& state, double cutoff) {
  const app::Scenario& scenario = bench::three_obstacles();
  const int count = static_cast<int>(state.range(0));
  std::vector<collision::Shape> shapes;
  for (int o = 0; o < count; ++o)
    shapes.push_back(collision::Shape::from_mesh(scenario.obstacles[o].mesh));
  std::vector<Eigen::Isometry3d> poses = bench::initial_obstacle_poses(scenario);
  poses.resize(count);
  scene_query(state, shapes, poses, cutoff);
}

void BM_SceneQuery(benchmark::State& state) {
  setting_query(state, bench::three_obstacles().controller.field.rho0);
}
BENCHMARK(BM_SceneQuery)->Arg(1)->Arg(3);

void BM_SceneQueryAllPairs(benchmark::State& state) {
  setting_query(state, std::numeric_limits<double>::infinity());
}
BENCHMARK(BM_SceneQueryAllPairs)->Arg(1)->Arg(3);

// The query with the three obstacles near the arm and N static ones far from it
// (bench::with_far_obstacles): cut off at ρ_0 (a tick), or also finding every link's nearest
// obstacle at any distance (a logged sample, QueryOptions::nearest_per_link).
void far_query(benchmark::State& state, bool nearest_per_link) {
  const app::Scenario scenario = bench::with_far_obstacles(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Isometry3d> link_poses = bench::initial_link_poses(scenario);
  std::vector<collision::Shape> shapes;
  for (const app::ObstacleSpec& obstacle : scenario.obstacles)
    shapes.push_back(collision::Shape::from_mesh(obstacle.mesh));
  const std::vector<Eigen::Isometry3d> poses = bench::initial_obstacle_poses(scenario);
  const collision::Scene scene(scenario.model, shapes);
  collision::SceneData data(scene);
  collision::QueryOptions options;
  options.cutoff = scenario.controller.field.rho0;
  options.nearest_per_link = nearest_per_link;
  for (auto _ : state) {
    collision::compute_distances(scene, data, link_poses, poses, options);
    benchmark::DoNotOptimize(data.nearest.data());
  }
  state.counters["pairs_computed"] = data.pairs_computed;
  state.counters["pairs_culled"] = data.pairs_culled;
}

void BM_SceneQueryFar(benchmark::State& state) {
  far_query(state, false);
}
BENCHMARK(BM_SceneQueryFar)->Name("BM_SceneQuery/Far")->Arg(0)->Arg(8)->Arg(32)->Arg(64);

void BM_SceneQueryNearestFar(benchmark::State& state) {
  far_query(state, true);
}
BENCHMARK(BM_SceneQueryNearestFar)
    ->Name("BM_SceneQueryNearestPerLink/Far")
    ->Arg(0)
    ->Arg(8)
    ->Arg(32)
    ->Arg(64);

// The same query with the rock replaced by the (non-convex) torus 6.5 cm from link 3: its
// decomposition (40 parts) dominates the query, which is why the setting leaves it out.
void BM_SceneQueryTorus(benchmark::State& state) {
  const app::Scenario& scenario = bench::three_obstacles();
  const std::vector<Eigen::Isometry3d> link_poses = bench::initial_link_poses(scenario);
  std::vector<collision::Shape> shapes = {collision::Shape::from_mesh(scenario.obstacles[0].mesh),
                                          collision::Shape::from_mesh(scenario.obstacles[1].mesh),
                                          mesh("obstacles/torus.obj")};
  std::vector<Eigen::Isometry3d> poses = bench::initial_obstacle_poses(scenario);
  poses[2] =
      at(link_poses[scenario.model.link_index("panda_link3")] * Eigen::Vector3d(0.0, 0.23, -0.14));
  scene_query(state, shapes, poses, scenario.controller.field.rho0);
}
BENCHMARK(BM_SceneQueryTorus)->Arg(3);

// The query of BM_SceneQuery/1 with the sphere replaced by the non-convex dented sphere of
// 2 000 triangles (tests/collision/dented_sphere.hpp) at half size (radius 5 cm, dents up to
// 1 cm), prepared as every obstacle is (collision::prepare_mesh: plane-cut parts), at the
// sphere's pose near link 4. README, "Obstacle meshes": at most 3 × BM_SceneQuery/1.
void BM_SceneQueryDented(benchmark::State& state) {
  const app::Scenario& scenario = bench::three_obstacles();
  collision::TriangleMesh dented = test::dented_sphere(50, 21);
  for (Eigen::Vector3d& v : dented.vertices)
    v *= 0.5;
  const std::vector<collision::Shape> shapes = {collision::Shape::from_mesh(dented)};
  std::vector<Eigen::Isometry3d> poses = bench::initial_obstacle_poses(scenario);
  poses.resize(1);
  const collision::Geometry geometry(shapes[0]);
  state.counters["parts"] = geometry.part_count();
  state.counters["concavity_bound_mm"] = geometry.concavity() * 1e3;
  scene_query(state, shapes, poses, scenario.controller.field.rho0);
}
BENCHMARK(BM_SceneQueryDented);

// One pair: the link-4 capsule mesh against an obstacle 5 cm away.
void pair(benchmark::State& state, const collision::Shape& obstacle,
          const collision::GeometryOptions& geometry, bool use_fcl_distance) {
  static const collision::Geometry link(mesh("panda/meshes/link4.obj"));
  const collision::Geometry other(obstacle, geometry);
  const Eigen::Isometry3d X_WB = at({0.06 + 0.05 + other.bounds().max().x(), 0.01, 0.02});
  collision::DistanceOptions options;
  options.use_fcl_distance = use_fcl_distance;
  collision::SignedDistance d;
  for (auto _ : state) {
    d = collision::signed_distance(link, Eigen::Isometry3d::Identity(), other, X_WB, options);
    benchmark::DoNotOptimize(d.distance);
  }
  state.counters["distance_m"] = d.distance;
  state.counters["parts"] = other.part_count();
}

const collision::GeometryOptions kDecomposition{};
collision::GeometryOptions bvh() {
  collision::GeometryOptions options;
  options.non_convex = collision::NonConvexMesh::kBvh;
  return options;
}

void BM_Pair_CapsuleMesh_SphereMesh(benchmark::State& s) {
  pair(s, mesh("obstacles/sphere.obj"), kDecomposition, false);
}
void BM_Pair_CapsuleMesh_SphereMesh_FclDistance(benchmark::State& s) {
  pair(s, mesh("obstacles/sphere.obj"), kDecomposition, true);
}
void BM_Pair_CapsuleMesh_Sphere(benchmark::State& s) {
  pair(s, collision::Shape::sphere(0.05), kDecomposition, false);
}
void BM_Pair_CapsuleMesh_Sphere_FclDistance(benchmark::State& s) {
  pair(s, collision::Shape::sphere(0.05), kDecomposition, true);
}
void BM_Pair_CapsuleMesh_Box(benchmark::State& s) {
  pair(s, collision::Shape::box(Eigen::Vector3d::Constant(0.1)), kDecomposition, false);
}
void BM_Pair_CapsuleMesh_Rock(benchmark::State& s) {
  pair(s, mesh("obstacles/rock.obj"), kDecomposition, false);
}
void BM_Pair_CapsuleMesh_Rock_FclDistance(benchmark::State& s) {
  pair(s, mesh("obstacles/rock.obj"), kDecomposition, true);
}
void BM_Pair_CapsuleMesh_Bracket_Decomposition(benchmark::State& s) {
  pair(s, mesh("obstacles/bracket.obj"), kDecomposition, false);
}
void BM_Pair_CapsuleMesh_Bracket_Bvh(benchmark::State& s) {
  pair(s, mesh("obstacles/bracket.obj"), bvh(), false);
}
void BM_Pair_CapsuleMesh_Torus_Decomposition(benchmark::State& s) {
  pair(s, mesh("obstacles/torus.obj"), kDecomposition, false);
}
void BM_Pair_CapsuleMesh_Torus_Bvh(benchmark::State& s) {
  pair(s, mesh("obstacles/torus.obj"), bvh(), false);
}
BENCHMARK(BM_Pair_CapsuleMesh_SphereMesh);
BENCHMARK(BM_Pair_CapsuleMesh_SphereMesh_FclDistance);
BENCHMARK(BM_Pair_CapsuleMesh_Sphere);
BENCHMARK(BM_Pair_CapsuleMesh_Sphere_FclDistance);
BENCHMARK(BM_Pair_CapsuleMesh_Box);
BENCHMARK(BM_Pair_CapsuleMesh_Rock);
BENCHMARK(BM_Pair_CapsuleMesh_Rock_FclDistance);
BENCHMARK(BM_Pair_CapsuleMesh_Bracket_Decomposition);
BENCHMARK(BM_Pair_CapsuleMesh_Bracket_Bvh);
BENCHMARK(BM_Pair_CapsuleMesh_Torus_Decomposition);
BENCHMARK(BM_Pair_CapsuleMesh_Torus_Bvh);

// Building the torus's decomposition (once per obstacle, at load time).
void BM_DecomposeTorus(benchmark::State& state) {
  const collision::TriangleMesh torus = collision::load_mesh(asset("obstacles/torus.obj"));
  for (auto _ : state)
    benchmark::DoNotOptimize(collision::convex_decomposition(torus).parts.size());
}
BENCHMARK(BM_DecomposeTorus)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
