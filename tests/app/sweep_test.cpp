// Sweep files: strict reading, grid and seeded random expansion, and the scenario variants they
// make (approach geometry, mesh size, field parameters, initial q).

#include "app/files/sweep.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

// A folder holding base.yaml (a short sphere approach) and the given sweep.yaml.
class SweepFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nsq_sweep_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "base.yaml") << "name: base\n"
                                         "robot:\n"
                                         "  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, "
                                         "0, 1.5707963267948966, 0.7853981633974483]\n"
                                         "simulation: {duration: 0.5}\n"
                                         "obstacles:\n"
                                         "  - name: ball\n"
                                         "    mesh: "
                                      << test::source_path("assets/obstacles/sphere.obj")
                                      << "\n"
                                         "    pose: {position: [-0.1026, -0.4392, 0.6148]}\n"
                                         "    motion: {type: linear, velocity: [0, 0.05, 0], "
                                         "start: 0.5, stop: 5.1}\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  Sweep load(const std::string& text) {
    std::ofstream(dir_ / "sweep.yaml") << text;
    return load_sweep(dir_ / "sweep.yaml");
  }

  std::string error_of(const std::string& text) {
    try {
      load(text);
    } catch (const ScenarioError& error) {
      return error.what();
    }
    return "(no error)";
  }

  fs::path dir_;
};

const char* kGrid = R"(name: grid
scenario: base.yaml
approach: {target: [-0.1026, -0.1292, 0.6148], distance: 0.3, travel: 0.25, start: 0.5}
parameters:
  azimuth_deg: {from: 0, to: 270, count: 4}
  speed: [0.05, 0.1]
  rho0: 0.12
)";

TEST_F(SweepFile, GridHasTheProductOfTheValueCountsLastFastest) {
  const Sweep sweep = load(kGrid);
  EXPECT_EQ(sweep.name, "grid");
  EXPECT_FALSE(sweep.random);
  ASSERT_EQ(sweep.ranges.size(), 3u);  // in parameter order: azimuth, speed, rho0
  EXPECT_EQ(sweep.ranges[0].parameter, SweepParameter::kAzimuth);
  EXPECT_EQ(sweep.ranges[2].parameter, SweepParameter::kRho0);
  EXPECT_EQ(sweep_size(sweep), 8u);
  const auto points = sweep_points(sweep);
  ASSERT_EQ(points.size(), 8u);
  EXPECT_EQ(points[0][0].cell, "0.0");
  EXPECT_EQ(points[0][1].cell, "0.05");
  EXPECT_EQ(points[1][1].cell, "0.1");  // the last varying range changes fastest
  EXPECT_EQ(points[1][0].cell, "0.0");
  EXPECT_EQ(points[2][0].cell, "90.0");
  EXPECT_EQ(points[7][0].cell, "270.0");
  EXPECT_EQ(sweep_columns(sweep), (std::vector<std::string>{"sweep.azimuth_deg", "sweep.speed",
                                                            "sweep.rho0", "sweep.travel_m"}));
  // The default modes are the base's.
  EXPECT_EQ(sweep.modes, sweep.base.avoidance.modes);
}

TEST_F(SweepFile, ApproachPlacesTheObstacleOnTheGivenSide) {
  const Sweep sweep = load(kGrid);
  const auto points = sweep_points(sweep);
  // Point 3: azimuth 90 deg (from +y), speed 0.1.
  const Scenario v = sweep_variant(sweep, points[3], 3);
  EXPECT_EQ(v.name, "grid_0003");
  const ObstacleSpec& o = v.obstacles[0];
  EXPECT_TRUE(
      test::CompareMatrices(o.pose.translation(), Eigen::Vector3d(-0.1026, 0.1708, 0.6148), 1e-12));
  EXPECT_EQ(o.motion.kind, MotionKind::kLinear);
  EXPECT_TRUE(test::CompareMatrices(o.motion.velocity, Eigen::Vector3d(0, -0.1, 0), 1e-12));
  EXPECT_DOUBLE_EQ(o.motion.start_time, 0.5);
  EXPECT_DOUBLE_EQ(o.motion.stop_time, 0.5 + 0.25 / 0.1);
  EXPECT_DOUBLE_EQ(v.controller.field.rho0, 0.12);
  EXPECT_TRUE(v.expect.empty());
}

// Where an obstacle's linear motion ends (its start plus velocity times its duration).
Eigen::Vector3d end_point(const ObstacleSpec& o) {
  return o.pose.translation() + (o.motion.stop_time - o.motion.start_time) * o.motion.velocity;
}

