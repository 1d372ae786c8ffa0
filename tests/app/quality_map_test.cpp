// `nsq quality-map`: every cell against the projector formulas typed in literally (kinematic,
// dynamic, stiffness) at that cell's pose, K_q = I reproducing the kinematic map, where two
// maps differ most, the CSV round trip, and the command: files, figures and bad options.

#include "app/report/quality_map.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Dense>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;
using core::ProjectorKind;
using test::CompareMatrices;

// A full joint stiffness K_q (N·m/rad) with some coupling.
Eigen::MatrixXd coupled_stiffness() {
  Eigen::MatrixXd k = Eigen::VectorXd::LinSpaced(7, 600.0, 50.0).asDiagonal();
  k(0, 2) = k(2, 0) = 150.0;
  k(1, 3) = k(3, 1) = -80.0;
  return k;
}

QualityMapOptions link4_over_q1_q3(const core::Model& model, int steps) {
  QualityMapOptions options;
  options.q = test::panda_ready();
  options.link = model.link_index("panda_link4");
  options.ee = model.link_index("panda_link8");
  options.joints = {0, 2};
  options.ranges = {Eigen::Vector2d(-1.0, 1.5), Eigen::Vector2d(-2.0, 0.5)};
  options.steps = steps;
  options.projectors = {ProjectorKind::kKinematic, ProjectorKind::kDynamic,
                        ProjectorKind::kStiffness};
  options.projector_options.stiffness = coupled_stiffness();
  return options;
}

// Q = σ_1 of (I − J_Pᵀ (J^W)ᵀ) J_Sᵀ, J^W = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹, typed in (k = 1).
double formula_quality(const Eigen::MatrixXd& j_p, const Eigen::MatrixXd& j_s,
                       const Eigen::MatrixXd& w) {
  const Eigen::MatrixXd w_inverse = w.inverse();
  const Eigen::MatrixXd j_w =
      w_inverse * j_p.transpose() * (j_p * w_inverse * j_p.transpose()).inverse();
  const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(7, 7) - j_p.transpose() * j_w.transpose();
  return Eigen::JacobiSVD<Eigen::MatrixXd>(n * j_s.transpose()).singularValues()[0];
}

TEST(QualityMap, EveryCellIsTheFormulaAtItsPose) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  QualityMapOptions options = link4_over_q1_q3(model, 7);
  // Off the link's origin: that point moves on a sphere about the shoulder (joints 1–3 meet
  // there), so its J_S has rank 2 and w is rounding noise around 0.
  options.offset = Eigen::Vector3d(0, 0.05, 0);
  const std::vector<QualityMap> maps = compute_quality_maps(model, options);
  ASSERT_EQ(maps.size(), 3u);
  core::Data data(model);
  Eigen::MatrixXd j_p(6, 7), j_s(3, 7);
  for (int i = 0; i < options.steps; ++i) {
    for (int j = 0; j < options.steps; ++j) {
      Eigen::VectorXd q = options.q;
      q[0] = -1.0 + 2.5 * i / (options.steps - 1);
      q[2] = -2.0 + 2.5 * j / (options.steps - 1);
      core::forward_kinematics(model, data, q);
      core::link_jacobian(model, data, options.ee, j_p);
      core::point_jacobian(model, data, options.link, options.offset, j_s);
      const Eigen::MatrixXd a = core::compute_mass_matrix(model, data);
      const Eigen::MatrixXd weights[] = {Eigen::MatrixXd::Identity(7, 7), a, coupled_stiffness()};
      const double w = std::sqrt((j_s * j_s.transpose()).determinant());
      for (int p = 0; p < 3; ++p) {
        const QualityMap& map = maps[p];
        EXPECT_NEAR(map.axis_a[i], q[0], 1e-15);
        EXPECT_NEAR(map.axis_b[j], q[2], 1e-15);
        EXPECT_NEAR(map.quality(i, j), formula_quality(j_p, j_s, weights[p]), 1e-9)
            << core::projector_name(map.kind) << " at " << i << ", " << j;
        ASSERT_EQ(map.sigma.size(), 1u);  // k = 1: Q = σ_1
        EXPECT_EQ(map.sigma[0](i, j), map.quality(i, j));
        EXPECT_NEAR(map.manipulability(i, j), w, 1e-12);
      }
    }
  }
}

