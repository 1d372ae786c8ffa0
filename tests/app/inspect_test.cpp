// `nsq inspect` end to end: the command's JSON against core and against PANDA.md's reference
// values, its text output, and its errors.

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "app/cli/inspect.hpp"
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

Eigen::MatrixXd matrix_of(const json& rows) {
  Eigen::MatrixXd m(rows.size(), rows.at(0).size());
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c)
      m(r, c) = rows[r][c].get<double>();
  return m;
}

Eigen::VectorXd vector_of(const json& values) {
  Eigen::VectorXd v(values.size());
  for (size_t i = 0; i < values.size(); ++i)
    v[i] = values[i].get<double>();
  return v;
}

TEST(InspectCommand, JsonHasExactlyTheDocumentedKeys) {
  const test::CommandResult result = run_nsq(
      test::panda_urdf() + " --q " + test::join(test::panda_ready()) + " --ee panda_link8 --json");
  ASSERT_EQ(result.status, 0) << result.output;
  const json doc = json::parse(result.output);
  std::vector<std::string> keys;
  for (const auto& item : doc.items())
    keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"ee", "gravity", "has_masses", "joints", "locked",
                                            "mass_matrix", "q", "total_mass"}));
  std::vector<std::string> ee_keys;
  for (const auto& item : doc["ee"].items())
    ee_keys.push_back(item.key());
  EXPECT_EQ(ee_keys, (std::vector<std::string>{"frame", "jacobian", "position", "rotation"}));
  EXPECT_EQ(doc["joints"].size(), 7u);
  EXPECT_EQ(doc["joints"][0], "panda_joint1");
  EXPECT_EQ(doc["ee"]["frame"], "panda_link8");
  EXPECT_EQ(doc["ee"]["jacobian"].size(), 6u);
  EXPECT_EQ(doc["ee"]["jacobian"][0].size(), 7u);
  EXPECT_EQ(doc["mass_matrix"].size(), 7u);
  EXPECT_NEAR(doc["total_mass"].get<double>(), 16.062132, 1e-9);
  // PANDA.md §6 reference values (computed with KDL).
  EXPECT_TRUE(CompareMatrices(vector_of(doc["ee"]["position"]),
                              Eigen::Vector3d(0.306891, 0, 0.590282), 1e-6));
  Eigen::VectorXd g(7);
  g << 0, -1.771376, -0.644000, 18.573590, 0.633846, 1.693685, 0;
  EXPECT_TRUE(CompareMatrices(vector_of(doc["gravity"]), g, 1e-6));
}

TEST(InspectCommand, JsonAgreesWithCoreToFullPrecision) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  core::Data data(model);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const test::CommandResult result =
        run_nsq(test::panda_urdf() + " --q " + test::join(q) + " --json");
    ASSERT_EQ(result.status, 0) << result.output;
    const json doc = json::parse(result.output);
    core::forward_kinematics(model, data, q);
    const int ee = model.link_index("panda_link8");
    EXPECT_EQ(doc["ee"]["frame"], "panda_link8");  // the default frame is the last link
    Eigen::MatrixXd jacobian(6, 7);
    core::link_jacobian(model, data, ee, jacobian);
    EXPECT_TRUE(CompareMatrices(vector_of(doc["q"]), q, 0));
    EXPECT_TRUE(CompareMatrices(vector_of(doc["ee"]["position"]),
                                core::link_pose(model, data, ee).translation(), 1e-15));
    EXPECT_TRUE(CompareMatrices(matrix_of(doc["ee"]["rotation"]),
                                core::link_pose(model, data, ee).linear(), 1e-15));
    EXPECT_TRUE(CompareMatrices(matrix_of(doc["ee"]["jacobian"]), jacobian, 1e-15));
    EXPECT_TRUE(CompareMatrices(matrix_of(doc["mass_matrix"]),
                                core::compute_mass_matrix(model, data), 1e-15));
    EXPECT_TRUE(
        CompareMatrices(vector_of(doc["gravity"]), core::compute_gravity(model, data), 1e-15));
  }
}

TEST(InspectCommand, TextOutputIsReadable) {
  const test::CommandResult result =
      run_nsq(test::panda_urdf() + " --q " + test::join(test::panda_ready()));
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("panda_joint7"), std::string::npos);
  EXPECT_NE(result.output.find("total mass 16.062132 kg"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("frame panda_link8"), std::string::npos);
  EXPECT_NE(result.output.find("mass matrix"), std::string::npos);
}

TEST(InspectCommand, MissingUrdfIsNamedAndFails) {
  const test::CommandResult result = run_nsq("/no/such/robot.urdf --q 0,0,0,0,0,0,0");
  EXPECT_NE(result.status, 0);
  EXPECT_NE(result.output.find("/no/such/robot.urdf"), std::string::npos) << result.output;
}

TEST(InspectCommand, WrongJointCountIsAUsageError) {
  const test::CommandResult result = run_nsq(test::panda_urdf() + " --q 0,0,0");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("expected 7 values"), std::string::npos) << result.output;
}

TEST(InspectCommand, UnknownFrameIsAUsageError) {
  const test::CommandResult result =
      run_nsq(test::panda_urdf() + " --q 0,0,0,0,0,0,0 --ee panda_hand");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("panda_hand"), std::string::npos) << result.output;
}

TEST(InspectCommand, NonNumericJointValueIsAUsageError) {
  const test::CommandResult result = run_nsq(test::panda_urdf() + " --q 0,0,x,0,0,0,0");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("'x'"), std::string::npos) << result.output;
}

TEST(ParseVector, ReadsCommaSeparatedNumbers) {
  EXPECT_TRUE(
      CompareMatrices(parse_vector("1, -2.5,3e-1", "--v"), Eigen::Vector3d(1, -2.5, 0.3), 0));
  EXPECT_THROW(parse_vector("1,,2", "--v"), UsageError);
  EXPECT_THROW(parse_vector("1,inf", "--v"), UsageError);
  EXPECT_THROW(parse_vector("1,2x", "--v"), UsageError);
}

}  // namespace
}  // namespace nsq::app
