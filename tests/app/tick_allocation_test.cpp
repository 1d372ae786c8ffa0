// A closed-loop tick allocates nothing in steady state (DESIGN.md §2): the scene query, the
// controller, the Bullet step and the obstacles' motion (app::ClosedLoop::tick), and the run
// loop's metrics and time-series logging around it (app::run_scenario), counted by
// tests/allocation_counter.hpp: operator new (the standard library, FCL) and Bullet's
// btAlignedAlloc both end in the malloc it wraps, so every heap allocation of the libraries as
// compiled is seen.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "allocation_counter.hpp"
#include "app/sim/closed_loop.hpp"
#include "app/sim/run.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

using test::allocations_during;

class TickAllocation : public ::testing::Test {
 protected:
  void SetUp() override { NSQ_SKIP_WITHOUT_ALLOCATION_COUNTING(); }
};

TEST_F(TickAllocation, TheCounterSeesMallocAndNew) {
  // Guards the test itself: both routes must be counted (volatile: kept by the compiler).
  void* volatile raw = nullptr;
  double* volatile array = nullptr;
  const long counted = allocations_during([&] {
    raw = std::malloc(64);
    array = new double[8];
  });
  std::free(raw);
  delete[] array;
  EXPECT_EQ(counted, 2);
}

// Ticks not counted: Bullet's first step sizes its scratch, and its broadphase settles the
// pairs of the initial poses over the first two steps.
constexpr long kWarmUpTicks = 2;

// Runs `scenario` tick by tick (every tenth with the query of a logged sample) and
// counts each tick's allocations after the warm-up. Returns the ticks that allocated although
// Bullet created no broadphase pair in them; a new pair is the one event at which Bullet
// allocates (the pair's collision algorithm, see World::pairs_created) and is reported in
// `ticks_with_new_pairs`.
struct TickCount {
  long ticks = 0;
  long allocating_ticks = 0;  // allocated without a new Bullet pair
  long allocations = 0;       // in those ticks
  long first_allocating_tick = -1;
  long ticks_with_new_pairs = 0;
  long active_ticks = 0;  // ticks with a link within ρ_0
};

TickCount count_tick_allocations(const Scenario& scenario, AvoidanceMode mode) {
  ClosedLoop loop(scenario, mode);
  TickCount count;
  count.ticks = std::lround(scenario.simulation.duration / scenario.simulation.dt);
  for (long k = 0; k < count.ticks; ++k) {
    const long pairs_before = loop.world().pairs_created();
    const long used = allocations_during([&] { loop.tick(k % 10 == 0); });
    const bool new_pairs = loop.world().pairs_created() != pairs_before;
    count.active_ticks += loop.control().active.empty() ? 0 : 1;
    if (k < kWarmUpTicks) continue;
    count.ticks_with_new_pairs += new_pairs ? 1 : 0;
    if (used == 0 || new_pairs) continue;
    ++count.allocating_ticks;
    count.allocations += used;
    if (count.first_allocating_tick < 0) count.first_allocating_tick = k;
  }
  return count;
}

TEST_F(TickAllocation, ThreeMovingObstaclesTicksAllocateNothing) {
  // The benchmarks' setting: three obstacles oscillating near links 3, 4 and 7, the field
  // acting on all three, Bullet's pairs all made in the warm-up. Strictly nothing allocates.
  const Scenario scenario = load_scenario(test::source_path("tests/bench/three_obstacles.yaml"));
  for (const AvoidanceMode mode : {AvoidanceMode::kProjected, AvoidanceMode::kUnprojected}) {
    const TickCount count = count_tick_allocations(scenario, mode);
    EXPECT_EQ(count.allocating_ticks, 0)
        << count.allocations << " allocations, the first in tick " << count.first_allocating_tick;
    EXPECT_EQ(count.ticks_with_new_pairs, 0);
    EXPECT_EQ(count.active_ticks, count.ticks);
  }
}

