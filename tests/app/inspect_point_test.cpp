// `nsq inspect --point`: the "point" and "nsq" JSON sections against PANDA.md §6's reference
// values and against an independent computation — Jacobians by finite differences of forward
// kinematics, projectors and SVD by the paper's formulas typed in literally — at seeded random
// configurations on the Panda and on a generated 7R arm of other names and geometry; the text
// block; and the errors.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

using nlohmann::json;
using test::CompareMatrices;

test::CommandResult run_nsq(const std::string& arguments) {
  return test::run_nsq("inspect " + arguments);
}

Eigen::MatrixXd matrix_of(const json& rows, int cols) {
  Eigen::MatrixXd m(rows.size(), cols);
  for (size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), static_cast<size_t>(cols));
    for (int c = 0; c < cols; ++c)
      m(r, c) = rows[r][c].get<double>();
  }
  return m;
}

Eigen::VectorXd vector_of(const json& values) {
  Eigen::VectorXd v(values.size());
  for (size_t i = 0; i < values.size(); ++i)
    v[i] = values[i].get<double>();
  return v;
}

std::vector<std::string> keys_of(const json& object) {
  std::vector<std::string> keys;
  for (const auto& item : object.items())
    keys.push_back(item.key());
  return keys;
}

// Runs `nsq inspect ... --json` and returns the document (fails the test on a non-zero exit).
json inspect_json(const std::string& arguments) {
  const test::CommandResult result = run_nsq(arguments + " --json");
  EXPECT_EQ(result.status, 0) << result.output;
  if (result.status != 0) return json::object();
  return json::parse(result.output);
}

// ---------------------------------------------------------------------------------------------
// The independent computation.

struct Reference {
  Eigen::Vector3d position;
  Eigen::MatrixXd point_jacobian;  // 3×n
  int rank = 0;
  Eigen::VectorXd sigma;       // k
  Eigen::MatrixXd directions;  // k×3
  double quality = 0.0;
  double manipulability = 0.0;
};

Eigen::Vector3d rotation_difference(const Eigen::Matrix3d& plus, const Eigen::Matrix3d& minus) {
  const Eigen::AngleAxisd aa(plus * minus.transpose());
  return aa.angle() * aa.axis();
}