TEST(QualityMap, JointOneTurnsTheWholeArmAndChangesNothing) {
  // q1 turns the arm about the vertical axis: J_P and J_S rotate with it, A and K_q do not
  // change, so Q and w are the same along every q1 line of the map, under every projector.
  const core::Model model = core::load_urdf(test::panda_urdf());
  QualityMapOptions options = link4_over_q1_q3(model, 9);
  options.offset = Eigen::Vector3d(0, 0.05, 0);  // off the shoulder's centre, so w > 0
  options.ranges[0] = Eigen::Vector2d(-2.8, 2.8);
  for (const QualityMap& map : compute_quality_maps(model, options)) {
    for (int i = 1; i < options.steps; ++i) {
      EXPECT_TRUE(CompareMatrices(map.quality.row(i), map.quality.row(0), 1e-12))
          << core::projector_name(map.kind);
      EXPECT_TRUE(CompareMatrices(map.manipulability.row(i), map.manipulability.row(0), 1e-12));
    }
    EXPECT_GT(map.manipulability.minCoeff(), 1e-4);
    EXPECT_GT(map.quality.row(0).maxCoeff() - map.quality.row(0).minCoeff(), 1e-3);  // q3 matters
  }
}

TEST(QualityMap, UnitStiffnessMapIsTheKinematicMapAndDifferencesAreLocated) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  QualityMapOptions options = link4_over_q1_q3(model, 9);
  options.projector_options.stiffness = core::JointMatrix::Identity(7, 7) * 3.0;
  const std::vector<QualityMap> maps = compute_quality_maps(model, options);
  EXPECT_TRUE(CompareMatrices(maps[2].quality, maps[0].quality, 1e-12));
  const std::vector<QualityMapDifference> differences = compare_quality_maps(maps);
  ASSERT_EQ(differences.size(), 3u);  // kinematic–dynamic, kinematic–stiffness, dynamic–stiffness
  EXPECT_EQ(differences[0].first, ProjectorKind::kKinematic);
  EXPECT_EQ(differences[0].second, ProjectorKind::kDynamic);
  EXPECT_LT(differences[1].largest, 1e-12);
  // The reported cell is where |ΔQ| is largest, and its values are the maps' there.
  const Eigen::MatrixXd gap = (maps[0].quality - maps[1].quality).cwiseAbs();
  const QualityMapDifference& d = differences[0];
  EXPECT_EQ(d.largest, gap.maxCoeff());
  EXPECT_GT(d.largest, 1e-3);
  EXPECT_DOUBLE_EQ(d.mean, gap.mean());
  bool found = false;
  for (int i = 0; i < options.steps; ++i) {
    for (int j = 0; j < options.steps; ++j) {
      if (maps[0].axis_a[i] == d.a && maps[0].axis_b[j] == d.b) {
        found = true;
        EXPECT_EQ(gap(i, j), d.largest);
        EXPECT_EQ(maps[0].quality(i, j), d.value_first);
        EXPECT_EQ(maps[1].quality(i, j), d.value_second);
      }
    }
  }
  EXPECT_TRUE(found);
}

