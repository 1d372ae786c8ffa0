// Issue 15 at the command's level: `nsq inspect` on the Panda with its hand, in each style the
// issue lists (tests/data/panda_hand), reports the Panda's seven joints, its FK, link-4
// Jacobian and null-space quality at link 4 to 1e-9, lists the hand and fingers in the
// distance table; a scenario pointed at such a file validates and the Bullet plant has the
// hand and fingers in its contact check; descriptions without masses refuse what needs them.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "app/cli/inspect.hpp"
#include "app/files/scenario.hpp"
#include "app/sim/world.hpp"
#include "collision/mesh.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

using nlohmann::json;
using test::source_path;

const std::string kQ = "0.3,-0.5,0.4,-2.0,0.2,1.8,-0.3";

std::vector<std::string> hand_files() {
  const std::string dir = source_path("tests/data/panda_hand/");
  return {dir + "panda_hand_mimic.urdf", dir + "panda_hand_massless_frames.urdf",
          dir + "panda_hand_obj_lines.urdf", dir + "panda_hand_no_inertials.urdf",
          dir + "hand_package/urdf/panda_hand_package.urdf"};
}

json inspect(const std::string& urdf, const std::string& projector = "kinematic",
             std::vector<InspectObstacle> obstacles = {}) {
  InspectOptions options;
  options.urdf = urdf;
  options.q = kQ;
  options.ee = "panda_link8";
  options.point = "panda_link4";
  options.offset = "0,0.05,0";
  options.projector = projector;
  options.obstacles = std::move(obstacles);
  options.json = true;
  std::ostringstream out;
  run_inspect(options, out);
  return json::parse(out.str());
}

double max_difference(const json& a, const json& b) {
  if (a.is_number()) return std::abs(a.get<double>() - b.get<double>());
  double worst = 0.0;
  EXPECT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size() && i < b.size(); ++i)
    worst = std::max(worst, max_difference(a[i], b[i]));
  return worst;
}

// Before issue 15: refused (mimic, mass 0, lines, package) or 9 joints with Q = 0 at link 4.
TEST(RobotDescriptions, InspectOnEveryHandStyleMatchesThePanda) {
  const json panda = inspect(test::panda_urdf());
  for (const std::string& file : hand_files()) {
    SCOPED_TRACE(file);
    const json hand = inspect(file);
    EXPECT_EQ(hand["joints"], panda["joints"]);
    ASSERT_EQ(hand["joints"].size(), 7u);
    for (const char* key : {"position", "rotation", "jacobian"})
      EXPECT_LE(max_difference(hand["ee"][key], panda["ee"][key]), 1e-9) << key;
    for (const char* key : {"position", "jacobian"})
      EXPECT_LE(max_difference(hand["point"][key], panda["point"][key]), 1e-9) << key;
    // The kinematic projector depends on the kinematics only: Q, sigma and V are the Panda's.
    for (const char* key : {"quality", "sigma", "manipulability"})
      EXPECT_LE(max_difference(hand["nsq"][key], panda["nsq"][key]), 1e-9) << key;
    // V up to sign.
    const double same = max_difference(hand["nsq"]["directions"], panda["nsq"]["directions"]);
    json flipped = panda["nsq"]["directions"];
    for (auto& row : flipped)
      for (auto& x : row)
        x = -x.get<double>();
    EXPECT_LE(std::min(same, max_difference(hand["nsq"]["directions"], flipped)), 1e-9);
    EXPECT_GT(hand["nsq"]["quality"].get<double>(), 0.05);  // not the 0 of a 9-joint reading
    EXPECT_EQ(hand["locked"].size(), 2u);
  }
}