// Jacobians by central differences of forward kinematics (h = 1e-6: error ~1e-10), A from the
// CRBA (checked against KDL in the dynamics tests), then eq. 3 / eq. 17–19, 7, 8, 9, 12 and
// Yoshikawa's w literally.
Reference independent(const core::Model& model, const Eigen::VectorXd& q, int ee, int link,
                      const Eigen::Vector3d& offset, bool dynamic) {
  const int n = model.nq();
  const double h = 1e-6;
  core::Data data(model);
  Eigen::MatrixXd j_p(6, n), j_s(3, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += h;
    qm[j] -= h;
    core::forward_kinematics(model, data, qp);
    const Eigen::Isometry3d ee_plus = core::link_pose(model, data, ee);
    const Eigen::Vector3d point_plus = core::link_pose(model, data, link) * offset;
    core::forward_kinematics(model, data, qm);
    const Eigen::Isometry3d ee_minus = core::link_pose(model, data, ee);
    const Eigen::Vector3d point_minus = core::link_pose(model, data, link) * offset;
    j_p.col(j).head<3>() = (ee_plus.translation() - ee_minus.translation()) / (2 * h);
    j_p.col(j).tail<3>() = rotation_difference(ee_plus.linear(), ee_minus.linear()) / (2 * h);
    j_s.col(j) = (point_plus - point_minus) / (2 * h);
  }
  core::forward_kinematics(model, data, q);
  const Eigen::MatrixXd a = core::compute_mass_matrix(model, data);
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd n_transpose;
  if (dynamic) {
    const Eigen::MatrixXd a_inverse = a.inverse();
    const Eigen::MatrixXd j_bar =
        a_inverse * j_p.transpose() * (j_p * a_inverse * j_p.transpose()).inverse();
    n_transpose = identity - j_p.transpose() * j_bar.transpose();
  } else {
    n_transpose = identity - j_p.transpose() * (j_p * j_p.transpose()).inverse() * j_p;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(n_transpose * j_s.transpose(), Eigen::ComputeFullV);
  Reference reference;
  reference.position = core::link_pose(model, data, link) * offset;
  reference.point_jacobian = j_s;
  reference.rank = std::min(n - 6, 3);
  reference.sigma = svd.singularValues().head(reference.rank);
  reference.directions = svd.matrixV().leftCols(reference.rank).transpose();
  reference.quality = reference.sigma.prod();
  reference.manipulability = std::sqrt(std::max(0.0, (j_s * j_s.transpose()).determinant()));
  return reference;
}

// The Must-show tolerances: Q 1e-7 relative, σ 1e-8, directions 1e-6 up to sign, w 1e-8.
void expect_agreement(const json& doc, const Reference& reference, const std::string& context) {
  SCOPED_TRACE(context);
  const json& point = doc.at("point");
  EXPECT_TRUE(CompareMatrices(vector_of(point["position"]), reference.position, 1e-12));
  EXPECT_TRUE(CompareMatrices(matrix_of(point["jacobian"], reference.point_jacobian.cols()),
                              reference.point_jacobian, 1e-8));
  const json& nsq = doc.at("nsq");
  ASSERT_EQ(nsq["rank"].get<int>(), reference.rank);
  const double quality = nsq["quality"].get<double>();
  EXPECT_NEAR(quality, reference.quality, 1e-7 * reference.quality);
  EXPECT_TRUE(CompareMatrices(vector_of(nsq["sigma"]), reference.sigma, 1e-8));
  EXPECT_NEAR(nsq["manipulability"].get<double>(), reference.manipulability, 1e-8);
  const Eigen::MatrixXd directions = matrix_of(nsq["directions"], 3);
  ASSERT_EQ(directions.rows(), reference.rank);
  for (int i = 0; i < reference.rank; ++i) {
    const Eigen::Vector3d d = directions.row(i).transpose();
    const Eigen::Vector3d r = reference.directions.row(i).transpose();
    EXPECT_LT(std::min((d - r).norm(), (d + r).norm()), 1e-6) << "direction " << i;
    EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  }
  const std::string singularity = nsq["singularity"].get<std::string>();
  EXPECT_TRUE(singularity == "none" || singularity == "type1" || singularity == "type2");
}

// ---------------------------------------------------------------------------------------------
// A 7R arm that is not the Panda: other link and joint names, lengths, offsets, axis pattern.

std::string other_arm_urdf() {
  struct Segment {
    const char* xyz;
    const char* rpy;
    const char* axis;
    double mass;
  };
  const Segment segments[7] = {
      {"0 0 0.21", "0 0 0", "0 0 1", 3.2},       {"0 0.04 0.18", "0.3 0 0", "0 1 0", 2.9},
      {"0.02 0 0.34", "0 0 0.2", "0 0 1", 2.1},  {"0 -0.03 0.27", "0 0.25 0", "0 1 0", 1.8},
      {"0.05 0 0.24", "0 0 -0.4", "1 0 0", 1.2}, {"0 0.02 0.12", "-0.2 0 0", "0 1 0", 0.9},
      {"0.01 0 0.09", "0 0 0", "0 0 1", 0.4},
  };
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n<robot name=\"other_arm\">\n  <link name=\"pedestal\"/>\n";
  for (int i = 0; i < 7; ++i) {
    const std::string parent = i == 0 ? "pedestal" : "segment_" + std::to_string(i);
    const std::string child = "segment_" + std::to_string(i + 1);
    const Segment& s = segments[i];
    xml << "  <joint name=\"axis_" << char('a' + i) << "\" type=\"revolute\">\n"
        << "    <parent link=\"" << parent << "\"/><child link=\"" << child << "\"/>\n"
        << "    <origin xyz=\"" << s.xyz << "\" rpy=\"" << s.rpy << "\"/><axis xyz=\"" << s.axis
        << "\"/>\n    <limit lower=\"-2.6\" upper=\"2.6\" velocity=\"2\" effort=\"80\"/>\n"
        << "  </joint>\n  <link name=\"" << child << "\">\n    <inertial><origin xyz=\"0.01 0.0 "
        << 0.06 + 0.01 * i << "\" rpy=\"0 0 0\"/><mass value=\"" << s.mass << "\"/>\n"
        << "      <inertia ixx=\"" << 0.02 * s.mass << "\" ixy=\"0.001\" ixz=\"0\" iyy=\""
        << 0.018 * s.mass << "\" iyz=\"0\" izz=\"" << 0.008 * s.mass << "\"/></inertial>\n"
        << "  </link>\n";
  }
  xml << "  <joint name=\"mount\" type=\"fixed\"><parent link=\"segment_7\"/>"
      << "<child link=\"gripper_tip\"/><origin xyz=\"0 0 0.15\" rpy=\"0 0 0.5\"/></joint>\n"
      << "  <link name=\"gripper_tip\"/>\n</robot>\n";
  return xml.str();
}

std::string write_other_arm() {
  const std::string path = ::testing::TempDir() + "nsq_inspect_point_other_arm.urdf";
  std::ofstream(path) << other_arm_urdf();
  return path;
}

// Seeded random configurations, point links and offsets; both projectors.
void check_random_configurations(const std::string& urdf, const std::string& ee,
                                 const std::vector<std::string>& point_links, unsigned seed) {
  const core::Model model = core::load_urdf(urdf);
  ASSERT_EQ(model.nq(), 7);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset_value(-0.06, 0.06);
  for (int trial = 0; trial < 8; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const std::string& link = point_links[trial % point_links.size()];
    const Eigen::Vector3d offset(offset_value(rng), offset_value(rng), offset_value(rng));
    for (const std::string projector : {"kinematic", "dynamic"}) {
      const json doc =
          inspect_json(urdf + " --q " + test::join(q) + " --ee " + ee + " --point " + link +
                       " --offset " + test::join(offset) + " --projector " + projector);
      ASSERT_TRUE(doc.contains("nsq")) << "trial " << trial;
      EXPECT_EQ(doc["nsq"]["projector"], projector);
      EXPECT_EQ(doc["point"]["link"], link);
      EXPECT_TRUE(CompareMatrices(vector_of(doc["point"]["offset"]), offset, 0));
      const Reference reference =
          independent(model, q, model.link_index(ee), model.link_index(link), offset,
                      std::string(projector) == "dynamic");
      expect_agreement(doc, reference,
                       std::string(projector) + " " + link + " trial " + std::to_string(trial));
    }
  }
}

// ---------------------------------------------------------------------------------------------

const std::string kReady =
    "0,-0.78539816339744828,0,-2.3561944901923448,0,1.5707963267948966,"
    "0.78539816339744828";

TEST(InspectPoint, JsonHasExactlyTheDocumentedKeys) {
  const json doc =
      inspect_json(test::panda_urdf() + " --q " + kReady + " --ee panda_link8 --point panda_link4");
  EXPECT_EQ(keys_of(doc),
            (std::vector<std::string>{"ee", "gravity", "has_masses", "joints", "locked",
                                      "mass_matrix", "nsq", "point", "q", "total_mass"}));
  EXPECT_EQ(keys_of(doc["point"]),
            (std::vector<std::string>{"jacobian", "link", "offset", "position"}));
  EXPECT_EQ(keys_of(doc["nsq"]),
            (std::vector<std::string>{"basis_alignment", "directions", "manipulability",
                                      "projector", "quality", "rank", "sigma", "singularity"}));
  EXPECT_EQ(doc["point"]["link"], "panda_link4");
  EXPECT_EQ(doc["point"]["offset"].size(), 3u);
  EXPECT_EQ(doc["point"]["jacobian"].size(), 3u);
  EXPECT_EQ(doc["point"]["jacobian"][0].size(), 7u);
  EXPECT_EQ(doc["nsq"]["projector"], "kinematic");  // the default
  EXPECT_EQ(doc["nsq"]["rank"], 1);
  EXPECT_EQ(doc["nsq"]["sigma"].size(), 1u);
  EXPECT_EQ(doc["nsq"]["directions"].size(), 1u);
  EXPECT_EQ(doc["nsq"]["directions"][0].size(), 3u);
  EXPECT_EQ(doc["nsq"]["singularity"], "none");
  // One row per projector basis vector (n − r_P = 1), one column per J_S basis vector (rank 2).
  EXPECT_EQ(doc["nsq"]["basis_alignment"].size(), 1u);
  EXPECT_EQ(doc["nsq"]["basis_alignment"][0].size(), 2u);
  // Without --point neither section appears (inspect_test checks the exact base keys).
  const json plain = inspect_json(test::panda_urdf() + " --q " + kReady);
  EXPECT_FALSE(plain.contains("point"));
  EXPECT_FALSE(plain.contains("nsq"));
}

TEST(InspectPoint, MatchesPandaReferenceValues) {
  // PANDA.md §6 (KDL).
  const std::string base =
      test::panda_urdf() + " --q " + kReady + " --ee panda_link8 --point " + "panda_link4";
  const json kinematic = inspect_json(base + " --projector kinematic");
  EXPECT_NEAR(kinematic["nsq"]["quality"].get<double>(), 0.157584, 1e-6);
  EXPECT_TRUE(CompareMatrices(matrix_of(kinematic["nsq"]["directions"], 3),
                              Eigen::RowVector3d(0, 1, 0), 1e-6));
  EXPECT_TRUE(CompareMatrices(vector_of(kinematic["point"]["position"]),
                              Eigen::Vector3d(-0.165109, 0, 0.614782), 1e-6));
  const json dynamic = inspect_json(base + " --projector dynamic");
  EXPECT_EQ(dynamic["nsq"]["projector"], "dynamic");
  EXPECT_NEAR(dynamic["nsq"]["quality"].get<double>(), 0.187340, 1e-6);
  EXPECT_TRUE(CompareMatrices(matrix_of(dynamic["nsq"]["directions"], 3),
                              Eigen::RowVector3d(0, 1, 0), 1e-6));
  const json offset = inspect_json(base + " --offset 0,0.05,0");
  EXPECT_NEAR(offset["nsq"]["quality"].get<double>(), 0.138008, 1e-6);
  EXPECT_NEAR(offset["nsq"]["manipulability"].get<double>(), 0.002321, 1e-6);

  const std::string second = test::panda_urdf() + " --q 0.3,-0.5,0.4,-2.0,0.2,1.8,-0.3" +
                             " --ee panda_link8 --point panda_link4";
  const Eigen::RowVector3d direction(-0.591505, 0.784854, -0.184735);
  const json second_kinematic = inspect_json(second);
  EXPECT_NEAR(second_kinematic["nsq"]["quality"].get<double>(), 0.107607, 1e-6);
  EXPECT_TRUE(
      CompareMatrices(matrix_of(second_kinematic["nsq"]["directions"], 3), direction, 1e-6));
  const json second_dynamic = inspect_json(second + " --projector dynamic");
  EXPECT_NEAR(second_dynamic["nsq"]["quality"].get<double>(), 0.158167, 1e-6);
  EXPECT_TRUE(CompareMatrices(matrix_of(second_dynamic["nsq"]["directions"], 3), direction, 1e-6));
}

TEST(InspectPoint, AgreesWithAnIndependentComputationOnThePanda) {
  check_random_configurations(test::panda_urdf(), "panda_link8",
                              {"panda_link3", "panda_link4", "panda_link5", "panda_link6"}, 17);
}

TEST(InspectPoint, AgreesWithAnIndependentComputationOnAnother7RArm) {
  const std::string urdf = write_other_arm();
  check_random_configurations(urdf, "gripper_tip",
                              {"segment_3", "segment_4", "segment_5", "segment_6"}, 23);
  // The default frame (the chain's last link) is the primary task too.
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.2, 0.5, -0.3, 1.1, 0.4, -0.6, 0.1).finished();
  const json implicit = inspect_json(urdf + " --q " + test::join(q) + " --point segment_4");
  const json explicit_ee =
      inspect_json(urdf + " --q " + test::join(q) + " --ee gripper_tip --point " + "segment_4");
  EXPECT_EQ(implicit["ee"]["frame"], "gripper_tip");
  EXPECT_EQ(implicit["nsq"], explicit_ee["nsq"]);
}

