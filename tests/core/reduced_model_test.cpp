// Real robot descriptions (issue 15): the Panda with its hand in the styles users have it.
// The reduced model (the chain to the end effector, the rest locked), mimic joints, mass 0
// links, package:// found by package.xml, descriptions without inertials. Every case is a
// file under tests/data/panda_hand (generate_hand_files.py) that the loader refused or
// misread before.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "core/data.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

namespace fs = std::filesystem;
using test::CompareMatrices;
using test::source_path;

const double kHandMass = 0.73 + 2 * 0.1;  // kg: hand and two fingers (generate_hand_files.py)

std::string hand_file(const std::string& name) {
  return source_path("tests/data/panda_hand/" + name);
}

const std::vector<std::string>& hand_files() {
  static const std::vector<std::string> files = {
      hand_file("panda_hand_mimic.urdf"), hand_file("panda_hand_massless_frames.urdf"),
      hand_file("panda_hand_obj_lines.urdf"), hand_file("panda_hand_no_inertials.urdf"),
      hand_file("hand_package/urdf/panda_hand_package.urdf")};
  return files;
}

UrdfOptions to_flange(std::map<std::string, double> locked = {}) {
  UrdfOptions options;
  options.ee = "panda_link8";
  options.locked = std::move(locked);
  return options;
}

std::string message_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const ModelError& error) {
    return error.what();
  }
  return "";
}

