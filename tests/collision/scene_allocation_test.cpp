// The scene query allocates nothing in steady state (DESIGN.md §2: no allocation inside the
// control tick), counted by tests/allocation_counter.hpp.

#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "collision/scene.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::collision {
namespace {

TEST(SceneQuery, AllocatesNothingInSteadyState) {
  NSQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  const core::Model model = core::load_urdf(test::panda_urdf());
  std::vector<Shape> shapes;
  for (const std::string name : {"sphere", "box", "cylinder", "rock", "bracket", "torus"})
    shapes.push_back(
        Shape::from_mesh(load_mesh(test::source_path("assets/obstacles/" + name + ".obj"))));
  shapes.push_back(Shape::sphere(0.04));
  shapes.push_back(Shape::box(Eigen::Vector3d(0.1, 0.2, 0.05)));
  shapes.push_back(Shape::cylinder(0.03, 0.2));
  const Scene scene(model, shapes);
  SceneData data(scene);
  core::Data kinematics(model);
  std::vector<Eigen::Isometry3d> link_poses(model.links.size());
  std::vector<Eigen::Isometry3d> obstacle_poses(shapes.size(), Eigen::Isometry3d::Identity());
  QueryOptions options;
  options.cutoff = 0.3;

  std::mt19937 rng{31};
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  long allocations = 0, computed = 0;
  for (int tick = 0; tick < 300; ++tick) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    core::forward_kinematics(model, kinematics, q);
    for (size_t l = 0; l < model.links.size(); ++l)
      link_poses[l] = core::link_pose(model, kinematics, static_cast<int>(l));
    // Each obstacle 25 cm from a link's origin, so that most pairs reach the narrow phase
    // while few penetrate (EPA allocates inside FCL and libccd; those ticks are not counted).
    for (size_t o = 0; o < shapes.size(); ++o) {
      const Eigen::Vector3d offset(u(rng), u(rng), u(rng));
      obstacle_poses[o].translation() =
          link_poses[1 + o % 7].translation() + 0.25 * offset.normalized();
    }
    const long used = test::allocations_during(
        [&] { compute_distances(scene, data, link_poses, obstacle_poses, options); });
    bool penetrating = false;
    for (const LinkObstacleDistance& pair : data.pairs)
      penetrating = penetrating || (pair.computed && pair.distance <= 0);
    if (!penetrating) allocations += used;
    computed += data.pairs_computed;
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(computed, 1000);  // the narrow phase did run
}

// The counter sees allocations: fcl::distance (the reference path) allocates on every call.
TEST(SceneQuery, TheCounterSeesTheFclReferencePathAllocate) {
  NSQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  const Geometry a(Shape::from_mesh(load_mesh(test::source_path("assets/obstacles/rock.obj"))));
  const Geometry b(Shape::box(Eigen::Vector3d::Constant(0.1)));
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation().x() = 0.3;
  DistanceOptions reference;
  reference.use_fcl_distance = true;
  EXPECT_GT(test::allocations_during(
                [&] { signed_distance(a, Eigen::Isometry3d::Identity(), b, X_WB, reference); }),
            0);
  EXPECT_EQ(
      test::allocations_during([&] { signed_distance(a, Eigen::Isometry3d::Identity(), b, X_WB); }),
      0);
}

}  // namespace
}  // namespace nsq::collision