// approach.clearance: a start nearer the arm than the clearance moves out along the approach
// line, the travel grows alike (the end point stays); one already clear is left alone.
TEST_F(SweepFile, ClearanceMovesAStartNearTheArmOutAlongItsLine) {
  const auto variant = [&](const std::string& clearance, const std::string& distance = "0.05") {
    const Sweep sweep = load(R"(name: clear
scenario: base.yaml
approach: {target: [-0.1026, -0.1292, 0.6148], distance: )" +
                             distance + R"(, travel: 0.04, start: 0.5)" + clearance + R"(}
parameters:
  azimuth_deg: [90]
  speed: [0.1]
)");
    return sweep_variant(sweep, sweep_points(sweep)[0], 0).obstacles[0];
  };
  const ObstacleSpec off = variant("");
  const ObstacleSpec already = variant(", clearance: 0.01", "0.3");
  const ObstacleSpec clear = variant(", clearance: 0.16");
  const ObstacleSpec farther = variant(", clearance: 0.25");
  const Eigen::Vector3d start(-0.1026, -0.1292 + 0.05, 0.6148);  // azimuth 90: from +y
  EXPECT_TRUE(test::CompareMatrices(off.pose.translation(), start, 1e-12));
  EXPECT_TRUE(test::CompareMatrices(already.pose.translation(),
                                    variant("", "0.3").pose.translation(), 0.0));
  EXPECT_EQ(already.motion.stop_time, variant("", "0.3").motion.stop_time);
  const double moved = clear.pose.translation().y() - start.y();
  EXPECT_GT(moved, 0.05);
  EXPECT_GT(farther.pose.translation().y() - start.y(), moved + 0.05);
  EXPECT_NEAR(std::fmod(moved / 0.005 + 0.5, 1.0), 0.5, 1e-6);  // in 5 mm steps
  EXPECT_DOUBLE_EQ(clear.pose.translation().x(), start.x());    // along the line
  EXPECT_DOUBLE_EQ(clear.pose.translation().z(), start.z());
  for (const ObstacleSpec* o : {&clear, &farther})
    EXPECT_TRUE(test::CompareMatrices(end_point(*o), end_point(off), 1e-12));
  EXPECT_NE(error_of(R"(scenario: base.yaml
approach: {target: [0, 0, 0.5], distance: 0.3, clearance: -1}
parameters: {azimuth_deg: [0]}
)")
                .find("approach.clearance"),
            std::string::npos);
}

