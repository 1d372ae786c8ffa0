// The MuJoCo peer (mujoco_peer.hpp) does the work of our tick: its MJCF is the same robot as
// core::Model (inertia, bias forces, flange pose and Jacobian), its margin contacts are the
// scene query's pairs within ρ_0, and its torque is the controller's for the same pairs.

#include "mujoco_peer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "app/sim/closed_loop.hpp"
#include "bench_setting.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "test_support.hpp"

namespace nsq::bench {
namespace {

using test::CompareMatrices;

// The peer's state set to (q, v), mj_forward run.
void set_state(MuJoCoPeer& peer, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  mjData& d = peer.data();
  for (int i = 0; i < q.size(); ++i) {
    d.qpos[i] = q[i];
    d.qvel[i] = v[i];
  }
  mj_forward(&peer.model(), &d);
}

TEST(MuJoCoPeer, ModelIsCoresRobot) {
  const app::Scenario& scenario = three_obstacles();
  const core::Model& model = scenario.model;
  MuJoCoPeer peer(scenario);
  const mjModel& m = peer.model();
  ASSERT_EQ(m.nv, model.nq());
  const int n = model.nq(), ee = model.link_index(scenario.robot.ee);
  const int site = mj_name2id(&m, mjOBJ_SITE, "ee");
  core::Data data(model);
  std::mt19937 rng{42};
  std::normal_distribution<double> speed(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
      v[i] = speed(rng);
    set_state(peer, q, v);
    core::forward_kinematics(model, data, q);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> mass(n, n);
    mj_fullM(&m, mass.data(), peer.data().qM);
    EXPECT_TRUE(CompareMatrices(mass, core::compute_mass_matrix(model, data), 1e-7));
    const Eigen::Map<const Eigen::VectorXd> bias(peer.data().qfrc_bias, n);
    EXPECT_TRUE(CompareMatrices(
        bias, core::compute_nonlinear_effects(model, data, v, scenario.simulation.gravity), 1e-7));
    const Eigen::Isometry3d pose = core::link_pose(model, data, ee);
    EXPECT_TRUE(CompareMatrices(Eigen::Map<const Eigen::Vector3d>(peer.data().site_xpos + 3 * site),
                                pose.translation(), 1e-12));
    Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> jac(6, n);
    mj_jacSite(&m, &peer.data(), jac.data(), jac.data() + 3 * n, site);
    Eigen::MatrixXd j_p(6, n);
    core::link_jacobian(model, data, ee, j_p);
    EXPECT_TRUE(CompareMatrices(jac, j_p, 1e-12));
  }
}

TEST(MuJoCoPeer, MarginContactsAreTheScenePairsWithinRho0) {
  const app::Scenario& scenario = three_obstacles();
  MuJoCoPeer peer(scenario);
  set_state(peer, scenario.robot.q0, scenario.robot.v0);
  peer.collect_proximities();
  app::ClosedLoop loop(scenario, core::AvoidanceMode::kProjected);
  loop.tick();
  const std::vector<core::LinkProximity>& ours = loop.proximities();
  ASSERT_EQ(ours.size(), 3u);  // the setting's three pairs (three_obstacles.yaml)
  ASSERT_EQ(peer.proximities().size(), ours.size());
  for (const core::LinkProximity& p : ours) {
    SCOPED_TRACE("link " + std::to_string(p.link) + " obstacle " + std::to_string(p.obstacle));
    const auto same = [&](const core::LinkProximity& x) {
      return x.link == p.link && x.obstacle == p.obstacle;
    };
    const auto it = std::find_if(peer.proximities().begin(), peer.proximities().end(), same);
    ASSERT_NE(it, peer.proximities().end());
    // MuJoCo 2.2.2 finds a margin contact by MPR on the shapes inflated by the margin, which
    // gives the distance along its portal's direction rather than the nearest one: measured
    // 0.4–8.5 mm from ours here (the hull–capsule difference is 1.2 mm at most), the normal
    // within 2.6°.
    EXPECT_NEAR(it->distance, p.distance, 1e-2);
    EXPECT_TRUE(CompareMatrices(it->p_link, p.p_link, 1.5e-2));
    EXPECT_GT(it->normal.dot(p.normal), 0.999);
  }
}

TEST(MuJoCoPeer, TorqueIsTheControllersForTheSamePairs) {
  const app::Scenario& scenario = three_obstacles();
  MuJoCoPeer peer(scenario);
  peer.tick();  // the first tick at q0, at rest (J̇_P q̇ = 0)
  core::ControllerOptions options = scenario.controller;
  options.mode = core::AvoidanceMode::kProjected;
  const int ee = scenario.model.link_index(scenario.robot.ee);
  core::ControllerData data(scenario.model);
  core::hold_current_pose(scenario.model, ee, data, scenario.robot.q0);
  core::compute_control(scenario.model, ee, options, data, scenario.robot.q0, scenario.robot.v0,
                        peer.proximities(), /*dt=*/0.0);  // no torque-rate limit
  ASSERT_EQ(data.active.size(), 3u);
  EXPECT_DOUBLE_EQ(data.limit_scale, 1.0);  // the peer has no joint-limit scale: none acts here
  EXPECT_TRUE(CompareMatrices(peer.tau(), data.tau, 1e-6));
}

}  // namespace
}  // namespace nsq::bench
