// Scenario overrides (`--set KEY=VALUE`, the Python module's load_scenario(path, overrides)):
// set before the checks, so an overridden value reads and fails as the file's own would.

#include "app/files/scenario_overrides.hpp"

#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"

namespace nsq::app {
namespace {

using test::source_path;

const std::string kMinimal = source_path("tests/data/scenarios/minimal.yaml");

// The message of the ScenarioError that loading with `overrides` throws ("" if none).
std::string error_of(const std::vector<ScenarioOverride>& overrides) {
  try {
    load_scenario(kMinimal, overrides);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "";
}

TEST(ScenarioOverrides, WithoutOverridesTheScenarioIsTheFilesOwn) {
  const Scenario plain = load_scenario(kMinimal);
  const Scenario same = load_scenario(kMinimal, std::vector<ScenarioOverride>{});
  EXPECT_EQ(same.content_hash, plain.content_hash);
  EXPECT_EQ(same.simulation.duration, plain.simulation.duration);
}

TEST(ScenarioOverrides, SetsNestedKeysListEntriesAndNewKeys) {
  const Scenario s = load_scenario(kMinimal, {{"simulation.duration", "0.75"},
                                              {"obstacles.1.scale", "[2, 2, 2]"},
                                              {"obstacles.0.motion.velocity", "[0, -0.1, 0]"},
                                              {"avoidance.rho_min", "0.004"}});
  EXPECT_DOUBLE_EQ(s.simulation.duration, 0.75);
  EXPECT_DOUBLE_EQ(s.obstacles[0].motion.velocity.y(), -0.1);
  EXPECT_EQ(s.obstacles[1].scale, Eigen::Vector3d(2, 2, 2));
  EXPECT_DOUBLE_EQ(s.controller.field.rho_min, 0.004);  // not in the file: added
  EXPECT_DOUBLE_EQ(s.simulation.dt, 0.002);             // the rest as the file has it
  EXPECT_NE(s.content_hash, load_scenario(kMinimal).content_hash);
  // A section the file does not have is created.
  const Scenario task = load_scenario(
      kMinimal, {{"secondary_task.link", "panda_link4"}, {"secondary_task.amplitude", "0.01"}});
  EXPECT_TRUE(task.controller.tracking.enabled());
}

TEST(ScenarioOverrides, LaterOverridesWin) {
  const Scenario s =
      load_scenario(kMinimal, {{"simulation.duration", "0.75"}, {"simulation.duration", "0.5"}});
  EXPECT_DOUBLE_EQ(s.simulation.duration, 0.5);
}

TEST(ScenarioOverrides, OverriddenValuesAreCheckedAsTheFilesOwn) {
  EXPECT_NE(error_of({{"simulation.dt", "0"}}).find("simulation.dt: expected a step"),
            std::string::npos);
  EXPECT_NE(error_of({{"simulation.durations", "1"}}).find("simulation.durations: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of({{"robot.ee", "no_such_link"}}).find("robot.ee"), std::string::npos);
}

TEST(ScenarioOverrides, BadPathsAndValuesNameTheOverride) {
  const std::string file = kMinimal + ": override '";
  EXPECT_EQ(error_of({{"obstacles.3.scale", "1"}}),
            file + "obstacles.3.scale': '3' is not an index of the list there (0 to 2)");
  EXPECT_EQ(error_of({{"obstacles.first.scale", "1"}}),
            file + "obstacles.first.scale': 'first' is not an index of the list there (0 to 2)");
  EXPECT_EQ(error_of({{"name.first", "x"}}),
            file + "name.first': 'first' descends into a value that is not a mapping or list");
  EXPECT_NE(error_of({{"simulation..dt", "1"}}).find("(empty part)"), std::string::npos);
  EXPECT_NE(error_of({{"", "1"}}).find("(empty part)"), std::string::npos);
  EXPECT_NE(error_of({{"simulation.dt", "[1, 2"}}).find("is not a YAML value"), std::string::npos);
}

TEST(ScenarioOverrides, ParsesKeyEqualsValue) {
  const ScenarioOverride o = parse_override("obstacles.0.pose.position=[0, 0.1, 0.5]");
  EXPECT_EQ(o.key, "obstacles.0.pose.position");
  EXPECT_EQ(o.value, "[0, 0.1, 0.5]");
  EXPECT_EQ(parse_override("a=b=c").value, "b=c");
  EXPECT_THROW(parse_override("no_equals"), ScenarioError);
  EXPECT_THROW(parse_override("=1"), ScenarioError);
}

}  // namespace
}  // namespace nsq::app
