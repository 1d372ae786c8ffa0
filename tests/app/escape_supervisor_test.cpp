// Safety priority's planned escape (app/sim/escape_supervisor.hpp, avoidance.escape): the two
// sweep variants where the reactive yield let an obstacle touch the arm touch without it and are
// kept clear, within every limit, with it (one of them also with a controller model that is not
// the plant's); the prediction it acts on is the run's own future where the obstacle keeps its
// velocity; and where it never plans, a run is the same with it or without it.

#include "app/sim/escape_supervisor.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "app/files/scenario_overrides.hpp"
#include "app/files/sweep.hpp"
#include "app/sim/closed_loop.hpp"
#include "app/sim/run.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

Scenario variant(const std::string& sweep_file, int index) {
  const Sweep sweep = load_sweep(test::source_path("scenarios/sweeps/" + sweep_file));
  return sweep_variant(sweep, sweep_points(sweep).at(index), index);
}

void expect_within_limits(const RunSummary& s) {
  EXPECT_FALSE(s.reflex.has_value()) << s.reflex->limit << " " << s.reflex->joint;
  ASSERT_TRUE(s.max_joint_speed_ratio && s.max_torque_rate_ratio);
  EXPECT_LE(*s.max_joint_speed_ratio, 1.0);
  EXPECT_LE(*s.max_torque_rate_ratio, 1.0);
}

// approach_directions_safety's variant 53: a sphere head-on at link 4 at 0.2 m/s, which no
// reactive law tried moved the elbow out of (README "The planned escape"); and
// poses_and_links_safety's variant 47, projected, short of acceleration.
struct Case {
  const char* sweep;
  int index;
  AvoidanceMode mode;
};

class Escape : public ::testing::TestWithParam<Case> {};

TEST_P(Escape, KeepsClearWhereTheReactiveYieldTouches) {
  Scenario scenario = variant(GetParam().sweep, GetParam().index);
  ASSERT_EQ(scenario.controller.priority.priority, core::Priority::kSafety);
  ASSERT_TRUE(scenario.avoidance.escape.enabled);  // the default
  const RunSummary on = run_scenario(scenario, GetParam().mode, {});
  EXPECT_GT(on.min_clearance_m, 0.005);
  EXPECT_EQ(on.contact_steps, 0);
  EXPECT_GE(on.escapes, 1);
  EXPECT_GT(on.escape_time_s, 0.1);
  EXPECT_GE(on.task_yield_time_s, on.escape_time_s);  // the task is let go while escaping
  expect_within_limits(on);

  scenario.avoidance.escape.enabled = false;
  const RunSummary off = run_scenario(scenario, GetParam().mode, {});
  EXPECT_LT(off.min_clearance_m, 0.0);
  EXPECT_GT(off.contact_steps, 0);
  EXPECT_EQ(off.escapes, 0);
  EXPECT_EQ(off.escape_plans, 0);
}

INSTANTIATE_TEST_SUITE_P(
    SweepVariants, Escape,
    ::testing::Values(Case{"approach_directions_safety.yaml", 53, AvoidanceMode::kUnprojected},
                      Case{"approach_directions_safety.yaml", 53, AvoidanceMode::kProjected},
                      Case{"poses_and_links_safety.yaml", 47, AvoidanceMode::kProjected}));

// The prediction, the plan and the tracking are on the controller's model; with 5 % errors in its
// masses and inertias and a 0.5 kg payload on the plant it does not know (unknown_payload.yaml's
// errors), variant 53 still escapes within the limits (measured: 11.3 mm clear, speed 0.91 of
// its limit).
TEST(Escape, KeepsClearWithAModelThatIsNotThePlants) {
  const Sweep sweep = load_sweep(
      test::source_path("scenarios/sweeps/approach_directions_safety.yaml"),
      {parse_override("controller.model_error=0.05"),
       parse_override("controller.model_error_seed=7"), parse_override("robot.payload.mass=0.5")});
  const Scenario scenario = sweep_variant(sweep, sweep_points(sweep).at(53), 53);
  const RunSummary s = run_scenario(scenario, AvoidanceMode::kUnprojected, {});
  EXPECT_GT(s.min_clearance_m, 0.005);
  EXPECT_EQ(s.contact_steps, 0);
  EXPECT_GE(s.escapes, 1);
  expect_within_limits(s);
}

