// Benchmarks of one control tick (DESIGN.md §7) and of its parts, in the setting of
// three_obstacles.yaml: the Bullet step, the controller, and the whole closed loop. The scene
// query is in scene_bench.cpp. `make bench` runs them (Release) and writes build/bench.json.

#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <memory>

#include "app/sim/closed_loop.hpp"
#include "app/sim/world.hpp"
#include "bench_setting.hpp"
#include "collision/convex_hull.hpp"
#include "core/avoidance_controller.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

namespace {

using namespace nsq;

// Ticks between restarts from the initial state, so that the arm, pushed away by the field,
// stays near the obstacles (1 s of simulated time; the restart itself costs ~1 µs in all).
constexpr long kTicksPerRun = 1000;

// One Bullet step of the arm with the three (convex) obstacles near it, torques held at g(q0).
void BM_BulletStep(benchmark::State& state) {
  const app::Scenario& scenario = bench::three_obstacles();
  const core::Model& model = scenario.model;
  app::WorldOptions options;
  options.time_step = scenario.simulation.dt;
  app::World world(model, options);
  const std::vector<Eigen::Isometry3d> poses = bench::initial_obstacle_poses(scenario);
  for (size_t o = 0; o < scenario.obstacles.size(); ++o)
    world.add_obstacle(scenario.obstacles[o].mesh, poses[o],
                       collision::is_convex(scenario.obstacles[o].mesh));
  core::Data data(model);
  core::forward_kinematics(model, data, scenario.robot.q0);
  const Eigen::VectorXd tau = core::compute_gravity(model, data, scenario.simulation.gravity);
  long ticks = 0;
  for (auto _ : state) {
    if (ticks++ % kTicksPerRun == 0) world.set_state(scenario.robot.q0, scenario.robot.v0);
    world.step(tau);
  }
  state.counters["contacts"] = static_cast<double>(world.contacts().size());
}
BENCHMARK(BM_BulletStep);

// One Bullet step with the sphere pressed 5 mm into link 4's side (a contact every step),
// the link meshes as Bullet capsules (/1, WorldOptions::capsule_links) or as their 290-vertex
// convex hulls (/0, the default): what the capsule saves a tick that touches.
void BM_BulletStepTouching(benchmark::State& state) {
  const app::Scenario& scenario = bench::three_obstacles();
  const core::Model& model = scenario.model;
  app::WorldOptions options;
  options.time_step = scenario.simulation.dt;
  options.capsule_links = state.range(0) != 0;
  app::World world(model, options);
  core::Data data(model);
  core::forward_kinematics(model, data, scenario.robot.q0);
  const Eigen::Isometry3d link4 = core::link_pose(model, data, model.link_index("panda_link4"));
  const collision::TriangleMesh& sphere = scenario.obstacles[0].mesh;  // 5 cm, 642 vertices
  world.add_obstacle(sphere, link4 * Eigen::Translation3d(0.06 + 0.05 - 0.005, 0, 0.02), true);
  const Eigen::VectorXd tau = core::compute_gravity(model, data, scenario.simulation.gravity);
  long ticks = 0, contacts = 0;
  constexpr long kTicksPerPress = 20;  // restarted before the contact pushes the arm away
  for (auto _ : state) {
    if (ticks++ % kTicksPerPress == 0) world.set_state(scenario.robot.q0, scenario.robot.v0);
    world.step(tau);
    contacts += static_cast<long>(world.contacts().size());
  }
  state.counters["contacts"] = static_cast<double>(contacts) / static_cast<double>(ticks);
}
BENCHMARK(BM_BulletStepTouching)->Arg(0)->Arg(1);

// The controller's tick at q0 (at the joint speeds `v`, the scenario's v0 by default) with
// `proximities`, timed: the pose held and every tick from the last one's torque, as a run ticks.
// Returns the last tick's state for the counters.
core::ControllerData time_controller_ticks(benchmark::State& state, const app::Scenario& scenario,
                                           const core::ControllerOptions& options,
                                           const std::vector<core::LinkProximity>& proximities,
                                           const Eigen::VectorXd* v = nullptr) {
  const core::Model& model = scenario.model;
  const int ee = model.link_index(scenario.robot.ee);
  const Eigen::VectorXd& speeds = v != nullptr ? *v : scenario.robot.v0;
  core::ControllerData data(model);
  core::hold_current_pose(model, ee, data, scenario.robot.q0);
  for (auto _ : state) {
    core::compute_control(model, ee, options, data, scenario.robot.q0, speeds, proximities,
                          scenario.simulation.dt);
    benchmark::DoNotOptimize(data.tau.data());
  }
  return data;
}

// Everything the controller does in a tick with the setting's link–obstacle pairs within ρ_0
// (kinematics, dynamics, J̇_P q̇, projector, NSQ per active pair, field, the joint-limit and
// torque-rate scales, torques), at q0.
void BM_ControllerTick(benchmark::State& state) {
  const app::Scenario scenario = bench::first_obstacles(static_cast<int>(state.range(0)));
  app::ClosedLoop loop(scenario, core::AvoidanceMode::kProjected);
  loop.tick();  // the scene query at q0 gives the pairs
  core::ControllerOptions options = scenario.controller;
  options.mode = core::AvoidanceMode::kProjected;
  const core::ControllerData data =
      time_controller_ticks(state, scenario, options, loop.proximities());
  state.counters["active_pairs"] = static_cast<double>(data.active.size());
}
BENCHMARK(BM_ControllerTick)->Arg(3);

// The same tick under safety priority with every pair 12 mm away (fully activated: the yield
// solved for all of them), the yield keeping the joint bounds itself (1, the default) or scaled
// by the limit scale (0): what a tick costs while the arm yields.
void BM_ControllerTickYielding(benchmark::State& state) {
  const app::Scenario scenario = bench::first_obstacles(3);
  app::ClosedLoop loop(scenario, core::AvoidanceMode::kProjected);
  loop.tick();
  std::vector<core::LinkProximity> proximities = loop.proximities();
  for (core::LinkProximity& p : proximities)
    p.distance = 0.012;
  core::ControllerOptions options = scenario.controller;
  options.mode = core::AvoidanceMode::kProjected;
  options.priority.priority = core::Priority::kSafety;
  options.priority.yield_joint_bounds = state.range(0) != 0;
  const core::ControllerData data = time_controller_ticks(state, scenario, options, proximities);
  state.counters["active_pairs"] = static_cast<double>(data.active.size());
  state.counters["activation"] = data.activation;
}
BENCHMARK(BM_ControllerTickYielding)->Name("BM_ControllerTick/Yielding")->Arg(0)->Arg(1);

// The same tick with joints 1 and 6 at 0.995 of their velocity limits (opposite ways), past the
// override's 0.97, so that the joint-limit override acts every tick: through the braked joints'
// own motors (0, controller.limits.override_motors: own) or every motor's (1, the default: the
// projected-Newton least squares). What a tick costs while the override brakes.
void BM_ControllerTickOverride(benchmark::State& state) {
  const app::Scenario scenario = bench::first_obstacles(3);
  app::ClosedLoop loop(scenario, core::AvoidanceMode::kProjected);
  loop.tick();
  core::ControllerOptions options = scenario.controller;
  options.mode = core::AvoidanceMode::kProjected;
  options.limits.override_all_motors = state.range(0) != 0;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(scenario.model.nq());
  v[0] = 0.995 * scenario.model.joints[0].velocity_limit;
  v[5] = -0.995 * scenario.model.joints[5].velocity_limit;
  const core::ControllerData data =
      time_controller_ticks(state, scenario, options, loop.proximities(), &v);
  state.counters["override_Nm"] = data.tau_override.cwiseAbs().maxCoeff();
}
BENCHMARK(BM_ControllerTickOverride)->Name("BM_ControllerTick/Override")->Arg(0)->Arg(1);

// One whole tick as a run executes it (app::ClosedLoop::tick: obstacles moving, state read,
// kinematics, scene query cut off at ρ_0, controller, Bullet step), projected mode.
void BM_ClosedLoopTick(benchmark::State& state) {
  const app::Scenario scenario = bench::first_obstacles(static_cast<int>(state.range(0)));
  app::ClosedLoop loop(scenario, core::AvoidanceMode::kProjected);
  long active = 0, ticks = 0;
  for (auto _ : state) {
    if (loop.step() == kTicksPerRun) loop.restart();
    loop.tick();
    active += static_cast<long>(loop.control().active.size());
    ++ticks;
  }
  state.counters["active_pairs"] = static_cast<double>(active) / static_cast<double>(ticks);
}
BENCHMARK(BM_ClosedLoopTick)->Arg(3);

// The same three obstacles near the arm and N static ones far from it (1.2–1.8 m from the
// base, bench::with_far_obstacles), ticking as a run logging at 100 Hz does: every tenth tick
// is a logged sample, whose query also finds every link's nearest obstacle (the time series'
// clearance columns). A tick should cost what the near obstacles cost, whatever N.
void BM_ClosedLoopTickFar(benchmark::State& state) {
  const app::Scenario scenario = bench::with_far_obstacles(static_cast<int>(state.range(0)));
  app::ClosedLoop loop(scenario, core::AvoidanceMode::kProjected);
  constexpr long kLogEvery = 10;  // log_rate 100 Hz at dt 1 ms
  for (auto _ : state) {
    if (loop.step() == kTicksPerRun) loop.restart();
    loop.tick(loop.step() % kLogEvery == 0);
  }
  state.counters["obstacles"] = static_cast<double>(scenario.obstacles.size());
}
BENCHMARK(BM_ClosedLoopTickFar)->Name("BM_ClosedLoopTick/Far")->Arg(0)->Arg(8)->Arg(32)->Arg(64);

}  // namespace