// approach.stop_before: an obstacle driven at the base stops where its hull comes within the
// distance of the listed links (link 1's capsule: radius 0.06 about joint 1's axis, from z = 0 to
// 0.283 m; the sphere's radius 0.05); a path that never comes near them keeps its travel.
TEST_F(SweepFile, StopBeforeEndsATravelIntoTheBaseShortOfIt) {
  const auto stop_sweep = [&](const std::string& stop, double elevation_deg) {
    return load(R"(name: stop
scenario: base.yaml
approach: {target: [0, 0, 0.2], distance: 0.5, travel: 0.5, start: 0.5)" +
                stop + R"(}
parameters:
  elevation_deg: [)" +
                std::to_string(elevation_deg) +
                R"(]
  speed: [0.1]
)");
  };
  const auto variant = [&](const std::string& stop, double elevation_deg) {
    const Sweep sweep = stop_sweep(stop, elevation_deg);
    return sweep_variant(sweep, sweep_points(sweep)[0], 0).obstacles[0];
  };
  const std::string stop = ", stop_before: {links: [panda_link0, panda_link1], distance: 0.04}";
  // Level from +x onto link 1's axis: it would end on the axis; it stops 0.06 + 0.05 + 0.04 out.
  const ObstacleSpec level = variant(stop, 0.0);
  EXPECT_TRUE(
      test::CompareMatrices(end_point(variant("", 0.0)), Eigen::Vector3d(0, 0, 0.2), 1e-12));
  EXPECT_NEAR(end_point(level).x(), 0.15, 5e-4);  // the faceted sphere's hull is 0.2 mm inside
  EXPECT_NEAR(end_point(level).y(), 0.0, 1e-12);
  EXPECT_NEAR(end_point(level).z(), 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(level.motion.velocity.norm(), 0.1);  // the speed stays, the stop comes earlier
  EXPECT_NEAR(level.motion.stop_time, 0.5 + (0.5 - 0.15) / 0.1, 5e-3);
  {  // summary.csv's sweep.travel_m, after the elevation and speed cells, says how far it went
    const Sweep sweep = stop_sweep(stop, 0.0);
    const auto point = sweep_points(sweep)[0];
    const std::vector<std::string> cells =
        sweep_cells(sweep, point, sweep_variant(sweep, point, 0));
    ASSERT_EQ(cells.size(), 3u);
    EXPECT_EQ(sweep_columns(sweep).back(), "sweep.travel_m");
    EXPECT_NEAR(std::stod(cells[2]), 0.5 - 0.15, 5e-4);
  }
  // From 60 deg above, aimed at the same point: it stops where its centre is 0.15 from the top
  // of link 1's axis, (0, 0, 0.283), s out along its line: s² − 2 s (0.283 − 0.2) sin 60° +
  // (0.283 − 0.2)² = 0.15².
  const double lift = 0.283 - 0.2, sine = std::sqrt(3.0) / 2;
  const double s = lift * sine + std::sqrt(lift * lift * sine * sine - lift * lift + 0.15 * 0.15);
  const ObstacleSpec above = variant(stop, 60.0);
  EXPECT_NEAR(above.motion.stop_time, 0.5 + (0.5 - s) / 0.1, 5e-3);
  EXPECT_GT(end_point(above).z(), 0.283);
  // With the stop far enough away to be reached at the start, the obstacle does not move.
  EXPECT_EQ(variant(", stop_before: {links: [panda_link1], distance: 0.9}", 0.0).motion.stop_time,
            0.5);
  // Links it never comes near leave the travel as it was.
  const ObstacleSpec far = variant(", stop_before: {links: [panda_link7], distance: 0.01}", 0.0);
  EXPECT_EQ(far.motion.stop_time, variant("", 0.0).motion.stop_time);
  const std::string bad = R"(scenario: base.yaml
approach: {target: [0, 0, 0.5], distance: 0.3, stop_before: STOP}
parameters: {azimuth_deg: [0]}
)";
  const auto error_with = [&](const std::string& text) {
    std::string file = bad;
    file.replace(file.find("STOP"), 4, text);
    return error_of(file);
  };
  EXPECT_NE(error_with("{links: [panda_link9], distance: 0.04}")
                .find("approach.stop_before.links: expected a link of the robot"),
            std::string::npos);
  EXPECT_NE(error_with("{links: [panda_link1]}").find("approach.stop_before.distance: required"),
            std::string::npos);
  EXPECT_NE(error_with("{links: [], distance: 0.04}").find("a non-empty list of link names"),
            std::string::npos);
  EXPECT_NE(error_with("{links: [panda_link1], distance: -1}")
                .find("approach.stop_before.distance: expected a distance in [0, 1] (m)"),
            std::string::npos);
  EXPECT_NE(error_with("0.04").find("approach.stop_before: expected {links:"), std::string::npos);
}

const char* kRandom = R"(scenario: base.yaml
modes: [projected, unprojected]
sample: {type: random, count: 50, seed: SEED}
parameters:
  speed: {from: 0.02, to: 0.2}
  size: [0.5, 1.0, 1.5]
  gain: {from: 0.001, to: 0.004}
  offset: [[0, 0, 0], [0, 0, 0.05]]
)";

std::string with_seed(const std::string& seed) {
  std::string text = kRandom;
  text.replace(text.find("SEED"), 4, seed);
  return text;
}

TEST_F(SweepFile, SeededSampleIsReproducibleAndWithinItsRanges) {
  const Sweep sweep = load(with_seed("7"));
  EXPECT_TRUE(sweep.random);
  EXPECT_EQ(sweep_size(sweep), 50u);
  const auto first = sweep_points(sweep);
  const auto again = sweep_points(load(with_seed("7")));
  const auto other = sweep_points(load(with_seed("8")));
  ASSERT_EQ(first.size(), 50u);
  std::set<std::string> sizes;
  int differ = 0;
  for (size_t i = 0; i < first.size(); ++i) {
    for (size_t k = 0; k < first[i].size(); ++k) {
      EXPECT_EQ(first[i][k].cell, again[i][k].cell) << i << " " << k;
      differ += first[i][k].cell != other[i][k].cell;
    }
    // Ranges in parameter order: speed, offset, size, gain.
    EXPECT_GE(first[i][0].number, 0.02);
    EXPECT_LT(first[i][0].number, 0.2);
    sizes.insert(first[i][2].cell);
    EXPECT_GE(first[i][3].number, 0.001);
    EXPECT_LT(first[i][3].number, 0.004);
  }
  EXPECT_EQ(sizes.size(), 3u);  // every listed size drawn
  EXPECT_GT(differ, 100);       // another seed, another sample
}

