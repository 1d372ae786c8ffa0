// The escape search (app/sim/escape_search.hpp): it finds no way out where none exists (an
// obstacle driven onto joint 1's axis), finds the elbow's way out of the crook the controller
// does not find (approach_directions_safety's variant 53) within the share of the limits it is
// asked to keep, reports that motion's trajectory, and is never worse than holding still.

#include "app/sim/escape_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>

#include "app/files/sweep.hpp"
#include "app/sim/interrupt.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

TEST(EscapeSearch, FindsNoWayOutOfAnObstacleDrivenOntoJointOnesAxis) {
  const Scenario scenario =
      load_scenario(test::source_path("tests/data/scenarios/escape/into_the_base.yaml"));
  EscapeOptions options;
  options.iterations = 4;
  const EscapeResult r = search_escape(scenario, options);
  ASSERT_TRUE(r.approaches);
  // The sphere ends centred on joint 1's axis inside link 1: 0.109 m deep at every joint-1 angle.
  EXPECT_LT(r.still_clearance, -0.10);
  EXPECT_LT(r.clearance, -0.10);
  EXPECT_GE(r.clearance, r.still_clearance);
  EXPECT_FALSE(r.escapes());
  ASSERT_GE(r.closest_link, 0);
  EXPECT_EQ(scenario.model.links[r.closest_link].name, "panda_link1");
}

TEST(EscapeSearch, FindsTheElbowsWayOutOfTheCrookWithinTheControllersShareOfTheLimits) {
  const Sweep sweep =
      load_sweep(test::source_path("scenarios/sweeps/approach_directions_safety.yaml"));
  const Scenario variant = sweep_variant(sweep, sweep_points(sweep).at(53), 53);
  EscapeOptions options;
  options.limit_fraction = 0.9;  // what the controller keeps of the velocity and acceleration
  const EscapeResult r = search_escape(variant, options);
  ASSERT_TRUE(r.approaches);
  EXPECT_LT(r.still_clearance, -0.02);  // held still, the sphere ends 30 mm inside the elbow
  EXPECT_TRUE(r.escapes());
  EXPECT_GT(r.clearance, 0.005);
  EXPECT_LE(r.speed_ratio, 0.9 + 1e-9);
  EXPECT_LE(r.accel_ratio, 0.9 + 1e-9);
  EXPECT_LE(r.torque_ratio, 1.0);
  EXPECT_LE(r.torque_rate_ratio, 1.0);
  EXPECT_GT(r.ee_drift, 0.0);  // the task is let go
  // The trajectory: from rest at q0, within the speeds kept, its sampled clearance never below
  // the least one reported (found with a query at every step) and within a step's motion of it.
  const int n = variant.model.nq();
  ASSERT_GT(r.trajectory.rows(), 10);
  ASSERT_EQ(r.trajectory.cols(), 2 * n + 2);
  EXPECT_NEAR(r.trajectory(0, 0), r.start_time, 0.01);
  EXPECT_LT((r.trajectory.row(0).segment(1, n).transpose() - variant.robot.q0).norm(), 1e-6);
  double least = 1.0;
  for (Eigen::Index k = 0; k < r.trajectory.rows(); ++k) {
    for (int i = 0; i < n; ++i) {
      EXPECT_LE(std::abs(r.trajectory(k, 1 + n + i)),
                0.9 * variant.plant_limits.velocity[i] + 1e-9);
    }
    least = std::min(least, r.trajectory(k, 1 + 2 * n));
  }
  EXPECT_GE(least, r.clearance);
  EXPECT_LT(least, r.clearance + 0.01);
}

TEST(EscapeSearch, StopsWhenASignalAsksTheProcessTo) {
  const Scenario scenario =
      load_scenario(test::source_path("tests/data/scenarios/escape/into_the_base.yaml"));
  set_interrupt_signal(SIGINT);
  EXPECT_THROW(search_escape(scenario), Interrupted);
  set_interrupt_signal(0);
}

TEST(EscapeSearch, RefusesAnArmWithoutAccelerationLimits) {
  const Scenario scenario =
      load_scenario(test::source_path("scenarios/approaches/gen3_elbow_sphere.yaml"));
  try {
    search_escape(scenario);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("gen3_elbow_sphere.yaml: robot.limits.acceleration"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace nsq::app
