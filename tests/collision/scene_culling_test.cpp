// The scene query's culling is conservative: on random Panda configurations among obstacles
// near, in between and far, the culled queries (cut off at ρ_0, and with each link's nearest
// obstacle at any distance, as a logged sample asks) agree with the brute-force every-pair
// query (infinite cutoff) on every pair within the cutoff and on every link's nearest
// obstacle, bit for bit where they compute the same pair the same way.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "collision/scene.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::collision {
namespace {

using test::source_path;

constexpr double kRho0 = 0.15;  // m, the cutoff a tick uses

std::vector<Eigen::Isometry3d> link_poses(const core::Model& model, const Eigen::VectorXd& q) {
  core::Data data(model);
  core::forward_kinematics(model, data, q);
  std::vector<Eigen::Isometry3d> poses;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l)
    poses.push_back(core::link_pose(model, data, l));
  return poses;
}

std::vector<Shape> obstacle_shapes() {
  std::vector<Shape> shapes;
  for (const char* name : {"sphere", "box", "rock", "bracket", "cylinder"})
    shapes.push_back(
        Shape::from_mesh(load_mesh(source_path(std::string("assets/obstacles/") + name + ".obj"))));
  shapes.push_back(Shape::sphere(0.04));
  shapes.push_back(Shape::box(Eigen::Vector3d(0.3, 0.05, 0.1)));
  shapes.push_back(Shape::capsule(0.03, 0.2));
  return shapes;
}

// Obstacle poses around the arm: uniformly in a 3.6 m cube about the base (most far, some in
// reach) and a few placed near links (within 0.3 m of a link origin), randomly turned.
std::vector<Eigen::Isometry3d> obstacle_poses(std::mt19937& rng, int count,
                                              const std::vector<Eigen::Isometry3d>& links) {
  std::uniform_real_distribution<double> box(-1.8, 1.8), near(-0.3, 0.3), angle(-M_PI, M_PI);
  std::uniform_int_distribution<int> link(1, static_cast<int>(links.size()) - 1);
  std::vector<Eigen::Isometry3d> poses;
  for (int o = 0; o < count; ++o) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = (Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    if (o % 3 == 0) {
      pose.translation() =
          links[link(rng)].translation() + Eigen::Vector3d(near(rng), near(rng), near(rng));
    } else {
      pose.translation() = Eigen::Vector3d(box(rng), box(rng), 0.5 * box(rng) + 0.9);
    }
    poses.push_back(pose);
  }
  return poses;
}

::testing::AssertionResult SamePair(const LinkObstacleDistance& a, const LinkObstacleDistance& b) {
  if (a.link == b.link && a.obstacle == b.obstacle && a.computed == b.computed &&
      a.distance == b.distance && a.p_link_W == b.p_link_W && a.p_obstacle_W == b.p_obstacle_W &&
      a.normal_W == b.normal_W && a.degenerate == b.degenerate)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "link " << a.link << "/" << b.link << " obstacle " << a.obstacle << "/" << b.obstacle
         << " computed " << a.computed << "/" << b.computed << " distance " << a.distance << "/"
         << b.distance;
}

// What the brute force and the culled queries are compared on, and how often culling was
// exercised (so that the test cannot pass by computing everything).
struct Exercised {
  long pairs_skipped = 0;        // nearest_per_link: pairs left unevaluated
  long nearest_beyond_rho0 = 0;  // links whose nearest obstacle is beyond the cutoff
  long pairs_within_rho0 = 0;
};

void expect_agrees(const Scene& scene, const SceneData& brute, const SceneData& nearest,
                   const SceneData& cut, Exercised& exercised) {
  const int obstacles = scene.obstacle_count();
  for (int slot = 0; slot < scene.link_count(); ++slot) {
    // Every link's nearest obstacle, as the time series' clearance columns print it.
    EXPECT_TRUE(SamePair(nearest.nearest[slot], brute.nearest[slot])) << "slot " << slot;
    if (brute.nearest[slot].distance >= kRho0) ++exercised.nearest_beyond_rho0;
    for (int o = 0; o < obstacles; ++o) {
      const int index = slot * obstacles + o;
      const LinkObstacleDistance& b = brute.pairs[index];
      ASSERT_TRUE(b.computed);
      if (nearest.pairs[index].computed) {
        EXPECT_TRUE(SamePair(nearest.pairs[index], b)) << "pair " << index;
      } else {
        ++exercised.pairs_skipped;
        EXPECT_EQ(nearest.pairs[index].distance, std::numeric_limits<double>::infinity());
      }
      if (!(b.distance < kRho0)) continue;
      ++exercised.pairs_within_rho0;
      // A pair within the cutoff is never culled; the sample query computes it as the brute
      // force does, the tick's query with the cutoff as its GJK limit.
      EXPECT_TRUE(SamePair(nearest.pairs[index], b)) << "pair " << index;
      ASSERT_TRUE(cut.pairs[index].computed) << "pair " << index << " at " << b.distance;
      EXPECT_NEAR(cut.pairs[index].distance, b.distance, 1e-9);
      EXPECT_TRUE(test::CompareMatrices(cut.pairs[index].p_link_W, b.p_link_W, 1e-6));
    }
  }
}

