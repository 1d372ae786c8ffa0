// Obstacles far from the arm change nothing but the cost: the closed loop's culled scene query
// gives every link's clearance (the time series' clearance columns) and the controller's pairs
// exactly as the brute-force every-pair query does, and a static obstacle, which Bullet keeps
// as a sleeping static body, meets the arm exactly as a kinematic one standing still.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/sim/closed_loop.hpp"
#include "app/sim/world.hpp"
#include "collision/mesh.hpp"
#include "collision/scene.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

// Fig. 5 (a sphere approaching link 4) with static obstacles added: boxes and rocks 0.3–0.7 m
// from the shoulder, within the arm's reach but beyond ρ_0 (the links' nearest obstacles are
// found among them), and spheres 1.2–1.8 m from the base.
Scenario fig5_with_obstacles() {
  Scenario scenario = load_scenario(test::source_path("scenarios/paper/fig5_approach_link4.yaml"));
  const ObstacleSpec sphere = scenario.obstacles[0];
  ObstacleSpec box = sphere, rock = sphere;
  box.mesh = collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  rock.mesh = collision::load_mesh(test::source_path("assets/obstacles/rock.obj"));
  for (int i = 0; i < 24; ++i) {
    const bool far = i % 2 == 0;
    ObstacleSpec obstacle = far ? sphere : (i % 4 == 1 ? box : rock);
    obstacle.name = "extra_" + std::to_string(i);
    obstacle.motion = ObstacleMotion{};  // static
    const double r = far ? 1.2 + 0.05 * (i % 13) : 0.3 + 0.035 * (i % 12), a = 2.39996 * i;
    obstacle.pose = Eigen::Isometry3d(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ()));
    obstacle.pose.translation() =
        Eigen::Vector3d(r * std::cos(a), r * std::sin(a), far ? 0.1 * (i % 9) : 0.333 + 0.4);
    scenario.obstacles.push_back(obstacle);
  }
  return scenario;
}

TEST(FarObstacles, ClearanceColumnsAndPairsEqualTheEveryPairQuery) {
  const Scenario scenario = fig5_with_obstacles();
  ClosedLoop loop(scenario, AvoidanceMode::kProjected);
  const collision::Scene& scene = loop.scene();
  collision::SceneData brute(scene);
  collision::QueryOptions every_pair;
  every_pair.cutoff = std::numeric_limits<double>::infinity();
  const double rho0 = scenario.controller.field.rho0;
  std::vector<bool> acts(scenario.model.links.size(), false);
  for (int link : scenario.avoidance.links)
    acts[link] = true;
  long samples = 0, active_ticks = 0, nearest_beyond_rho0 = 0, skipped = 0;
  const long ticks = std::lround(5.5 / scenario.simulation.dt);  // through the approach
  for (long k = 0; k < ticks; ++k) {
    const bool sample = k % 10 == 0;
    loop.tick(sample);
    collision::compute_distances(scene, brute, loop.link_poses(), loop.obstacle_poses(),
                                 every_pair);
    SCOPED_TRACE("tick " + std::to_string(k));
    // The controller's pairs: the brute force's pairs within ρ_0 on links the field acts on,
    // in the same order (bit for bit on samples, whose query computes pairs as it does).
    std::vector<const collision::LinkObstacleDistance*> within;
    for (const collision::LinkObstacleDistance& pair : brute.pairs) {
      if (acts[pair.link] && pair.distance < rho0) within.push_back(&pair);
    }
    ASSERT_EQ(loop.proximities().size(), within.size());
    for (size_t i = 0; i < within.size(); ++i) {
      const core::LinkProximity& p = loop.proximities()[i];
      EXPECT_EQ(p.link, within[i]->link);
      EXPECT_EQ(p.obstacle, within[i]->obstacle);
      if (sample) {
        EXPECT_EQ(p.distance, within[i]->distance);
        EXPECT_EQ(p.p_link, within[i]->p_link_W);
        EXPECT_EQ(p.normal, within[i]->normal_W);
      } else {
        EXPECT_NEAR(p.distance, within[i]->distance, 1e-9);
      }
    }
    active_ticks += within.empty() ? 0 : 1;
    if (!sample) continue;
    // A logged sample: each link's clearance column and the overall clearance.
    ++samples;
    double clearance = std::numeric_limits<double>::infinity();
    for (int slot = 0; slot < scene.link_count(); ++slot) {
      EXPECT_EQ(loop.scene_data().nearest[slot].distance, brute.nearest[slot].distance);
      EXPECT_EQ(loop.scene_data().nearest[slot].obstacle, brute.nearest[slot].obstacle);
      clearance = std::min(clearance, brute.nearest[slot].distance);
      nearest_beyond_rho0 += brute.nearest[slot].distance >= rho0 ? 1 : 0;
    }
    EXPECT_EQ(loop.clearance(), clearance);
    skipped += loop.scene_data().pairs_culled;
  }
  EXPECT_GT(active_ticks, 1000);  // the sphere came within ρ_0
  EXPECT_GT(nearest_beyond_rho0, samples);
  EXPECT_GT(skipped, samples * scene.link_count() * 12);  // the far ones were culled
}