TEST(InspectPoint, TextOutputIsReadable) {
  const test::CommandResult result =
      run_nsq(test::panda_urdf() + " --q " + kReady + " --point panda_link4 --offset 0,0.05,0");
  ASSERT_EQ(result.status, 0) << result.output;
  for (const std::string expected :
       {"point panda_link4",
        "null-space quality: primary task panda_link8 6-D pose, kinematic "
        "projector",
        "quality Q        0.138008", "manipulability w 0.002321", "singularity      none",
        "basis alignment"}) {
    EXPECT_NE(result.output.find(expected), std::string::npos) << expected << "\n" << result.output;
  }
}

TEST(InspectPoint, StiffnessProjectorWithUnitStiffnessPrintsTheKinematicQuality) {
  // Issue 21's must-show: K_q = I makes the stiffness-consistent projector the kinematic one.
  const std::string base = test::panda_urdf() + " --q " + kReady + " --point panda_link4";
  const test::CommandResult text =
      run_nsq(base + " --projector stiffness --stiffness 1,1,1,1,1,1,1");
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_NE(text.output.find("stiffness projector"), std::string::npos) << text.output;
  EXPECT_NE(text.output.find("quality Q        0.157584"), std::string::npos) << text.output;
  const json diagonal = inspect_json(base + " --projector stiffness --stiffness 1,1,1,1,1,1,1");
  EXPECT_EQ(diagonal["nsq"]["projector"], "stiffness");
  EXPECT_TRUE(CompareMatrices(matrix_of(diagonal["nsq"]["stiffness"], 7),
                              Eigen::MatrixXd::Identity(7, 7), 0.0));
  // The full matrix, row by row, is the same weight.
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(7, 7);
  const json full =
      inspect_json(base + " --projector stiffness --stiffness " +
                   test::join(Eigen::Map<const Eigen::VectorXd>(identity.data(), 49)));
  EXPECT_EQ(full["nsq"], diagonal["nsq"]);
}