TEST_F(TickAllocation, StiffnessProjectorTicksAllocateNothing) {
  // The same setting under the stiffness-consistent projector with a full joint stiffness K_q.
  Scenario scenario = load_scenario(test::source_path("tests/bench/three_obstacles.yaml"));
  scenario.controller.projector = core::ProjectorKind::kStiffness;
  core::JointMatrix& k = scenario.controller.projector_options.stiffness;
  k = Eigen::VectorXd::LinSpaced(7, 600.0, 50.0).asDiagonal();
  k(1, 2) = k(2, 1) = 40.0;
  const TickCount count = count_tick_allocations(scenario, AvoidanceMode::kProjected);
  EXPECT_EQ(count.allocating_ticks, 0)
      << count.allocations << " allocations, the first in tick " << count.first_allocating_tick;
  EXPECT_EQ(count.active_ticks, count.ticks);
}

TEST_F(TickAllocation, Fig5TicksAllocateOnlyWhenBulletMakesANewPair) {
  // The paper's scenario, projected: the sphere comes from 20 cm away, so Bullet's broadphase
  // meets it on the way (a few ticks); no contact, so no penetration query (FCL's EPA
  // allocates, see SceneQuery tests).
  const Scenario scenario =
      load_scenario(test::source_path("scenarios/paper/fig5_approach_link4.yaml"));
  const TickCount count = count_tick_allocations(scenario, AvoidanceMode::kProjected);
  EXPECT_EQ(count.allocating_ticks, 0)
      << count.allocations << " allocations, the first in tick " << count.first_allocating_tick;
  EXPECT_LE(count.ticks_with_new_pairs, 10);
  EXPECT_GT(count.active_ticks, count.ticks / 2);
}

TEST_F(TickAllocation, TrackingTaskTicksAllocateNothing) {
  // The Fig. 4 sine: the tracking task's Jacobian, quality, projected force and basis alignment
  // every tick, in both modes; no obstacles, so Bullet makes no pair.
  const Scenario scenario = load_scenario(test::source_path("scenarios/paper/fig4_sine_y.yaml"));
  for (const AvoidanceMode mode : {AvoidanceMode::kProjected, AvoidanceMode::kUnprojected}) {
    const TickCount count = count_tick_allocations(scenario, mode);
    EXPECT_EQ(count.allocating_ticks, 0)
        << count.allocations << " allocations, the first in tick " << count.first_allocating_tick;
  }
}

TEST_F(TickAllocation, TrackingRunLoopDoesNotAllocatePerTick) {
  // run_scenario records the tracking signals at every tick for the response metrics: into
  // vectors reserved once, so a longer run allocates no more.
  Scenario scenario = load_scenario(test::source_path("scenarios/paper/fig4_step_z.yaml"));
  const fs::path dir =
      fs::temp_directory_path() / ("nsq_tick_allocation_tracking_" + std::to_string(::getpid()));
  RunOptions options;
  options.out_dir = dir;
  const auto run_for = [&](double duration) {
    scenario.simulation.duration = duration;
    return allocations_during([&] { run_scenario(scenario, AvoidanceMode::kProjected, options); });
  };
  run_for(0.1);
  const long short_run = run_for(2.0);
  const long long_run = run_for(4.0);
  fs::remove_all(dir);
  EXPECT_GT(short_run, 0);
  EXPECT_LE(std::abs(long_run - short_run), 2) << short_run << " vs " << long_run;
}

TEST_F(TickAllocation, RunLoopWithLoggingDoesNotAllocatePerTick) {
  // run_scenario as `nsq run` calls it, writing the time series: its allocations (building the
  // loop, the CSV header, writing the files) must not grow with the number of ticks and logged
  // rows. Doubling the duration adds 3000 ticks and 300 rows.
  Scenario scenario = load_scenario(test::source_path("tests/bench/three_obstacles.yaml"));
  const fs::path dir =
      fs::temp_directory_path() / ("nsq_tick_allocation_" + std::to_string(::getpid()));
  RunOptions options;
  options.out_dir = dir;
  const auto run_for = [&](double duration) {
    scenario.simulation.duration = duration;
    return allocations_during([&] { run_scenario(scenario, AvoidanceMode::kProjected, options); });
  };
  run_for(0.1);  // the first run's one-time allocations (library statics) are not counted
  const long short_run = run_for(3.0);
  const long long_run = run_for(6.0);
  fs::remove_all(dir);
  EXPECT_GT(short_run, 0);  // building the loop does allocate
  // A constant couple of slack: summary.json's text may cross a string-capacity step.
  EXPECT_LE(std::abs(long_run - short_run), 2) << short_run << " vs " << long_run;
}

}  // namespace
}  // namespace nsq::app
