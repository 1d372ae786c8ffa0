// The null-space posture task (issue 20, eq. 5) on whole closed-loop runs: on the elbow fly-by,
// with the posture task every joint is back within 1° of q0 within 2 s of the last link leaving
// ρ_0, the end effector stays within 1 mm and the arm within the robot's limits, in both
// avoidance modes and both forms; with it switched off the same runs end more than 5° away.

#include <gtest/gtest.h>

#include <cmath>

#include "app/files/scenario.hpp"
#include "app/sim/run.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

constexpr double kDegree = M_PI / 180.0;

Scenario approach(const std::string& name) {
  return load_scenario(test::source_path("scenarios/approaches/" + name + ".yaml"));
}

// What every run with the posture task must keep: back at q0, held, within the limits.
void expect_returned_within_limits(const RunSummary& s) {
  EXPECT_EQ(s.contact_steps, 0);
  EXPECT_LT(s.posture_error_final_rad, 1.0 * kDegree);
  ASSERT_TRUE(s.recovery_time_s.has_value());
  EXPECT_LE(*s.recovery_time_s, 2.0);
  EXPECT_LT(s.ee_pos_drift_max_m, 1e-3);
  ASSERT_TRUE(s.max_joint_speed_ratio && s.max_torque_rate_ratio);
  EXPECT_LE(*s.max_joint_speed_ratio, 1.0);
  EXPECT_LE(*s.max_torque_rate_ratio, 1.0);
  EXPECT_FALSE(s.reflex.has_value()) << s.reflex->limit;
}

TEST(PostureRun, FlyByReturnsWithThePostureTaskAndStaysAwayWithout) {
  Scenario scenario = approach("flyby_elbow_posture");
  ASSERT_TRUE(scenario.controller.posture.enabled());
  ASSERT_EQ(scenario.controller.posture.form, core::PostureForm::kPaper);
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    SCOPED_TRACE(core::mode_name(mode));
    expect_returned_within_limits(run_scenario(scenario, mode, {}));
  }
  scenario.controller.posture.target.resize(0);  // off
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    SCOPED_TRACE(core::mode_name(mode));
    const RunSummary off = run_scenario(scenario, mode, {});
    EXPECT_EQ(off.contact_steps, 0);
    EXPECT_GT(off.posture_error_final_rad, 5.0 * kDegree);
    EXPECT_LT(off.ee_pos_drift_max_m, 1e-3);
  }
}

TEST(PostureRun, FlyByReturnsWithTheProjectedPd) {
  Scenario scenario = approach("flyby_elbow_posture");
  scenario.controller.posture.form = core::PostureForm::kProjectedPd;
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    SCOPED_TRACE(core::mode_name(mode));
    expect_returned_within_limits(run_scenario(scenario, mode, {}));
  }
}

TEST(PostureRun, SweepPastTwoLinksReturnsWithinLimits) {
  const Scenario scenario = approach("sweep_two_links_posture");
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    SCOPED_TRACE(core::mode_name(mode));
    expect_returned_within_limits(run_scenario(scenario, mode, {}));
  }
}

}  // namespace
}  // namespace nsq::app
