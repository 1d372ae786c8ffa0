// Bullet's capsule shape for the links (WorldOptions::capsule_links, issue 18) against the
// 290-vertex hull it replaces: the same contacts, deeper by at most the tessellation's sag, and
// the capsule's depth the analytic one.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "app/sim/world.hpp"
#include "collision/mesh.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

struct Touch {
  int link = -1;
  double depth = -1.0;  // the deepest contact's, m
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

// One step at q (gravity held) with the obstacle at `pose`; the deepest contact (of `link`
// alone when it is given).
Touch deepest_contact(const core::Model& model, bool capsules, const Eigen::VectorXd& q,
                      const collision::TriangleMesh& obstacle, const Eigen::Isometry3d& pose,
                      int link = -1) {
  WorldOptions options;
  options.capsule_links = capsules;
  World world(model, options);
  world.add_obstacle(obstacle, pose, true);
  world.set_state(q, Eigen::VectorXd::Zero(model.nq()));
  core::Data data(model);
  core::forward_kinematics(model, data, q);
  world.step(core::compute_gravity(model, data));
  Touch touch;
  for (const Contact& contact : world.contacts()) {
    if (link >= 0 && contact.link != link) continue;
    if (contact.depth > touch.depth) touch = {contact.link, contact.depth, contact.normal};
  }
  return touch;
}

TEST(WorldCapsuleLinks, ContactsAreTheHullsDeeperByAtMostTheSag) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const Eigen::VectorXd q = test::panda_ready();
  core::Data data(model);
  core::forward_kinematics(model, data, q);
  const int link4 = model.link_index("panda_link4");
  const Eigen::Isometry3d w_T_link4 = core::link_pose(model, data, link4);
  // The 5 cm sphere beside link 4's capsule (radius 6 cm, axis z) at azimuths on and between
  // the mesh's 15° segments, its centre 5 mm closer than touching (it may touch link 3's
  // capsule as well, which overlaps link 4's).
  const collision::TriangleMesh sphere =
      collision::load_mesh(test::source_path("assets/obstacles/sphere.obj"));
  const double depth = 0.005, reach = 0.06 + 0.05 - depth;
  for (double degrees = 0.0; degrees < 90.0; degrees += 7.5) {
    SCOPED_TRACE("azimuth " + std::to_string(degrees));
    const double a = degrees * M_PI / 180.0;
    const Eigen::Isometry3d pose =
        w_T_link4 * Eigen::Translation3d(reach * std::cos(a), reach * std::sin(a), 0.02);
    const Touch capsule = deepest_contact(model, true, q, sphere, pose, link4);
    const Touch hull = deepest_contact(model, false, q, sphere, pose, link4);
    ASSERT_EQ(capsule.link, link4);
    ASSERT_EQ(hull.link, link4);
    // The capsule is exact; the obstacle is a subdivided icosahedron (its sag: 0.3 mm).
    EXPECT_NEAR(capsule.depth, depth, 3e-4);
    // The hull lies inside the capsule, at most the 1.2 mm sag (generate_assets.py) inside.
    EXPECT_GE(capsule.depth, hull.depth - 1e-9);
    EXPECT_LE(capsule.depth - hull.depth, 1.2e-3);
    EXPECT_GT(capsule.normal.dot(hull.normal), std::cos(8.0 * M_PI / 180.0));
  }
}

TEST(WorldCapsuleLinks, FarObstaclesTouchNeither) {
  // Far from every link both worlds see nothing.
  const core::Model model = core::load_urdf(test::panda_urdf());
  const collision::TriangleMesh box =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  const Eigen::Isometry3d far(Eigen::Translation3d(2, 2, 2));
  EXPECT_EQ(deepest_contact(model, true, test::panda_ready(), box, far).link, -1);
  EXPECT_EQ(deepest_contact(model, false, test::panda_ready(), box, far).link, -1);
}

}  // namespace
}  // namespace nsq::app
