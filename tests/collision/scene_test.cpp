// The scene query on the Panda and on a URDF with primitive collision elements: every pair,
// the per-link minimum, the broadphase cull and the conventions of the results.

#include "collision/scene.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::collision {
namespace {

using test::CompareMatrices;
using test::source_path;

std::vector<Eigen::Isometry3d> link_poses(const core::Model& model, const Eigen::VectorXd& q) {
  core::Data data(model);
  core::forward_kinematics(model, data, q);
  std::vector<Eigen::Isometry3d> poses;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l)
    poses.push_back(core::link_pose(model, data, l));
  return poses;
}

Shape mesh_shape(const std::string& relative) {
  return Shape::from_mesh(load_mesh(source_path(relative)));
}

Eigen::Isometry3d at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = p;
  return pose;
}

TEST(Scene, PandaLinksAndElements) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const Scene scene(model, {mesh_shape("assets/obstacles/sphere.obj")});
  ASSERT_EQ(scene.link_count(), 8);  // panda_link0 … panda_link7
  EXPECT_EQ(model.links[scene.link(0)].name, "panda_link0");
  EXPECT_EQ(scene.element_count(5), 2);  // link5 (a) and (b)
  EXPECT_EQ(scene.element_count(7), 2);
  EXPECT_EQ(scene.obstacle_count(), 1);
  const SceneData data(scene);
  EXPECT_EQ(data.pairs.size(), 8u);
  EXPECT_EQ(data.nearest.size(), 8u);
}

// Each pair is the minimum over the link's elements of the pairwise signed distance, the nearest
// entry the minimum over obstacles, and the normal points from the obstacle to the link.
TEST(Scene, PairsAreTheMinimumOverElementsAndNearestOverObstacles) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const std::vector<Shape> shapes = {mesh_shape("assets/obstacles/sphere.obj"),
                                     mesh_shape("assets/obstacles/box.obj"),
                                     mesh_shape("assets/obstacles/bracket.obj")};
  const Scene scene(model, shapes);
  std::vector<Geometry> obstacles;
  for (const Shape& shape : shapes)
    obstacles.emplace_back(shape);
  SceneData data(scene);
  std::mt19937 rng{29};
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const std::vector<Eigen::Isometry3d> poses = link_poses(model, q);
    const std::vector<Eigen::Isometry3d> obstacle_poses = {at({u(rng), u(rng), 0.5 + u(rng)}),
                                                           at({u(rng), u(rng), 0.5 + u(rng)}),
                                                           at({u(rng), u(rng), 0.5 + u(rng)})};
    QueryOptions options;
    options.cutoff = std::numeric_limits<double>::infinity();
    compute_distances(scene, data, poses, obstacle_poses, options);
    EXPECT_EQ(data.pairs_computed, 24);
    for (int slot = 0; slot < scene.link_count(); ++slot) {
      const core::Link& link = model.links[scene.link(slot)];
      double nearest = INFINITY;
      for (int o = 0; o < 3; ++o) {
        double expected = INFINITY;
        for (const core::CollisionGeometry& element : link.collisions) {
          MeshLoadOptions load;
          load.scale = element.mesh_scale;
          const Geometry g(Shape::from_mesh(load_mesh(element.mesh_path, load)));
          expected = std::min(expected, signed_distance(g, poses[scene.link(slot)] * element.origin,
                                                        obstacles[o], obstacle_poses[o])
                                            .distance);
        }
        const LinkObstacleDistance& pair = data.pairs[slot * 3 + o];
        EXPECT_EQ(pair.link, scene.link(slot));
        EXPECT_EQ(pair.obstacle, o);
        EXPECT_TRUE(pair.computed);
        EXPECT_NEAR(pair.distance, expected, 1e-9);
        if (std::abs(pair.distance) > 1e-9) {
          EXPECT_TRUE(CompareMatrices(pair.p_link_W - pair.p_obstacle_W,
                                      pair.distance * pair.normal_W, 1e-9));
        }
        nearest = std::min(nearest, expected);
      }
      EXPECT_NEAR(data.nearest[slot].distance, nearest, 1e-9);
    }
  }
}

