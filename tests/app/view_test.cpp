// nsq view and the replay log: what the page embeds is what the run did (the logged link poses
// are the model's forward kinematics at the logged q, the ellipsoid's σ_1 is the logged Q, the
// control point is ρ from the obstacle's witness point), long runs are decimated to the bound,
// and folders it cannot show are clear errors. The page itself is tested in a browser
// (tests/viewer); here a one-line template stands in for it, so these tests need no node.

#include <gtest/gtest.h>
#include <unistd.h>
#include <Eigen/SVD>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/report/summary_table.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;
using test::run_nsq;

// A CSV of numbers as columns by name (parse_csv, the project's reader).
std::map<std::string, std::vector<double>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const SummaryTable table = parse_csv(text.str(), path.string());
  std::map<std::string, std::vector<double>> columns;
  for (const std::vector<std::string>& row : table.rows) {
    for (size_t i = 0; i < row.size(); ++i)
      columns[table.columns[i]].push_back(std::strtod(row[i].c_str(), nullptr));
  }
  return columns;
}

class View : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("nsq_view_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    const auto result =
        run_nsq("run " + test::source_path("scenarios/paper/fig5_approach_link4.yaml") +
                " --mode projected --out " + (root_ / "fig5").string());
    ASSERT_EQ(result.status, 0) << result.output;
    // A stand-in for the page: the data placeholder alone.
    std::ofstream(root_ / "template.html") << "/*NSQ_REPLAY_DATA*/";
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  void TearDown() override { ::unsetenv("NSQ_VIEWER_TEMPLATE"); }

  static fs::path run_dir() { return root_ / "fig5" / "projected"; }
  static void use_stand_in_template() {
    ::setenv("NSQ_VIEWER_TEMPLATE", (root_ / "template.html").c_str(), 1);
  }
  static nlohmann::json page_data(const fs::path& page) {
    std::ifstream in(page);
    return nlohmann::json::parse(in);
  }

  static fs::path root_;
};
fs::path View::root_;

TEST_F(View, LoggedLinkPosesAreTheModelsKinematicsAtTheLoggedQ) {
  const auto series = read_csv(run_dir() / "timeseries.csv");
  const auto poses = read_csv(run_dir() / "poses.csv");
  const core::Model model = core::load_urdf(test::panda_urdf());
  core::Data data(model);
  ASSERT_EQ(series.at("t").size(), poses.at("t").size());
  double worst = 0.0;
  for (size_t row = 0; row < series.at("t").size(); row += 37) {
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i)
      q[i] = series.at("q" + std::to_string(i + 1))[row];
    core::forward_kinematics(model, data, q);
    const int link = model.link_index("panda_link4");
    const Eigen::Isometry3d pose = core::link_pose(model, data, link);
    const std::string prefix = "link.panda_link4.";
    const Eigen::Vector3d p(poses.at(prefix + "x")[row], poses.at(prefix + "y")[row],
                            poses.at(prefix + "z")[row]);
    const Eigen::Quaterniond r(poses.at(prefix + "qw")[row], poses.at(prefix + "qx")[row],
                               poses.at(prefix + "qy")[row], poses.at(prefix + "qz")[row]);
    worst = std::max(worst, (p - pose.translation()).norm());
    worst = std::max(worst, Eigen::Quaterniond(pose.rotation()).angularDistance(r));
  }
  // q is logged to 9 significant digits, so FK of it agrees to about 1e-8.
  EXPECT_LT(worst, 1e-6);
}

TEST_F(View, EllipsoidAndControlPointAgreeWithTheTimeSeries) {
  const auto series = read_csv(run_dir() / "timeseries.csv");
  const auto poses = read_csv(run_dir() / "poses.csv");
  int active = 0;
  for (size_t row = 0; row < series.at("t").size(); ++row) {
    if (poses.at("control_link")[row] < 0) continue;
    ++active;
    // The Panda under a 6-D task has k = 1: Q = σ_1 (eq. 12), V_1 = the logged direction.
    ASSERT_EQ(poses.at("rank")[row], 1);
    EXPECT_NEAR(poses.at("sigma1")[row], series.at("quality")[row],
                1e-7 * series.at("quality")[row]);
    EXPECT_EQ(poses.at("sigma2")[row], 0.0);
    const Eigen::Vector3d axis(poses.at("axis1.x")[row], poses.at("axis1.y")[row],
                               poses.at("axis1.z")[row]);
    const Eigen::Vector3d direction(series.at("dir_x")[row], series.at("dir_y")[row],
                                    series.at("dir_z")[row]);
    EXPECT_NEAR(std::abs(axis.dot(direction)), 1.0, 1e-6);
    // ρ is the distance between the two witness points.
    const Eigen::Vector3d link(poses.at("control_point.x")[row], poses.at("control_point.y")[row],
                               poses.at("control_point.z")[row]);
    const Eigen::Vector3d obstacle(poses.at("obstacle_point.x")[row],
                                   poses.at("obstacle_point.y")[row],
                                   poses.at("obstacle_point.z")[row]);
    EXPECT_NEAR((link - obstacle).norm(), series.at("distance")[row], 1e-6);
  }
  EXPECT_GT(active, 100);  // the sphere stays within ρ_0 of link 4 for seconds
}