// Sets an environment variable for one scope and restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    const char* old = std::getenv(name);
    if (old != nullptr) old_ = old;
    had_ = old != nullptr;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) {
      ::setenv(name_, old_.c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

// Before issue 15: "mimic joints are not supported"; without the mimic, 9 joints.
TEST(ReducedModel, MimicHandIsTheArmsSevenJointsWithTheFingersLocked) {
  const Model model = load_urdf(hand_file("panda_hand_mimic.urdf"), to_flange());
  ASSERT_EQ(model.nq(), 7);
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(model.joints[i].name, "panda_joint" + std::to_string(i + 1));
  ASSERT_EQ(model.locked.size(), 2u);
  EXPECT_EQ(model.locked[0].name, "panda_finger_joint1");
  EXPECT_EQ(model.locked[0].value, 0.0);  // 0 is within [0, 0.04]
  EXPECT_EQ(model.locked[1].name, "panda_finger_joint2");
  EXPECT_EQ(model.locked[1].mimics, "panda_finger_joint1");
  EXPECT_EQ(model.links[model.last_link()].name, "panda_link8");
  // The hand and the fingers are rigid parts of joint 7's body.
  for (const char* link : {"panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
    const int l = model.link_index(link);
    ASSERT_GE(l, 0) << link;
    EXPECT_EQ(model.links[l].joint, 6) << link;
    EXPECT_FALSE(model.links[l].collisions.empty()) << link;
  }
  const Model panda = load_urdf(test::panda_urdf());
  EXPECT_NEAR(model.total_mass(), panda.total_mass() + kHandMass, 1e-12);
  EXPECT_NEAR(model.joints[6].body.mass, panda.joints[6].body.mass + kHandMass, 1e-12);
}

TEST(ReducedModel, LockedLinksMergeIntoTheirBodyByTheParallelAxisTheorem) {
  const Model model = load_urdf(hand_file("panda_hand_mimic.urdf"), to_flange());
  const Model panda = load_urdf(test::panda_urdf());
  // Joint 7's body = link 7 + the hand and fingers, each moved into joint 7's frame.
  Inertial expected = panda.joints[6].body;
  for (const char* name : {"panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
    const Link& link = model.links[model.link_index(name)];
    expected = combine(expected, transform(link.inertial, link.placement));
  }
  const Inertial& body = model.joints[6].body;
  EXPECT_NEAR(body.mass, expected.mass, 1e-12);
  EXPECT_TRUE(CompareMatrices(body.com, expected.com, 1e-12));
  EXPECT_TRUE(CompareMatrices(body.inertia, expected.inertia, 1e-12));
  // The hand's COM in link 7's frame, by hand: link 8 is 0.107 along z, the hand turned by
  // -pi/4 about z, its COM (0, 0.0015244, 0.0275912) in the hand frame.
  const Link& hand = model.links[model.link_index("panda_hand")];
  const double c = std::cos(-M_PI / 4), s = std::sin(-M_PI / 4);
  const Eigen::Vector3d hand_com(-s * 0.0015244, c * 0.0015244, 0.107 + 0.0275912);
  EXPECT_TRUE(CompareMatrices(hand.placement * hand.inertial.com, hand_com, 1e-12));
}

// Before: the finger joints counted as arm joints (9), so FK/Jacobians had other columns.
TEST(ReducedModel, EveryHandStyleHasThePandasKinematics) {
  const Model panda = load_urdf(test::panda_urdf());
  Data panda_data(panda);
  std::mt19937 rng{15};
  for (const std::string& file : hand_files()) {
    SCOPED_TRACE(file);
    const Model model = load_urdf(file, to_flange());
    ASSERT_EQ(model.nq(), 7);
    Data data(model);
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q =
          test::random_configuration(rng, panda.lower_limits(), panda.upper_limits());
      forward_kinematics(panda, panda_data, q);
      forward_kinematics(model, data, q);
      for (const char* frame : {"panda_link4", "panda_link8"}) {
        const int a = model.link_index(frame), b = panda.link_index(frame);
        EXPECT_TRUE(CompareMatrices(link_pose(model, data, a).matrix(),
                                    link_pose(panda, panda_data, b).matrix(), 1e-12));
        Eigen::MatrixXd ja(6, 7), jb(6, 7);
        link_jacobian(model, data, a, ja);
        link_jacobian(panda, panda_data, b, jb);
        EXPECT_TRUE(CompareMatrices(ja, jb, 1e-12)) << frame;
      }
    }
  }
}

TEST(ReducedModel, GravityCarriesTheHand) {
  // At q = 0 with joint 4 bent the hand's weight shows in the shoulder torque: the extra
  // torque at joint 2 is the hand's weight times its horizontal lever (checked against KDL in
  // tests/crosscheck as well).
  const Model model = load_urdf(hand_file("panda_hand_mimic.urdf"), to_flange());
  const Model panda = load_urdf(test::panda_urdf());
  Data data(model), panda_data(panda);
  const Eigen::VectorXd q = test::panda_ready();
  forward_kinematics(model, data, q);
  forward_kinematics(panda, panda_data, q);
  const Eigen::VectorXd extra = compute_gravity(model, data) - compute_gravity(panda, panda_data);
  // The combined COM of the hand and fingers in the world, from the model's link poses.
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const char* name : {"panda_hand", "panda_leftfinger", "panda_rightfinger"}) {
    const int l = model.link_index(name);
    moment +=
        model.links[l].inertial.mass * (link_pose(model, data, l) * model.links[l].inertial.com);
  }
  const Eigen::Vector3d com = moment / kHandMass;
  // Joint 1's axis is vertical: gravity does no work on it.
  EXPECT_NEAR(extra[0], 0.0, 1e-12);
  // Joint 2: axis through the shoulder (origin at z = 0.333) along joint 2's z in the world.
  Eigen::MatrixXd j(6, 7);
  link_jacobian(model, data, model.link_index("panda_link2"), j);
  const Eigen::Vector3d axis2 = j.block<3, 1>(3, 1);
  const Eigen::Vector3d shoulder(0, 0, 0.333);
  const double expected2 =
      -axis2.dot((com - shoulder).cross(Eigen::Vector3d(0, 0, -9.81 * kHandMass)));
  EXPECT_NEAR(extra[1], expected2, 1e-9);
  EXPECT_GT(std::abs(extra[1]), 1.0);  // N·m: the hand is not negligible
}

TEST(ReducedModel, LockedValuesMoveTheFingersAndMimicFollows) {
  const Model model =
      load_urdf(hand_file("panda_hand_mimic.urdf"), to_flange({{"panda_finger_joint1", 0.03}}));
  const Model closed = load_urdf(hand_file("panda_hand_mimic.urdf"), to_flange());
  const auto moved = [&](const char* link) {
    const Link& a = model.links[model.link_index(link)];
    const Link& b = closed.links[closed.link_index(link)];
    // The displacement in the hand frame.
    const Link& hand = closed.links[closed.link_index("panda_hand")];
    return Eigen::Vector3d(hand.placement.linear().transpose() *
                           (a.placement.translation() - b.placement.translation()));
  };
  EXPECT_TRUE(CompareMatrices(moved("panda_leftfinger"), Eigen::Vector3d(0, 0.03, 0), 1e-12));
  // finger 2 = 1 * finger 1 + 0 along -y.
  EXPECT_TRUE(CompareMatrices(moved("panda_rightfinger"), Eigen::Vector3d(0, -0.03, 0), 1e-12));
  EXPECT_EQ(model.locked[1].value, 0.03);
}

TEST(ReducedModel, BadLocksSayWhatIsWrong) {
  const std::string file = hand_file("panda_hand_mimic.urdf");
  EXPECT_NE(message_of([&] {
              load_urdf(file, to_flange({{"panda_joint4", -1.0}}));
            }).find("locked joint 'panda_joint4': it is on the chain to 'panda_link8'"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              load_urdf(file, to_flange({{"no_joint", 0.0}}));
            }).find("locked joint 'no_joint': no joint of that name"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              load_urdf(file, to_flange({{"panda_finger_joint1", 0.05}}));
            }).find("is outside its limits"),
            std::string::npos);
  EXPECT_NE(message_of([&] {
              load_urdf(file, to_flange({{"panda_finger_joint2", 0.01}}));
            }).find("a mimic joint of 'panda_finger_joint1': lock that"),
            std::string::npos);
  UrdfOptions bad_ee;
  bad_ee.ee = "no_link";
  EXPECT_NE(message_of([&] { load_urdf(file, bad_ee); }).find("no link named 'no_link'"),
            std::string::npos);
}