TEST(QualityMap, CsvHoldsEveryCellWithGridBlocks) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const std::vector<QualityMap> maps = compute_quality_maps(model, link4_over_q1_q3(model, 4));
  const fs::path file =
      fs::temp_directory_path() / ("nsq_quality_map_" + std::to_string(::getpid()) + ".csv");
  write_quality_map_csv(maps[1], {"panda_joint1", "panda_joint3"}, file);
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "panda_joint1,panda_joint3,quality,sigma_1,manipulability");
  int rows = 0, blanks = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      ++blanks;
      continue;
    }
    std::stringstream cells(line);
    std::string cell;
    std::vector<double> values;
    while (std::getline(cells, cell, ','))
      values.push_back(std::stod(cell));
    ASSERT_EQ(values.size(), 5u);
    const int i = rows / 4, j = rows % 4;
    EXPECT_EQ(values[0], maps[1].axis_a[i]);
    EXPECT_EQ(values[1], maps[1].axis_b[j]);
    EXPECT_EQ(values[2], maps[1].quality(i, j));  // 17 digits: exact round trip
    EXPECT_EQ(values[4], maps[1].manipulability(i, j));
    ++rows;
  }
  fs::remove(file);
  EXPECT_EQ(rows, 16);
  EXPECT_EQ(blanks, 4);
}

const std::string kReady =
    "0,-0.78539816339744828,0,-2.3561944901923448,0,1.5707963267948966,0.78539816339744828";

TEST(QualityMapCommand, WritesCsvAndAHeatMapPerProjector) {
  const fs::path out =
      fs::temp_directory_path() / ("nsq_quality_map_cli_" + std::to_string(::getpid()));
  const test::CommandResult result =
      test::run_nsq("quality-map " + test::panda_urdf() + " --q " + kReady +
                    " --point panda_link4 --joints panda_joint1,3 --steps 6 --stiffness "
                    "600,600,600,600,250,150,50"
                    " --out " +
                    out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  for (const std::string kind : {"kinematic", "dynamic", "stiffness"}) {
    const fs::path csv = out / ("quality_map_" + kind + ".csv");
    const fs::path png = out / ("quality_map_" + kind + ".png");
    EXPECT_TRUE(fs::exists(csv)) << csv;
    std::ifstream figure(png, std::ios::binary);
    char magic[8] = {};
    figure.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG") << png;
    EXPECT_NE(result.output.find("wrote " + png.string()), std::string::npos) << result.output;
  }
  EXPECT_TRUE(fs::exists(out / "quality_map.gp"));
  EXPECT_NE(result.output.find("kinematic vs dynamic: largest |dQ| "), std::string::npos)
      << result.output;
  EXPECT_NE(result.output.find("dynamic vs stiffness: largest |dQ| "), std::string::npos);
  fs::remove_all(out);
}

TEST(QualityMapCommand, BadOptionsAreUsageErrors) {
  const std::string base = "quality-map " + test::panda_urdf() + " --q " + kReady +
                           " --point panda_link4 --no-plot --out " +
                           (fs::temp_directory_path() / "nsq_quality_map_bad").string();
  const std::pair<std::string, std::string> cases[] = {
      {" --joints 1,1", "--joints: expected two different joints"},
      {" --joints 1", "--joints: expected two joints"},
      {" --joints panda_joint9,3", "'panda_joint9' is neither a movable joint"},
      {" --joints 1,3 --range-a 1,0", "--range-a: expected lo,hi with lo < hi"},
      {" --joints 1,3 --projectors stiffness", "expected the joint stiffness in --stiffness"},
      {" --joints 1,3 --projectors kinematic,kinematic", "'kinematic' is given twice"},
      {" --joints 1,3 --projectors inertial", "'inertial' is not a projector"},
      {" --joints 1,3 --stiffness 1,2", "--stiffness: expected 7 joint stiffnesses"},
      {" --joints 1,3 --steps 1", "--steps"},
  };
  for (const auto& [arguments, expected] : cases) {
    const test::CommandResult result = test::run_nsq(base + arguments);
    EXPECT_EQ(result.status, 2) << arguments << "\n" << result.output;
    EXPECT_NE(result.output.find(expected), std::string::npos) << arguments << "\n"
                                                               << result.output;
  }
  fs::remove_all(fs::temp_directory_path() / "nsq_quality_map_bad");
}

}  // namespace
}  // namespace nsq::app