// `evaluated` lists exactly the pairs a query touched, in increasing order, and the counters
// add up; every other pair reads as not computed (also after a query with other poses).
void expect_bookkeeping(const Scene& scene, const SceneData& data) {
  const int total = scene.link_count() * scene.obstacle_count();
  EXPECT_EQ(data.pairs_computed + data.pairs_culled, total);
  EXPECT_EQ(static_cast<int>(data.evaluated.size()), data.pairs_computed);
  EXPECT_TRUE(std::is_sorted(data.evaluated.begin(), data.evaluated.end()));
  EXPECT_TRUE(std::adjacent_find(data.evaluated.begin(), data.evaluated.end()) ==
              data.evaluated.end());
  std::vector<bool> listed(total, false);
  for (int index : data.evaluated)
    listed[index] = true;
  for (int index = 0; index < total; ++index) {
    if (listed[index]) continue;
    EXPECT_FALSE(data.pairs[index].computed) << "pair " << index;
    EXPECT_EQ(data.pairs[index].distance, std::numeric_limits<double>::infinity());
  }
}

TEST(SceneCulling, CulledQueriesAgreeWithEveryPair) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const std::vector<Shape> shapes = obstacle_shapes();
  std::vector<Shape> scene_shapes;
  for (int o = 0; o < 24; ++o)
    scene_shapes.push_back(shapes[o % shapes.size()]);
  const Scene scene(model, scene_shapes);
  // One SceneData per query kind, reused across configurations as a run reuses them.
  SceneData brute(scene), nearest(scene), cut(scene);
  QueryOptions every_pair, sample, tick;
  every_pair.cutoff = std::numeric_limits<double>::infinity();
  sample.cutoff = tick.cutoff = kRho0;
  sample.nearest_per_link = true;
  std::mt19937 rng{42};
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  Exercised exercised;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::VectorXd q = test::random_configuration(rng, lower, upper);
    const std::vector<Eigen::Isometry3d> links = link_poses(model, q);
    const std::vector<Eigen::Isometry3d> poses = obstacle_poses(rng, scene.obstacle_count(), links);
    compute_distances(scene, brute, links, poses, every_pair);
    compute_distances(scene, nearest, links, poses, sample);
    compute_distances(scene, cut, links, poses, tick);
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_agrees(scene, brute, nearest, cut, exercised);
    expect_bookkeeping(scene, nearest);
    expect_bookkeeping(scene, cut);
    EXPECT_EQ(brute.pairs_culled, 0);
  }
  // The comparison covered culled pairs, nearest obstacles found beyond the cutoff and pairs
  // within it.
  EXPECT_GT(exercised.pairs_skipped, 40 * 8 * 12);
  EXPECT_GT(exercised.nearest_beyond_rho0, 40);
  EXPECT_GT(exercised.pairs_within_rho0, 40);
}

// A far obstacle costs the sample query no narrow phase once every link has a nearer one.
TEST(SceneCulling, FarObstaclesAreNotEvaluated) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const Eigen::VectorXd q = test::panda_ready();
  const std::vector<Eigen::Isometry3d> links = link_poses(model, q);
  std::vector<Shape> shapes = {Shape::sphere(0.05)};
  std::vector<Eigen::Isometry3d> poses = {Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0.5))};
  for (int i = 0; i < 16; ++i) {
    shapes.push_back(Shape::sphere(0.05));
    const double a = 0.4 * i;
    poses.emplace_back(Eigen::Translation3d(2.0 * std::cos(a), 2.0 * std::sin(a), 0.3));
  }
  const Scene scene(model, shapes);
  SceneData data(scene);
  QueryOptions sample;
  sample.cutoff = kRho0;
  sample.nearest_per_link = true;
  compute_distances(scene, data, links, poses, sample);
  EXPECT_EQ(data.pairs_computed, scene.link_count());  // the near sphere, for every link
  for (int slot = 0; slot < scene.link_count(); ++slot)
    EXPECT_EQ(data.nearest[slot].obstacle, 0);
  QueryOptions tick;
  tick.cutoff = kRho0;
  compute_distances(scene, data, links, poses, tick);
  EXPECT_GT(data.pairs_computed, 0);  // the links whose boxes come within ρ_0 of the sphere
  for (int index : data.evaluated)
    EXPECT_EQ(index % scene.obstacle_count(), 0) << "pair " << index;
}

}  // namespace
}  // namespace nsq::collision
