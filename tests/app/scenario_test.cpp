// Scenario files: what a valid file reads as, and every malformed file in
// tests/data/scenarios/bad/ failing with the message its first line expects.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "app/files/file_loaders.hpp"
#include "app/files/scenario.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

using test::CompareMatrices;
using test::source_path;

TEST(Scenario, ReadsEverySection) {
  const Scenario s = load_scenario(source_path("tests/data/scenarios/minimal.yaml"));
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.model.nq(), 7);
  EXPECT_EQ(s.robot.ee, "panda_link8");
  EXPECT_TRUE(CompareMatrices(s.robot.q0, test::panda_ready(), 1e-15));
  EXPECT_TRUE(CompareMatrices(s.robot.v0, Eigen::VectorXd::Zero(7), 0));
  EXPECT_DOUBLE_EQ(s.simulation.dt, 0.002);
  EXPECT_DOUBLE_EQ(s.simulation.duration, 1.5);
  EXPECT_DOUBLE_EQ(s.simulation.log_rate, 50);
  EXPECT_EQ(s.controller.projector, core::ProjectorKind::kKinematic);
  EXPECT_DOUBLE_EQ(s.controller.null_damping, 2.0);
  EXPECT_TRUE(CompareMatrices(s.controller.torque_limits, s.model.effort_limits(), 0));
  ASSERT_EQ(s.avoidance.modes.size(), 2u);
  EXPECT_EQ(s.avoidance.modes[0], AvoidanceMode::kNone);
  EXPECT_EQ(s.avoidance.modes[1], AvoidanceMode::kProjected);
  EXPECT_DOUBLE_EQ(s.controller.field.gain, 0.1);
  EXPECT_DOUBLE_EQ(s.controller.field.rho0, 0.2);
  ASSERT_EQ(s.avoidance.links.size(), 2u);
  EXPECT_EQ(s.model.links[s.avoidance.links[0]].name, "panda_link4");
  ASSERT_EQ(s.obstacles.size(), 3u);
  EXPECT_EQ(s.obstacles[0].name, "ball");
  EXPECT_NEAR(s.obstacles[0].mesh.max_corner().x(), 0.025, 1e-7);  // r 0.05 scaled by 0.5
  EXPECT_FALSE(s.obstacles[0].convex.has_value());
  EXPECT_EQ(s.obstacles[1].motion.kind, MotionKind::kWaypoints);
  EXPECT_TRUE(CompareMatrices(s.obstacles[1].scale, Eigen::Vector3d(1, 2, 0.5), 0));
  EXPECT_TRUE(s.obstacles[2].convex.has_value() && !*s.obstacles[2].convex);
  EXPECT_EQ(s.content_hash.size(), 16u);
}

TEST(Scenario, DefaultsFillEverything) {
  const auto path = std::filesystem::temp_directory_path() / "nsq_scenario_defaults.yaml";
  std::ofstream(path) << "robot: {}\n";
  const Scenario s = load_scenario(path);
  std::filesystem::remove(path);
  EXPECT_EQ(s.name, "nsq_scenario_defaults");
  EXPECT_EQ(s.robot.ee, "panda_link8");
  EXPECT_DOUBLE_EQ(s.simulation.dt, 1e-3);
  EXPECT_EQ(s.controller.projector, core::ProjectorKind::kDynamic);
  ASSERT_EQ(s.avoidance.modes.size(), 2u);
  EXPECT_EQ(s.avoidance.modes[0], AvoidanceMode::kUnprojected);
  // Every moving link with geometry: links 1 to 7.
  EXPECT_EQ(s.avoidance.links.size(), 7u);
  // q0 defaults to the middle of each joint's range.
  EXPECT_NEAR(s.robot.q0[3], 0.5 * (-3.0718 - 0.0698), 1e-12);
}

TEST(ObstacleMotion, FollowsItsScript) {
  ObstacleMotion linear;
  linear.kind = MotionKind::kLinear;
  linear.start_time = 1.0;
  linear.stop_time = 3.0;
  linear.velocity = Eigen::Vector3d(0, 0.05, 0);
  const Eigen::Vector3d p0(1, 2, 3);
  EXPECT_TRUE(CompareMatrices(linear.position(0.5, p0), p0, 0));
  EXPECT_TRUE(CompareMatrices(linear.position(2.0, p0), Eigen::Vector3d(1, 2.05, 3), 1e-15));
  EXPECT_TRUE(CompareMatrices(linear.position(10.0, p0), Eigen::Vector3d(1, 2.1, 3), 1e-15));

  ObstacleMotion waypoints;
  waypoints.kind = MotionKind::kWaypoints;
  waypoints.times = {1.0, 2.0};
  waypoints.positions = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)};
  EXPECT_TRUE(CompareMatrices(waypoints.position(0.0, p0), Eigen::Vector3d(0, 0, 0), 0));
  EXPECT_TRUE(CompareMatrices(waypoints.position(1.25, p0), Eigen::Vector3d(0.25, 0, 0), 1e-15));
  EXPECT_TRUE(CompareMatrices(waypoints.position(5.0, p0), Eigen::Vector3d(1, 0, 0), 0));

  ObstacleMotion sine;
  sine.kind = MotionKind::kSinusoid;
  sine.amplitude = Eigen::Vector3d(0, 0, 0.1);
  sine.period = 2.0;
  EXPECT_TRUE(CompareMatrices(sine.position(0.5, p0), p0 + Eigen::Vector3d(0, 0, 0.1), 1e-15));
  EXPECT_TRUE(CompareMatrices(sine.position(1.0, p0), p0, 1e-15));
}