// QueryOptions::per_element: a pair is what it is without it (its nearest element, which it
// names), and every other element of a link with several is listed on its own, at the distance
// that element alone has to the obstacle.
TEST(Scene, PerElementListsEachOtherElementAtItsOwnDistance) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const std::vector<Shape> shapes = {mesh_shape("assets/obstacles/sphere.obj"),
                                     mesh_shape("assets/obstacles/box.obj")};
  const Scene scene(model, shapes);
  std::vector<Geometry> obstacles;
  for (const Shape& shape : shapes)
    obstacles.emplace_back(shape);
  SceneData plain(scene), per_element(scene);
  std::mt19937 rng{31};
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int listed = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const std::vector<Eigen::Isometry3d> poses = link_poses(model, q);
    const std::vector<Eigen::Isometry3d> obstacle_poses = {at({u(rng), u(rng), 0.5 + u(rng)}),
                                                           at({u(rng), u(rng), 0.5 + u(rng)})};
    QueryOptions options;
    options.cutoff = 0.4;
    compute_distances(scene, plain, poses, obstacle_poses, options);
    EXPECT_TRUE(plain.elements.empty());
    options.per_element = true;
    compute_distances(scene, per_element, poses, obstacle_poses, options);
    ASSERT_EQ(plain.evaluated, per_element.evaluated);
    for (int index : plain.evaluated) {
      const LinkObstacleDistance& a = plain.pairs[index];
      const LinkObstacleDistance& b = per_element.pairs[index];
      EXPECT_EQ(a.computed, b.computed);
      if (a.computed) {
        EXPECT_EQ(a.distance, b.distance);
        EXPECT_EQ(a.element, b.element);
        EXPECT_EQ(a.p_link_W, b.p_link_W);
      }
    }
    for (const LinkObstacleDistance& other : per_element.elements) {
      ++listed;
      const core::Link& link = model.links[other.link];
      ASSERT_GT(link.collisions.size(), 1u);
      ASSERT_GE(other.element, 0);
      ASSERT_LT(other.element, static_cast<int>(link.collisions.size()));
      const core::CollisionGeometry& element = link.collisions[other.element];
      MeshLoadOptions load;
      load.scale = element.mesh_scale;
      const Geometry g(Shape::from_mesh(load_mesh(element.mesh_path, load)));
      const double alone =
          signed_distance(g, poses[other.link] * element.origin, obstacles[other.obstacle],
                          obstacle_poses[other.obstacle])
              .distance;
      EXPECT_NEAR(other.distance, alone, 1e-9);
      EXPECT_LE(other.distance, options.cutoff);
      // The pair is the nearest element, and it is not listed again.
      bool found = false;
      for (int index : per_element.evaluated) {
        const LinkObstacleDistance& pair = per_element.pairs[index];
        if (pair.link != other.link || pair.obstacle != other.obstacle) continue;
        found = true;
        EXPECT_NE(pair.element, other.element);
        EXPECT_LE(pair.distance, other.distance);
      }
      EXPECT_TRUE(found);
    }
  }
  EXPECT_GT(listed, 3);  // links 5 and 7 have two elements each
}

TEST(Scene, FarPairsAreCulled) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const Scene scene(model, {mesh_shape("assets/obstacles/sphere.obj")});
  SceneData data(scene);
  const std::vector<Eigen::Isometry3d> poses = link_poses(model, test::panda_ready());
  QueryOptions options;
  options.cutoff = 0.3;
  compute_distances(scene, data, poses, {at({3.0, 0.0, 0.5})}, options);
  EXPECT_EQ(data.pairs_culled, 8);
  EXPECT_EQ(data.pairs_computed, 0);
  for (const LinkObstacleDistance& pair : data.pairs) {
    EXPECT_FALSE(pair.computed);
    EXPECT_TRUE(std::isinf(pair.distance));
  }
  for (const LinkObstacleDistance& nearest : data.nearest)
    EXPECT_EQ(nearest.obstacle, -1);
  // Near the flange (link 7) only a few links are within the cutoff.
  const Eigen::Vector3d flange = poses[model.link_index("panda_link8")].translation();
  compute_distances(scene, data, poses, {at(flange + Eigen::Vector3d(0.15, 0, 0))}, options);
  EXPECT_GT(data.pairs_culled, 0);
  const int slot7 = 7;
  EXPECT_TRUE(data.pairs[slot7].computed);
  EXPECT_EQ(data.nearest[slot7].obstacle, 0);
  EXPECT_LT(data.nearest[slot7].distance, 0.15);
}

TEST(Scene, PrimitiveElementsAreExact) {
  // One link carrying a sphere (r 0.1 at z = 0.5) and a box, one with a cylinder.
  const std::string urdf = R"(<robot name="r">
  <link name="base"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm">
    <collision><origin xyz="0 0 0.5"/><geometry><sphere radius="0.1"/></geometry></collision>
    <collision><origin xyz="0 0 -0.5"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
</robot>)";
  const core::Model model = core::load_urdf_string(urdf, "inline", ".");
  const Scene scene(model, {Shape::sphere(0.05)});
  ASSERT_EQ(scene.link_count(), 1);
  SceneData data(scene);
  Eigen::VectorXd q(1);
  q << 0.3;
  compute_distances(scene, data, link_poses(model, q), {at({0.4, 0.0, 0.5})});
  EXPECT_NEAR(data.pairs[0].distance, 0.4 - 0.15, 1e-9);
  EXPECT_TRUE(CompareMatrices(data.pairs[0].p_link_W, Eigen::Vector3d(0.1, 0, 0.5), 1e-9));
  EXPECT_TRUE(CompareMatrices(data.pairs[0].normal_W, -Eigen::Vector3d::UnitX(), 1e-9));
  compute_distances(scene, data, link_poses(model, q), {at({0.0, 0.0, -0.75})});
  EXPECT_NEAR(data.pairs[0].distance, 0.2 - 0.05, 1e-9);
}

TEST(Scene, WrongPoseCountsThrow) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const Scene scene(model, {Shape::sphere(0.05)});
  SceneData data(scene);
  const std::vector<Eigen::Isometry3d> poses = link_poses(model, test::panda_ready());
  EXPECT_THROW(compute_distances(scene, data, poses, {}), std::invalid_argument);
  EXPECT_THROW(compute_distances(scene, data, {}, {at({0, 0, 0})}), std::invalid_argument);
}

TEST(Scene, MissingLinkMeshIsAMeshErrorNamingTheFile) {
  core::UrdfOptions options;
  options.require_meshes = false;
  const std::string urdf = R"(<robot name="r"><link name="base">
    <collision><geometry><mesh filename="/no/such/link.stl"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm"/></robot>)";
  const core::Model model = core::load_urdf_string(urdf, "inline", ".", options);
  try {
    Scene scene(model, {});
    FAIL() << "no error";
  } catch (const MeshError& error) {
    EXPECT_NE(std::string(error.what()).find("/no/such/link.stl"), std::string::npos);
  }
}

}  // namespace
}  // namespace nsq::collision