// The controller's tick leaves w out (no term reads it); the time series computes it at each
// sample, on the logged control point.
TEST_F(View, LoggedManipulabilityIsYoshikawasWAtTheControlPoint) {
  const auto series = read_csv(run_dir() / "timeseries.csv");
  const auto poses = read_csv(run_dir() / "poses.csv");
  const core::Model model = core::load_urdf(test::panda_urdf());
  core::Data data(model);
  Eigen::MatrixXd j_s(3, model.nq());
  int checked = 0;
  for (size_t row = 0; row < series.at("t").size(); row += 7) {
    const double w = series.at("manipulability")[row];
    if (series.at("control_link")[row] < 0) {
      EXPECT_TRUE(std::isnan(w)) << "row " << row;
      continue;
    }
    Eigen::VectorXd q(model.nq());
    for (int i = 0; i < model.nq(); ++i)
      q[i] = series.at("q" + std::to_string(i + 1))[row];
    core::forward_kinematics(model, data, q);
    const Eigen::Vector3d point(poses.at("control_point.x")[row], poses.at("control_point.y")[row],
                                poses.at("control_point.z")[row]);
    core::world_point_jacobian(model, data, static_cast<int>(series.at("control_link")[row]), point,
                               j_s);
    const Eigen::Vector3d sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(j_s).singularValues();
    EXPECT_NEAR(w, sigma.prod(), 1e-6 * sigma.prod()) << "row " << row;
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST_F(View, LongRunsAreDecimatedToTheBoundKeepingTheLastSample) {
  use_stand_in_template();
  const fs::path page = root_ / "decimated.html";
  const auto result =
      run_nsq("view " + run_dir().string() + " --out " + page.string() + " --max-frames 50");
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("50 frames per run of 800 logged samples"), std::string::npos)
      << result.output;
  const nlohmann::json data = page_data(page);
  ASSERT_EQ(data["runs"].size(), 1u);
  const nlohmann::json& run = data["runs"][0];
  EXPECT_EQ(run["mode"], "projected");
  EXPECT_EQ(run["samples"], 800);
  EXPECT_EQ(run["frames"], 50);
  const nlohmann::json& t = run["tracks"]["t"];
  ASSERT_EQ(t.size(), 50u);
  EXPECT_DOUBLE_EQ(t.front().get<double>(), 0.0);
  EXPECT_NEAR(t.back().get<double>(), 7.99, 1e-9);
  // Every body's pose per frame: 8 links with geometry and the sphere, 7 numbers each.
  EXPECT_EQ(run["tracks"]["links"].size(), 50u * 7u * data["geometry"]["links"].size());
  EXPECT_EQ(run["tracks"]["obstacles"].size(), 50u * 7u);
}

TEST_F(View, CompareFolderShowsEveryModeInItsOrder) {
  use_stand_in_template();
  const fs::path out = root_ / "compare";
  const auto result =
      run_nsq("compare " + test::source_path("scenarios/paper/fig5_approach_link4.yaml") +
              " --modes projected,none --out " + out.string() + " --view");
  ASSERT_EQ(result.status, 0) << result.output;
  const nlohmann::json data = page_data(out / "replay.html");
  ASSERT_EQ(data["runs"].size(), 2u);
  EXPECT_EQ(data["runs"][0]["mode"], "projected");
  EXPECT_EQ(data["runs"][1]["mode"], "none");
  EXPECT_EQ(data["scenario"], "fig5_approach_link4");
  EXPECT_EQ(data["runs"][1]["summary"]["contact_steps"].get<int>() > 0, true);
}

TEST_F(View, FolderWithoutTimeSeriesIsAClearError) {
  use_stand_in_template();
  fs::create_directories(root_ / "empty");
  const auto result = run_nsq("view " + (root_ / "empty").string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find((root_ / "empty").string() + ": no time series"), std::string::npos)
      << result.output;
  EXPECT_FALSE(fs::exists(root_ / "empty" / "replay.html"));
}

TEST_F(View, FolderFromAnOlderNsqIsAClearError) {
  use_stand_in_template();
  const fs::path old = root_ / "old";
  fs::create_directories(old);
  for (const char* file : {"timeseries.csv", "summary.json"})
    fs::copy_file(run_dir() / file, old / file);
  const auto result = run_nsq("view " + old.string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find((old / "poses.csv").string() + ": missing: the run was written by "
                                                              "nsq"),
            std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("re-run the scenario with this nsq"), std::string::npos);
}

TEST_F(View, MissingPageTemplateSaysWhatToBuild) {
  ::setenv("NSQ_VIEWER_TEMPLATE", (root_ / "no_such_template.html").c_str(), 1);
  const auto result = run_nsq("view " + run_dir().string());
  EXPECT_EQ(result.status, 1);
  EXPECT_NE(result.output.find("replay page template is missing"), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("nsq_viewer"), std::string::npos);
}

}  // namespace
}  // namespace nsq::app