TEST(ReducedModel, MimicJointsAreRefusedOnTheChainAndInAFullTree) {
  const std::string message = message_of(
      [] { load_urdf(source_path("tests/data/urdf/bad/hand_mimic_on_chain.urdf"), to_flange()); });
  EXPECT_NE(message.find("joint 'panda_joint7' is on the chain to 'panda_link8' and is a mimic "
                         "joint of 'panda_joint6'"),
            std::string::npos)
      << message;
  const std::string full = message_of([] { load_urdf(hand_file("panda_hand_mimic.urdf")); });
  EXPECT_NE(full.find("name the end effector"), std::string::npos) << full;
}

TEST(ReducedModel, TheDefaultChainEndIsWhereTheTreeBranches) {
  UrdfOptions options;
  options.ee = "";
  const Model model = load_urdf(hand_file("panda_hand_mimic.urdf"), options);
  EXPECT_EQ(model.nq(), 7);
  EXPECT_EQ(model.links[model.last_link()].name, "panda_hand_tcp");
  // A plain chain ends at its last link, as before.
  const Model panda = load_urdf(test::panda_urdf(), options);
  EXPECT_EQ(panda.links[panda.last_link()].name, "panda_link8");
}

// Before: "mass must be finite and > 0".
TEST(MasslessLinks, MassZeroIsAMasslessLinkAndSaidSo) {
  const Model model = load_urdf(hand_file("panda_hand_massless_frames.urdf"), to_flange());
  const Model mimic = load_urdf(hand_file("panda_hand_mimic.urdf"), to_flange());
  EXPECT_EQ(model.nq(), 7);
  EXPECT_EQ(model.locked.size(), 2u);  // two independent fingers, both locked
  EXPECT_NEAR(model.total_mass(), mimic.total_mass(), 1e-12);
  EXPECT_EQ(model.links[model.link_index("panda_hand_tcp")].inertial.mass, 0.0);
  EXPECT_TRUE(model.links[model.link_index("panda_link8")].inertial.inertia.isZero());
  EXPECT_TRUE(CompareMatrices(model.joints[6].body.inertia, mimic.joints[6].body.inertia, 1e-15));
  ASSERT_EQ(model.notes.size(), 1u);
  EXPECT_NE(model.notes[0].find("2 link(s) with mass 0 taken as massless"), std::string::npos)
      << model.notes[0];
  EXPECT_NE(model.notes[0].find("'panda_link8', 'panda_hand_tcp'"), std::string::npos);
  // A negative mass is still an error.
  const std::string message = message_of(
      [] { load_urdf(source_path("tests/data/urdf/bad/hand_negative_mass.urdf"), to_flange()); });
  EXPECT_NE(message.find("link 'panda_hand' inertial: mass must be finite and >= 0"),
            std::string::npos)
      << message;
}

// Before: a description without inertials loaded silently with 0 kg.
TEST(NoInertials, KinematicsLoadAndTheMissingMassesAreNamed) {
  const Model model = load_urdf(hand_file("panda_hand_no_inertials.urdf"), to_flange());
  EXPECT_EQ(model.nq(), 7);
  EXPECT_FALSE(model.has_masses());
  ASSERT_FALSE(model.notes.empty());
  EXPECT_NE(model.notes.back().find("no link has a mass"), std::string::npos);
  EXPECT_EQ(missing_mass(model).rfind(
                "link 'panda_link1' has no mass: runs need the link masses (<inertial>)", 0),
            0u)
      << missing_mass(model);
  EXPECT_EQ(missing_mass(load_urdf(test::panda_urdf())), "");
}