TEST(InspectPoint, StiffnessProjectorAgreesWithTheFormulaTypedIn) {
  // A full, non-trivial K_q at a second pose: Q against I − J_Pᵀ (J^K)ᵀ,
  // J^K = K⁻¹ J_Pᵀ (J_P K⁻¹ J_Pᵀ)⁻¹, with this model's own Jacobians.
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, -0.5, 0.4, -2.0, 0.2, 1.8, -0.3).finished();
  Eigen::MatrixXd k = Eigen::VectorXd::LinSpaced(7, 600.0, 50.0).asDiagonal();
  k(0, 2) = k(2, 0) = 120.0;
  k(3, 4) = k(4, 3) = -30.0;
  const Eigen::MatrixXd k_rows = k.transpose();  // row-major order for --stiffness
  const json doc = inspect_json(test::panda_urdf() + " --q " + test::join(q) +
                                " --point panda_link4 --projector stiffness --stiffness " +
                                test::join(Eigen::Map<const Eigen::VectorXd>(k_rows.data(), 49)));
  const core::Model model = core::load_urdf(test::panda_urdf());
  core::Data data(model);
  core::forward_kinematics(model, data, q);
  Eigen::MatrixXd j_p(6, 7), j_s(3, 7);
  core::link_jacobian(model, data, model.link_index("panda_link8"), j_p);
  core::point_jacobian(model, data, model.link_index("panda_link4"), Eigen::Vector3d::Zero(), j_s);
  const Eigen::MatrixXd k_inverse = k.inverse();
  const Eigen::MatrixXd j_k =
      k_inverse * j_p.transpose() * (j_p * k_inverse * j_p.transpose()).inverse();
  const Eigen::MatrixXd n_k = Eigen::MatrixXd::Identity(7, 7) - j_p.transpose() * j_k.transpose();
  const double quality =
      Eigen::JacobiSVD<Eigen::MatrixXd>(n_k * j_s.transpose()).singularValues()[0];
  EXPECT_NEAR(doc["nsq"]["quality"].get<double>(), quality, 1e-9);
  // Not the kinematic or the dynamic value: the weight matters.
  const std::string plain = test::panda_urdf() + " --q " + test::join(q) + " --point panda_link4";
  EXPECT_GT(std::abs(inspect_json(plain)["nsq"]["quality"].get<double>() - quality), 1e-3);
  EXPECT_GT(std::abs(inspect_json(plain + " --projector dynamic")["nsq"]["quality"].get<double>() -
                     quality),
            1e-3);
}