// The supervisor only reads until it follows a motion: a run that yields, and is predicted all
// along but never plans, is the same with it as without it.
TEST(Escape, ARunThatNeverPlansIsTheSameWithoutIt) {
  Scenario scenario = variant("approach_directions_safety.yaml", 2);
  const RunSummary on = run_scenario(scenario, AvoidanceMode::kProjected, {});
  ASSERT_GT(on.task_yield_time_s, 0.0);
  ASSERT_EQ(on.escape_plans, 0);
  scenario.avoidance.escape.enabled = false;
  const RunSummary off = run_scenario(scenario, AvoidanceMode::kProjected, {});
  EXPECT_EQ(on.min_clearance_m, off.min_clearance_m);
  EXPECT_EQ(on.ee_pos_drift_max_m, off.ee_pos_drift_max_m);
  EXPECT_EQ(on.peak_force_N, off.peak_force_N);
  EXPECT_EQ(on.force_impulse_Ns, off.force_impulse_Ns);
  EXPECT_EQ(on.task_yield_time_s, off.task_yield_time_s);
  EXPECT_EQ(on.max_joint_accel_ratio, off.max_joint_accel_ratio);
}

// Every prediction of the reactive law made while the obstacle keeps its velocity over the
// whole horizon, against what the run then did over the same horizon: the least clearance
// within 2 mm (measured: 0.37, 1.5 and 0.19 mm; the controller's model is the plant's, the
// prediction runs at twice the control period and without Bullet, which none of these windows
// needs for contacts). Three approach_directions_safety variants that yield and never plan.
class EscapePrediction : public ::testing::TestWithParam<int> {};

TEST_P(EscapePrediction, IsTheRunsOwnFutureWhileTheObstacleKeepsItsVelocity) {
  const Scenario scenario = variant("approach_directions_safety.yaml", GetParam());
  ASSERT_EQ(scenario.obstacles.size(), 1u);
  const ObstacleSpec& obstacle = scenario.obstacles[0];
  ASSERT_EQ(obstacle.motion.kind, MotionKind::kLinear);
  const double horizon = scenario.avoidance.escape.horizon;
  ClosedLoop loop(scenario, AvoidanceMode::kProjected);
  const long steps = std::lround(scenario.simulation.duration / scenario.simulation.dt);
  std::vector<double> time, clearance;
  std::vector<std::pair<double, double>> predictions;  // (t, least clearance predicted)
  for (long k = 0; k < steps; ++k) {
    const double t = loop.time();
    const int before = loop.escape()->predictions();
    loop.tick();
    time.push_back(t);
    clearance.push_back(loop.clearance());
    if (loop.escape()->predictions() > before)
      predictions.emplace_back(t, loop.escape()->last_prediction());
  }
  EXPECT_EQ(loop.escape()->escapes(), 0);
  int compared = 0;
  double worst = 0.0;
  for (const auto& [t, predicted] : predictions) {
    // The obstacle moved over the tick before (its velocity seen) and on through the horizon.
    if (t < obstacle.motion.start_time + 2 * scenario.simulation.dt ||
        t + horizon > obstacle.motion.stop_time)
      continue;
    double actual = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < time.size(); ++k) {
      if (time[k] >= t - 1e-12 && time[k] < t + horizon - 1e-9)
        actual = std::min(actual, clearance[k]);
    }
    ASSERT_TRUE(std::isfinite(actual) && std::isfinite(predicted));
    worst = std::max(worst, std::abs(predicted - actual));
    ++compared;
  }
  EXPECT_GE(compared, 20);
  EXPECT_LT(worst, 2e-3);
}

INSTANTIATE_TEST_SUITE_P(YieldingVariants, EscapePrediction, ::testing::Values(2, 52, 99));

}  // namespace
}  // namespace nsq::app