// Link 4 pressed against a turned box that stands still: Bullet's static body (add_obstacle
// with moves false) and a kinematic body give the same contacts and the same motion.
TEST(FarObstacles, StaticObstacleMeetsTheArmAsAKinematicOne) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const collision::TriangleMesh box =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  const Eigen::VectorXd q_ready = test::panda_ready();
  core::Data data(model);
  core::forward_kinematics(model, data, q_ready);
  const Eigen::Isometry3d pose = core::link_pose(model, data, model.link_index("panda_link4")) *
                                 Eigen::Translation3d(0, 0, 0.15) *
                                 Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized());
  Eigen::VectorXd q[2], v[2];
  long contacts[2] = {0, 0};
  for (int moves = 0; moves < 2; ++moves) {
    World world(model);
    world.add_obstacle(box, pose, true, moves == 1);
    world.add_obstacle(box, Eigen::Isometry3d(Eigen::Translation3d(1.5, 0.2, 0.3)), true,
                       moves == 1);
    world.set_state(q_ready, Eigen::VectorXd::Zero(7));
    q[moves].resize(7);
    v[moves].resize(7);
    for (int k = 0; k < 1500; ++k) {
      world.read_state(q[moves], v[moves]);
      core::forward_kinematics(model, data, q[moves]);
      Eigen::VectorXd tau = core::compute_gravity(model, data);
      tau += core::compute_mass_matrix(model, data)
                 .diagonal()
                 .cwiseProduct(400.0 * (q_ready - q[moves]) - 40.0 * v[moves]);
      world.step(tau);
      contacts[moves] += static_cast<long>(world.contacts().size());
    }
    world.read_state(q[moves], v[moves]);
  }
  EXPECT_GT(contacts[0], 1000);  // the box pressed on link 4 throughout
  EXPECT_EQ(contacts[0], contacts[1]);
  EXPECT_EQ(q[0], q[1]) << q[0].transpose() << "\n" << q[1].transpose();
  EXPECT_EQ(v[0], v[1]);
}

// A static obstacle placed elsewhere (as restart() does) is met where it now is.
TEST(FarObstacles, MovedStaticObstacleIsMetAtItsNewPose) {
  const core::Model model = core::load_urdf(test::panda_urdf());
  const collision::TriangleMesh box =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  const Eigen::VectorXd q_ready = test::panda_ready();
  core::Data data(model);
  core::forward_kinematics(model, data, q_ready);
  const Eigen::Isometry3d touching = core::link_pose(model, data, model.link_index("panda_link4")) *
                                     Eigen::Translation3d(0, 0, 0.15);
  World world(model);
  const int obstacle =
      world.add_obstacle(box, Eigen::Isometry3d(Eigen::Translation3d(1.5, 0, 0.3)), true, false);
  world.set_state(q_ready, Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd tau = core::compute_gravity(model, data);
  world.step(tau);
  EXPECT_TRUE(world.contacts().empty());
  world.set_state(q_ready, Eigen::VectorXd::Zero(7));
  world.set_obstacle_pose(obstacle, touching);
  world.step(tau);
  world.step(tau);
  EXPECT_FALSE(world.contacts().empty());
}

}  // namespace
}  // namespace nsq::app