TEST(Scenario, ReadsTheSecondaryTask) {
  const Scenario s = load_scenario(source_path("scenarios/paper/fig4_sine_y.yaml"));
  const core::TrackingTaskOptions& t = s.controller.tracking;
  ASSERT_TRUE(t.enabled());
  EXPECT_EQ(s.model.links[t.link].name, "panda_link4");
  EXPECT_TRUE(CompareMatrices(t.point, Eigen::Vector3d(0, 0.05, 0), 0));
  EXPECT_TRUE(CompareMatrices(t.axis, Eigen::Vector3d::UnitY(), 0));
  EXPECT_EQ(t.profile, core::TargetProfile::kSine);
  EXPECT_DOUBLE_EQ(t.amplitude, 0.01);
  EXPECT_DOUBLE_EQ(t.period, 2.0);
  EXPECT_DOUBLE_EQ(t.start_time, 0.5);
  EXPECT_DOUBLE_EQ(t.kp, 2000);
  EXPECT_DOUBLE_EQ(t.kv, 110);
  // Without the block there is no tracking task.
  EXPECT_FALSE(load_scenario(source_path("tests/data/scenarios/minimal.yaml"))
                   .controller.tracking.enabled());
}

TEST(Scenario, SecondaryTaskDefaultsAreDocumentedOnes) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("nsq_scenario_task_defaults_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "secondary_task: {link: panda_link4}\n";
  const Scenario s = load_scenario(file);
  std::filesystem::remove(file);
  const core::TrackingTaskOptions& t = s.controller.tracking;
  ASSERT_TRUE(t.enabled());
  EXPECT_TRUE(CompareMatrices(t.point, Eigen::Vector3d::Zero(), 0));
  EXPECT_TRUE(CompareMatrices(t.axis, Eigen::Vector3d::UnitZ(), 0));
  EXPECT_EQ(t.profile, core::TargetProfile::kStep);
  EXPECT_DOUBLE_EQ(t.amplitude, 0.05);
  EXPECT_DOUBLE_EQ(t.period, 2.0);
  EXPECT_DOUBLE_EQ(t.start_time, 0.5);
  EXPECT_DOUBLE_EQ(t.kp, 100);
  EXPECT_DOUBLE_EQ(t.kv, 10);
}

// Writes `text` as a scenario in the temporary folder and loads it.
Scenario load_text(const std::string& name, const std::string& text) {
  const auto path =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << text;
  const Scenario s = load_scenario(path);
  std::filesystem::remove(path);
  return s;
}

TEST(Scenario, ReadsTheProjectorStiffnessAsDiagonalOrFullMatrix) {
  const Scenario diagonal =
      load_text("nsq_stiffness_diagonal",
                "robot: {}\ncontroller:\n  projector: stiffness\n"
                "  projector_stiffness: [600, 600, 600, 600, 250, 150, 50]\n");
  EXPECT_EQ(diagonal.controller.projector, core::ProjectorKind::kStiffness);
  const Eigen::VectorXd k = (Eigen::VectorXd(7) << 600, 600, 600, 600, 250, 150, 50).finished();
  EXPECT_TRUE(CompareMatrices(diagonal.controller.projector_options.stiffness,
                              Eigen::MatrixXd(k.asDiagonal()), 0));
  std::string rows;
  Eigen::MatrixXd full = Eigen::MatrixXd(k.asDiagonal());
  full(0, 3) = full(3, 0) = -40.5;
  for (int r = 0; r < 7; ++r) {
    rows += "    - [";
    for (int c = 0; c < 7; ++c)
      rows += (c ? ", " : "") + std::to_string(full(r, c));
    rows += "]\n";
  }
  const Scenario matrix =
      load_text("nsq_stiffness_full",
                "robot: {}\ncontroller:\n  projector: stiffness\n  projector_stiffness:\n" + rows);
  EXPECT_TRUE(CompareMatrices(matrix.controller.projector_options.stiffness, full, 0));
  // With another projector the key is read and checked, and kept for a sweep that switches to
  // the stiffness kind; nothing requires it there.
  const Scenario dynamic = load_text("nsq_stiffness_dynamic",
                                     "robot: {}\ncontroller:\n  projector: dynamic\n"
                                     "  projector_stiffness: [1, 1, 1, 1, 1, 1, 1]\n");
  EXPECT_EQ(dynamic.controller.projector, core::ProjectorKind::kDynamic);
  EXPECT_EQ(dynamic.controller.projector_options.stiffness.rows(), 7);
  EXPECT_EQ(
      load_text("nsq_stiffness_none", "robot: {}\n").controller.projector_options.stiffness.size(),
      0);
}