// Before: "package 'nsq_panda_hand' not found" (the folder is called hand_package).
TEST(PackageUri, FoundByThePackageXmlName) {
  const std::string urdf = hand_file("hand_package/urdf/panda_hand_package.urdf");
  const fs::path expected = hand_file("hand_package/meshes/hand_palm.obj");
  const std::string uri = "package://nsq_panda_hand/meshes/hand_palm.obj";
  for (const char* variable : {"NSQ_PACKAGE_PATH", "ROS_PACKAGE_PATH"}) {
    // The package sits two levels below the entry.
    const ScopedEnv env(variable, "/nonexistent:" + source_path("tests/data"));
    EXPECT_EQ(fs::path(resolve_mesh_uri(uri, urdf, "/")).lexically_normal(), expected) << variable;
    const Model model = load_urdf(urdf, to_flange());
    const Link& hand = model.links[model.link_index("panda_hand")];
    EXPECT_EQ(fs::path(hand.collisions[0].mesh_path).lexically_normal(), expected);
  }
}

TEST(PackageUri, SearchStopsAtTheDepthLimit) {
  const fs::path root = fs::temp_directory_path() / ("nsq_depth_" + std::to_string(::getpid()));
  fs::path deep = root;
  for (int level = 0; level <= kPackageSearchDepth; ++level)
    deep /= "d" + std::to_string(level);
  fs::create_directories(deep);
  std::ofstream(deep / "package.xml") << "<package><name>deep_pkg</name></package>\n";
  const std::string uri = "package://deep_pkg/m.obj";
  {
    const ScopedEnv env("NSQ_PACKAGE_PATH", root.string());  // depth kPackageSearchDepth + 1
    EXPECT_NE(message_of([&] { resolve_mesh_uri(uri, "r.urdf", "/"); }).find("not found"),
              std::string::npos);
  }
  const ScopedEnv env("NSQ_PACKAGE_PATH", (root / "d0").string());
  EXPECT_EQ(resolve_mesh_uri(uri, "r.urdf", "/"), deep / "m.obj");
  fs::remove_all(root);
}

TEST(PackageUri, FoundUnderAnAmentPrefixShare) {
  const fs::path prefix = fs::temp_directory_path() / ("nsq_ament_" + std::to_string(::getpid()));
  fs::create_directories(prefix / "share" / "nsq_panda_hand" / "meshes");
  const ScopedEnv env("AMENT_PREFIX_PATH", "/nonexistent:" + prefix.string());
  EXPECT_EQ(resolve_mesh_uri("package://nsq_panda_hand/meshes/x.obj", "r.urdf", "/"),
            prefix / "share" / "nsq_panda_hand" / "meshes" / "x.obj");
  fs::remove_all(prefix);
}

TEST(PackageUri, FallsBackToTheUrdfsFolderAndParentsThenListsWhereItLooked) {
  const std::string urdf = hand_file("hand_package/urdf/panda_hand_package.urdf");
  const fs::path base = fs::path(urdf).parent_path();
  // Not in any package path: "meshes/hand_palm.obj" is found one folder up, as PyBullet does.
  EXPECT_EQ(resolve_mesh_uri("package://nsq_panda_hand/meshes/hand_palm.obj", urdf, base),
            fs::path(hand_file("hand_package/meshes/hand_palm.obj")).lexically_normal());
  const Model model = load_urdf(urdf, to_flange());
  EXPECT_EQ(model.nq(), 7);
  // Nowhere: the message lists every place.
  const ScopedEnv env("NSQ_PACKAGE_PATH", "/nonexistent_a");
  const std::string message =
      message_of([&] { resolve_mesh_uri("package://nowhere_pkg/meshes/gone.obj", urdf, base); });
  for (const char* part : {"package 'nowhere_pkg' not found", "/nonexistent_a", "AMENT_PREFIX_PATH",
                           "relative to the URDF's folder", "hand_package/urdf"}) {
    EXPECT_NE(message.find(part), std::string::npos) << part << " in " << message;
  }
}

}  // namespace
}  // namespace nsq::core