TEST_F(SweepFile, RandomDrawsOfOneParameterDoNotDependOnTheOthers) {
  const auto all = sweep_points(load(with_seed("3")));
  std::string only_speed = with_seed("3");
  only_speed = only_speed.substr(0, only_speed.find("  size:"));
  const auto speed = sweep_points(load(only_speed));
  for (size_t i = 0; i < all.size(); ++i)
    EXPECT_EQ(all[i][0].cell, speed[i][0].cell);
}

TEST_F(SweepFile, OverridesChangeTheVariant) {
  const Sweep sweep = load(with_seed("7"));
  const auto points = sweep_points(sweep);
  for (size_t i = 0; i < 10; ++i) {
    const Scenario v = sweep_variant(sweep, points[i], i);
    const ObstacleSpec& o = v.obstacles[0];
    const ObstacleSpec& base = sweep.base.obstacles[0];
    // Without an approach block speed rescales the linear motion and keeps its path.
    EXPECT_NEAR(o.motion.velocity.norm(), points[i][0].number, 1e-12);
    EXPECT_NEAR((o.motion.stop_time - o.motion.start_time) * points[i][0].number,
                (base.motion.stop_time - base.motion.start_time) * 0.05, 1e-9);
    EXPECT_NEAR(o.mesh.max_corner().x(), base.mesh.max_corner().x() * points[i][2].number, 1e-12);
    EXPECT_DOUBLE_EQ(v.controller.field.gain, points[i][3].number);
    EXPECT_TRUE(test::CompareMatrices(o.pose.translation() - base.pose.translation(),
                                      points[i][1].vector, 1e-15));
    EXPECT_EQ(v.avoidance.modes,
              (std::vector<AvoidanceMode>{AvoidanceMode::kProjected, AvoidanceMode::kUnprojected}));
  }
}

TEST_F(SweepFile, InitialQListIsChecked) {
  const Sweep sweep = load(R"(scenario: base.yaml
parameters:
  q0: [[0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483],
       [0.5, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483]]
)");
  EXPECT_EQ(sweep_size(sweep), 2u);
  EXPECT_DOUBLE_EQ(sweep_variant(sweep, sweep_points(sweep)[1], 1).robot.q0[0], 0.5);
  EXPECT_NE(error_of(R"(scenario: base.yaml
parameters:
  q0: [[0, 0, 0, 0, 0, 1.5, 0]]
)")
                .find("sweep.yaml:3: parameters.q0: joint panda_joint4 = 0.000000 is outside"),
            std::string::npos);
}

TEST_F(SweepFile, MistakesNameFileLineAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"parameters: {speed: [0.1]}\n", "sweep.yaml:1: scenario: required"},
      {"scenario: base.yaml\nparameters: {speeed: [0.1]}\n",
       "sweep.yaml:2: parameters.speeed: unknown key"},
      {"scenario: base.yaml\nparameters: {azimuth_deg: [0, 90]}\n",
       "sweep.yaml:2: parameters.azimuth_deg: needs an `approach` block"},
      {"scenario: base.yaml\nparameters: {speed: {from: 0.1, to: 0.2}}\n",
       "parameters.speed.count: required for a grid"},
      {"scenario: base.yaml\nsample: {type: random, count: 3, seed: 1}\n"
       "parameters: {speed: {from: 0.1, to: 0.2, count: 3}}\n",
       "parameters.speed.count: a random sample draws from [from, to]"},
      {"scenario: base.yaml\nparameters: {rho0: [0.001]}\n",
       "sweep.yaml:2: parameters.rho0: expected a distance greater than the base's rho_min"},
      {"scenario: base.yaml\nparameters: {mesh: [no_such.obj]}\n",
       "sweep.yaml:2: parameters.mesh: "},
      {"scenario: missing.yaml\nparameters: {speed: [0.1]}\n", "sweep.yaml:1: scenario: "},
      {"scenario: base.yaml\n", "sweep.yaml:1: parameters: required"},
      {"scenario: base.yaml\nparameters: {}\n", "expected at least one of"},
      {"scenario: base.yaml\nobstacle: nothing\nparameters: {speed: [0.1]}\n",
       "sweep.yaml:2: obstacle: no obstacle named 'nothing'"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = error_of(text);
    EXPECT_NE(message.find(expected), std::string::npos)
        << "for\n"
        << text << "expected '" << expected << "' in: " << message;
  }
}

TEST_F(SweepFile, HugeGridsAreRefused) {
  EXPECT_NE(error_of(R"(scenario: base.yaml
parameters:
  speed: {from: 0.01, to: 0.2, count: 1000}
  gain: {from: 0.001, to: 0.004, count: 1000}
)")
                .find("the grid has 1000000 variants"),
            std::string::npos);
}

}  // namespace
}  // namespace nsq::app