TEST(RobotDescriptions, GravityIncludesTheHandAndNoInertialsSaySo) {
  const json panda = inspect(test::panda_urdf());
  const json hand = inspect(hand_files()[0]);
  EXPECT_NEAR(hand["total_mass"].get<double>(), panda["total_mass"].get<double>() + 0.93, 1e-9);
  // The hand pulls on joints 2, 4 and 6 at this pose; KDL checks the values (crosscheck).
  EXPECT_GT(std::abs(hand["gravity"][1].get<double>() - panda["gravity"][1].get<double>()), 0.5);
  const json none = inspect(hand_files()[3]);
  EXPECT_FALSE(none["has_masses"].get<bool>());
  EXPECT_EQ(none["total_mass"].get<double>(), 0.0);
  InspectOptions text;
  text.urdf = hand_files()[3];
  text.q = kQ;
  text.ee = "panda_link8";
  std::ostringstream out;
  run_inspect(text, out);
  EXPECT_NE(out.str().find("no masses: no link has an <inertial>"), std::string::npos);
  try {
    inspect(hand_files()[3], "dynamic");
    ADD_FAILURE() << "the dynamic projector ran without masses";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "link 'panda_link1' has no mass: runs need the link masses (<inertial>)"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobotDescriptions, DistanceTableListsTheHandAndFingers) {
  InspectObstacle sphere;
  sphere.mesh = source_path("assets/obstacles/sphere.obj");
  sphere.pose = "0.5,0.3,0.5";
  const json doc = inspect(hand_files()[0], "kinematic", {sphere});
  std::set<std::string> links;
  for (const json& pair : doc["distances"])
    links.insert(pair["link"].get<std::string>());
  for (const char* link : {"panda_hand", "panda_leftfinger", "panda_rightfinger", "panda_link4"})
    EXPECT_EQ(links.count(link), 1u) << link;
}

TEST(RobotDescriptions, InspectLocksAFingerOnRequest) {
  InspectOptions options;
  options.urdf = hand_files()[1];
  options.q = kQ;
  options.ee = "panda_link8";
  options.locks = {"panda_finger_joint1=0.02", "panda_finger_joint2=0.04"};
  options.json = true;
  std::ostringstream out;
  run_inspect(options, out);
  const json doc = json::parse(out.str());
  EXPECT_EQ(doc["locked"]["panda_finger_joint1"].get<double>(), 0.02);
  EXPECT_EQ(doc["locked"]["panda_finger_joint2"].get<double>(), 0.04);
  options.locks = {"panda_finger_joint1"};
  EXPECT_THROW(run_inspect(options, out), UsageError);
  options.locks = {"panda_joint2=0.1"};
  EXPECT_THROW(run_inspect(options, out), core::ModelError);
}

// The Fig. 5 scenario pointed at a hand file: it validates, and Bullet's arm has the hand's and
// the fingers' meshes in its contact check (an obstacle placed on each is reported).
TEST(RobotDescriptions, Fig5WithTheHandValidatesAndTheHandIsInTheContactCheck) {
  const Scenario scenario = load_scenario(source_path("tests/data/scenarios/fig5_panda_hand.yaml"));
  const core::Model& model = scenario.model;
  EXPECT_EQ(model.nq(), 7);
  EXPECT_EQ(scenario.robot.ee, "panda_link8");
  ASSERT_EQ(model.locked.size(), 2u);
  EXPECT_EQ(model.locked[0].value, 0.02);  // robot.locked
  EXPECT_EQ(model.locked[1].value, 0.02);  // the mimic follows
  const collision::TriangleMesh sphere = collision::load_mesh(
      source_path("assets/obstacles/sphere.obj"), {Eigen::Vector3d::Constant(0.3)});
  core::Data data(model);
  core::forward_kinematics(model, data, scenario.robot.q0);
  for (const char* name : {"panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
    SCOPED_TRACE(name);
    const int link = model.link_index(name);
    WorldOptions options;
    options.gravity = Eigen::Vector3d::Zero();
    World world(model, options);
    world.set_state(scenario.robot.q0, Eigen::VectorXd::Zero(7));
    // A 1.5 cm sphere at the centre of the link's first collision element.
    const core::Link& l = model.links[link];
    const Eigen::Isometry3d pose(Eigen::Translation3d(
        (core::link_pose(model, data, link) * l.collisions.front().origin).translation()));
    world.add_obstacle(sphere, pose, true);
    world.step(Eigen::VectorXd::Zero(7));
    std::set<int> touched;
    for (const Contact& contact : world.contacts())
      touched.insert(contact.link);
    EXPECT_EQ(touched.count(link), 1u);
  }
}

// controller.urdf (issue 14) is reduced as the plant is (issue 15): to robot.ee, with the
// plant's locked values. Loaded whole, this file was refused (a mimic joint in a full tree).
TEST(RobotDescriptions, ControllerUrdfIsReducedToThePlantsChain) {
  const std::string hand = source_path("tests/data/panda_hand/panda_hand_mimic.urdf");
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "nsq_controller_urdf_hand.yaml";
  {
    std::ofstream out(file);
    out << "robot:\n  urdf: " << hand << "\n  ee: panda_link8\n"
        << "  locked: {panda_finger_joint1: 0.03}\n"
        << "controller:\n  urdf: " << hand << "\n";
  }
  const Scenario scenario = load_scenario(file);
  std::filesystem::remove(file);
  const core::Model& own = scenario.controller_model;
  ASSERT_EQ(own.nq(), 7);
  EXPECT_EQ(own.links[own.last_link()].name, "panda_link8");
  ASSERT_EQ(own.locked.size(), 2u);
  for (const core::LockedJoint& locked : own.locked)
    EXPECT_EQ(locked.value, 0.03) << locked.name;  // finger 2 mimics finger 1
  EXPECT_DOUBLE_EQ(own.total_mass(), scenario.model.total_mass());
}

}  // namespace
}  // namespace nsq::app