TEST(InspectPoint, BadStiffnessIsAUsageError) {
  const std::string base = test::panda_urdf() + " --q " + kReady + " --point panda_link4";
  // A 7×7 matrix as --stiffness text, row by row.
  const auto rows = [](const Eigen::MatrixXd& m) {
    const Eigen::MatrixXd t = m.transpose();
    return test::join(Eigen::Map<const Eigen::VectorXd>(t.data(), t.size()));
  };
  Eigen::MatrixXd asymmetric = Eigen::MatrixXd::Identity(7, 7);
  asymmetric(0, 1) = 0.5;
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(7, 7);
  indefinite(0, 1) = indefinite(1, 0) = 2.0;
  const std::pair<std::string, std::string> cases[] = {
      {" --projector stiffness", "expected the joint stiffness in --stiffness"},
      {" --projector stiffness --stiffness 1,1,1", "got 3 values"},
      {" --projector stiffness --stiffness 1,1,1,0,1,1,1", "a stiffness <= 0"},
      {" --projector stiffness --stiffness " + rows(asymmetric), "it is not symmetric"},
      {" --projector stiffness --stiffness " + rows(indefinite), "it is not positive definite"},
      {" --projector kinematic --stiffness 1,1,1,1,1,1,1", "only used with --projector stiffness"},
  };
  for (const auto& [arguments, expected] : cases) {
    const test::CommandResult result = run_nsq(base + arguments);
    EXPECT_EQ(result.status, 2) << arguments;
    EXPECT_NE(result.output.find(expected), std::string::npos) << arguments << "\n"
                                                               << result.output;
  }
}

TEST(InspectPoint, UnknownPointLinkIsAUsageError) {
  const test::CommandResult result =
      run_nsq(test::panda_urdf() + " --q " + kReady + " --point panda_link42");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("--point"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("panda_link42"), std::string::npos) << result.output;
}

TEST(InspectPoint, BadOffsetIsAUsageError) {
  for (const std::string offset : {"0,0.05", "0,x,0", "1,2,3,4"}) {
    const test::CommandResult result =
        run_nsq(test::panda_urdf() + " --q " + kReady + " --point panda_link4 --offset " + offset);
    EXPECT_EQ(result.status, 2) << offset;
    EXPECT_NE(result.output.find("--offset"), std::string::npos) << result.output;
  }
}

}  // namespace
}  // namespace nsq::app
