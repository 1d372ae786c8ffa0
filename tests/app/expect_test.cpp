// Expectations: what an `expect:` block reads as, and each check passing and failing on
// hand-made summaries.

#include "app/files/expect.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

Scenario load_text(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  Scenario s = load_scenario(path);
  fs::remove(path);
  return s;
}

TEST(Expect, AMappingIsOneBlockForTheScenarioModes) {
  const Scenario s = load_text("expect_map", R"(robot: {}
avoidance: {modes: [none, projected]}
expect:
  contact: false
  min_clearance_above: 0.02
  ee_drift_below: 0.001
)");
  ASSERT_EQ(s.expect.size(), 1u);
  const Expectation& e = s.expect[0];
  EXPECT_EQ(e.modes, (std::vector<AvoidanceMode>{AvoidanceMode::kNone, AvoidanceMode::kProjected}));
  EXPECT_EQ(e.contact, false);
  EXPECT_DOUBLE_EQ(*e.min_clearance_above, 0.02);
  EXPECT_DOUBLE_EQ(*e.ee_drift_below, 0.001);
  EXPECT_FALSE(e.reaches_zone.has_value());
  EXPECT_FALSE(e.peak_force_below.has_value());
  EXPECT_EQ(e.line, 4);
}

TEST(Expect, AListHasABlockPerModeGroup) {
  const Scenario s = load_text("expect_list", R"(robot: {}
expect:
  - modes: [unprojected, projected]
    reaches_zone: true
    max_saturated_steps: 0
    peak_force_below: 40
    ee_rot_drift_below: 0.01
  - {modes: [none], contact: true}
)");
  ASSERT_EQ(s.expect.size(), 2u);
  EXPECT_EQ(*s.expect[0].max_saturated_steps, 0);
  EXPECT_DOUBLE_EQ(*s.expect[0].peak_force_below, 40.0);
  EXPECT_EQ(s.expect[1].modes, std::vector<AvoidanceMode>{AvoidanceMode::kNone});
  EXPECT_EQ(expectation_modes(s),
            (std::vector<AvoidanceMode>{AvoidanceMode::kUnprojected, AvoidanceMode::kProjected,
                                        AvoidanceMode::kNone}));
}

TEST(Expect, NoBlockMeansNothingToCheck) {
  const Scenario s = load_text("expect_none", "robot: {}\n");
  EXPECT_TRUE(s.expect.empty());
  EXPECT_TRUE(expectation_modes(s).empty());
}

TEST(Expect, MaxSaturatedStepsMustBeWhole) {
  EXPECT_THROW(load_text("expect_half", "robot: {}\nexpect: {max_saturated_steps: 1.5}\n"),
               ScenarioError);
}

RunSummary summary(AvoidanceMode mode) {
  RunSummary s;
  s.mode = mode;
  s.min_clearance_m = 0.05;
  s.ee_pos_drift_max_m = 2e-4;
  s.ee_rot_drift_max_rad = 1e-3;
  s.peak_force_N = 3.0;
  s.avoidance_start_time_s = 0.8;
  return s;
}

TEST(CheckExpectations, EachCheckPassesAndFails) {
  Scenario s;
  Expectation pass;
  pass.modes = {AvoidanceMode::kProjected};
  pass.contact = false;
  pass.reaches_zone = true;
  pass.min_clearance_above = 0.04;
  pass.ee_drift_below = 3e-4;
  pass.ee_rot_drift_below = 2e-3;
  pass.peak_force_below = 4.0;
  pass.max_saturated_steps = 0;
  Expectation fail;
  fail.modes = {AvoidanceMode::kNone};
  fail.contact = true;
  fail.reaches_zone = false;
  fail.min_clearance_above = 0.06;
  fail.ee_drift_below = 1e-4;
  fail.ee_rot_drift_below = 1e-4;
  fail.peak_force_below = 1.0;
  fail.max_saturated_steps = 2;
  s.expect = {pass, fail};
  RunSummary none = summary(AvoidanceMode::kNone);
  none.saturated_steps = 3;
  const std::vector<ExpectationCheck> checks =
      check_expectations(s, {summary(AvoidanceMode::kProjected), none});
  ASSERT_EQ(checks.size(), 14u);
  for (size_t i = 0; i < 7; ++i)
    EXPECT_TRUE(checks[i].passed) << checks[i].check;
  for (size_t i = 7; i < 14; ++i)
    EXPECT_FALSE(checks[i].passed) << checks[i].check;
  const std::string report = expectation_report(checks);
  EXPECT_NE(
      report.find("PASS  projected    min_clearance_above   50.000 mm (expected > 40.000 mm)"),
      std::string::npos)
      << report;
  EXPECT_NE(
      report.find("FAIL  none         contact               0 contact steps (expected contact)"),
      std::string::npos)
      << report;
}

TEST(CheckExpectations, AMissingRunIsAnError) {
  Scenario s;
  Expectation e;
  e.modes = {AvoidanceMode::kFull};
  e.contact = false;
  s.expect = {e};
  EXPECT_THROW(check_expectations(s, {summary(AvoidanceMode::kProjected)}), std::invalid_argument);
}

}  // namespace
}  // namespace nsq::app