TEST(Scenario, ReadsThePostureTaskOffByDefault) {
  EXPECT_FALSE(load_text("nsq_posture_none", "robot: {}\n").controller.posture.enabled());
  EXPECT_FALSE(load_text("nsq_posture_false", "robot: {}\ncontroller: {posture: false}\n")
                   .controller.posture.enabled());
  // Defaults: the target is q0, the form eq. 5's, the documented gains.
  const Scenario defaults = load_text(
      "nsq_posture_defaults",
      "robot: {q0: [0.9, -0.785, 0, -2.356, 0, 1.571, 0.785]}\ncontroller: {posture: {}}\n");
  const core::PostureTaskOptions& d = defaults.controller.posture;
  ASSERT_TRUE(d.enabled());
  EXPECT_TRUE(CompareMatrices(d.target, defaults.robot.q0, 0));
  EXPECT_EQ(d.form, core::PostureForm::kPaper);
  EXPECT_DOUBLE_EQ(d.kp, 20.0);
  EXPECT_DOUBLE_EQ(d.kv, 6.0);
  const Scenario given =
      load_text("nsq_posture_given",
                "robot: {}\ncontroller:\n  posture: {form: projected_pd, kp: 50, "
                "kv: 3, target: [0.1, -0.5, 0, -2, 0, 1.5, 0.7]}\n");
  const core::PostureTaskOptions& g = given.controller.posture;
  EXPECT_EQ(g.form, core::PostureForm::kProjectedPd);
  EXPECT_DOUBLE_EQ(g.kp, 50.0);
  EXPECT_DOUBLE_EQ(g.kv, 3.0);
  EXPECT_TRUE(CompareMatrices(g.target,
                              (Eigen::VectorXd(7) << 0.1, -0.5, 0, -2, 0, 1.5, 0.7).finished(), 0));
}

// Each malformed file's first line reads `# expect: TEXT`; loading it must throw an error that
// starts with the file's path and contains TEXT.
TEST(Scenario, EveryMalformedFileFailsWithItsExpectedMessage) {
  int checked = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(source_path("tests/data/scenarios/bad"))) {
    std::ifstream in(entry.path());
    std::string first;
    std::getline(in, first);
    const std::string marker = "# expect: ";
    ASSERT_EQ(first.rfind(marker, 0), 0u) << entry.path() << " lacks an expect line";
    const std::string expected = first.substr(marker.size());
    std::string message;
    try {
      load_scenario(entry.path());
    } catch (const ScenarioError& error) {
      message = error.what();
    }
    EXPECT_EQ(message.rfind(entry.path().string() + ":", 0), 0u)
        << entry.path() << ": message does not start with the file: " << message;
    EXPECT_NE(message.find(expected), std::string::npos)
        << entry.path() << ": expected '" << expected << "' in: " << message;
    ++checked;
  }
  EXPECT_GE(checked, 15);
}

// parse_scenario on a file's text reads what load_scenario reads from the file, and opens the
// files it names through the loaders it is given (the fuzz targets' boundary): here loaders that
// count their calls before handing over to the real ones.
TEST(Scenario, ParsedTextReadsAsTheFileAndOpensFilesThroughTheLoaders) {
  const std::string path = source_path("tests/data/scenarios/minimal.yaml");
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int urdfs = 0, meshes = 0, link_checks = 0;
  FileLoaders counted;
  const FileLoaders real;
  counted.urdf = [&](const std::filesystem::path& p, const core::UrdfOptions& o) {
    ++urdfs;
    return real.urdf(p, o);
  };
  counted.mesh = [&](const std::filesystem::path& p, const collision::MeshLoadOptions& o) {
    ++meshes;
    return real.mesh(p, o);
  };
  counted.link_meshes = [&](const core::Model& m) {
    ++link_checks;
    real.link_meshes(m);
  };
  const Scenario parsed = parse_scenario(text, path, counted);
  const Scenario loaded = load_scenario(path);
  EXPECT_EQ(parsed.content_hash, loaded.content_hash);
  EXPECT_EQ(parsed.name, loaded.name);
  EXPECT_EQ(parsed.model.nq(), loaded.model.nq());
  ASSERT_EQ(parsed.obstacles.size(), loaded.obstacles.size());
  for (size_t i = 0; i < parsed.obstacles.size(); ++i) {
    EXPECT_EQ(parsed.obstacles[i].mesh.vertices, loaded.obstacles[i].mesh.vertices);
  }
  EXPECT_EQ(urdfs, 1);
  EXPECT_EQ(meshes, static_cast<int>(loaded.obstacles.size()));
  EXPECT_EQ(link_checks, 1);
}

TEST(Scenario, MissingFileIsNamed) {
  try {
    load_scenario("/no/such/scenario.yaml");
    FAIL() << "no error";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("/no/such/scenario.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace nsq::app
