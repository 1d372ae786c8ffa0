// The avoidance controller: the repulsive field's closed form, the torque law's parts, and the
// properties the comparison rests on (null-space terms leave the end effector alone, projected
// keeps the field's magnitude, limits clamp).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "core/avoidance_controller.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

TEST(RepulsiveField, IsKhatibsClosedForm) {
  RepulsiveFieldOptions field;
  field.gain = 0.002;
  field.rho0 = 0.15;
  field.rho_min = 0.005;
  EXPECT_NEAR(repulsive_magnitude(0.05, field), 0.002 * (20.0 - 1 / 0.15) / 0.0025, 1e-12);
  EXPECT_EQ(repulsive_magnitude(0.15, field), 0.0);
  EXPECT_EQ(repulsive_magnitude(0.3, field), 0.0);
  // Floored at ρ_min, also when penetrating: bounded.
  const double max = 0.002 * (200.0 - 1 / 0.15) / (0.005 * 0.005);
  EXPECT_NEAR(repulsive_magnitude(0.001, field), max, 1e-9);
  EXPECT_NEAR(repulsive_magnitude(-0.02, field), max, 1e-9);
  EXPECT_TRUE(CompareMatrices(repulsive_force(0.05, Eigen::Vector3d::UnitY(), field),
                              Eigen::Vector3d(0, repulsive_magnitude(0.05, field), 0), 0));
}

TEST(RepulsiveField, DecreasesMonotonicallyToZeroAtRho0) {
  RepulsiveFieldOptions field;
  double previous = repulsive_magnitude(field.rho_min, field);
  for (double rho = field.rho_min + 1e-3; rho < field.rho0; rho += 1e-3) {
    const double f = repulsive_magnitude(rho, field);
    EXPECT_LT(f, previous);
    previous = f;
  }
  EXPECT_LT(repulsive_magnitude(field.rho0 - 1e-9, field), 1e-4);  // continuous at ρ_0
}

class Controller : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  int ee = model.link_index("panda_link8");
  int link4 = model.link_index("panda_link4");
  ControllerData data{model};
  ControllerOptions options;
  Eigen::VectorXd q = test::panda_ready();
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);

  void SetUp() override {
    options.torque_limits = model.effort_limits();
    q[0] = 0.9;  // link 4's controllable direction then makes an angle with y
    hold_current_pose(model, ee, data, q);
  }
  // An obstacle 5 cm from link 4's origin along `normal` (pointing from obstacle to link).
  std::vector<LinkProximity> near_link4(const Eigen::Vector3d& normal) {
    Data d(model);
    forward_kinematics(model, d, q);
    LinkProximity p;
    p.link = link4;
    p.obstacle = 0;
    p.distance = 0.05;
    p.p_link = link_pose(model, d, link4).translation();
    p.p_obstacle = p.p_link - 0.05 * normal;
    p.normal = normal;
    return {p};
  }
  // End-effector acceleration the torque τ causes at rest: J_P A⁻¹ (τ − g).
  Eigen::VectorXd ee_acceleration(const Eigen::VectorXd& tau) {
    Data d(model);
    forward_kinematics(model, d, q);
    Eigen::MatrixXd j(6, 7);
    link_jacobian(model, d, ee, j);
    return j * compute_mass_matrix(model, d).llt().solve(tau - compute_gravity(model, d));
  }
};

TEST_F(Controller, AtRestOnTargetCommandsGravityOnly) {
  compute_control(model, ee, options, data, q, zero, {});
  Data d(model);
  forward_kinematics(model, d, q);
  EXPECT_TRUE(CompareMatrices(data.tau, compute_gravity(model, d), 1e-9));
  EXPECT_FALSE(data.saturated);
  EXPECT_TRUE(data.active.empty());
}

TEST_F(Controller, PrimaryTaskPullsTheEndEffectorBack) {
  data.target.translation() += Eigen::Vector3d(0.01, 0, 0);
  compute_control(model, ee, options, data, q, zero, {});
  // Operational-space control: the commanded acceleration is exactly K_p e.
  const Eigen::VectorXd acceleration = ee_acceleration(data.tau);
  EXPECT_TRUE(CompareMatrices(acceleration.head<3>(), Eigen::Vector3d(4.0, 0, 0), 1e-9));
  EXPECT_TRUE(CompareMatrices(acceleration.tail<3>(), Eigen::Vector3d::Zero(), 1e-9));
}

TEST_F(Controller, NullSpaceAvoidanceLeavesTheEndEffectorAlone) {
  const auto proximity = near_link4(Eigen::Vector3d::UnitY());
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    options.mode = mode;
    compute_control(model, ee, options, data, q, zero, proximity);
    ASSERT_EQ(data.active.size(), 1u);
    EXPECT_GT(data.tau_avoidance.norm(), 0.1) << mode_name(mode);
    // Dynamically consistent: no end-effector acceleration from the avoidance torque.
    EXPECT_TRUE(CompareMatrices(ee_acceleration(data.tau), Eigen::VectorXd::Zero(6), 1e-9))
        << mode_name(mode);
  }
  // Classic Khatib disturbs it.
  options.mode = AvoidanceMode::kFull;
  compute_control(model, ee, options, data, q, zero, proximity);
  EXPECT_GT(ee_acceleration(data.tau).norm(), 1.0);
}

TEST_F(Controller, ProjectedKeepsTheMagnitudeAndFollowsTheDirection) {
  const auto proximity = near_link4(Eigen::Vector3d::UnitY());
  options.mode = AvoidanceMode::kProjected;
  compute_control(model, ee, options, data, q, zero, proximity);
  const LinkAvoidance& a = data.active.front();
  EXPECT_NEAR(a.applied_force.norm(), a.raw_force.norm(), 1e-9);
  EXPECT_NEAR(std::abs(a.applied_force.normalized().dot(a.direction)), 1.0, 1e-9);
  EXPECT_GT(a.applied_force.dot(a.raw_force), 0.0);  // on the side that agrees with F_obs
  EXPECT_NEAR(std::cos(a.angle), std::abs(a.direction.dot(Eigen::Vector3d::UnitY())), 1e-9);
  // It moves link 4 along V faster than the unprojected force: |V·F| ≤ |F|.
  const Eigen::VectorXd projected = data.tau_avoidance;
  options.mode = AvoidanceMode::kUnprojected;
  compute_control(model, ee, options, data, q, zero, proximity);
  EXPECT_LT(data.tau_avoidance.norm(), projected.norm());
  EXPECT_NEAR(data.tau_avoidance.norm() / projected.norm(), std::cos(a.angle), 1e-9);
}

TEST_F(Controller, NoneAppliesNoForceButReportsQuality) {
  options.mode = AvoidanceMode::kNone;
  compute_control(model, ee, options, data, q, zero, near_link4(Eigen::Vector3d::UnitY()));
  ASSERT_EQ(data.active.size(), 1u);
  EXPECT_EQ(data.active[0].applied_force.norm(), 0.0);
  EXPECT_GT(data.active[0].raw_force.norm(), 1.0);
  EXPECT_GT(data.active[0].quality, 0.0);
  EXPECT_EQ(data.tau_avoidance.norm(), 0.0);
}

TEST_F(Controller, PairsBeyondRho0AreIgnored) {
  auto proximity = near_link4(Eigen::Vector3d::UnitY());
  proximity[0].distance = options.field.rho0 + 0.01;
  compute_control(model, ee, options, data, q, zero, proximity);
  EXPECT_TRUE(data.active.empty());
}

TEST_F(Controller, TorquesAreClampedAndSaturationReported) {
  options.torque_limits = Eigen::VectorXd::Constant(7, 1.0);
  compute_control(model, ee, options, data, q, zero, {});
  EXPECT_TRUE(data.saturated);
  EXPECT_LE(data.tau.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_DOUBLE_EQ(data.tau.cwiseAbs().maxCoeff(), 1.0);
}

TEST_F(Controller, NullDampingOpposesSelfMotion) {
  Data d(model);
  forward_kinematics(model, d, q);
  Eigen::MatrixXd j(6, 7);
  link_jacobian(model, d, ee, j);
  // A pure self-motion velocity: the null space of J_P.
  const Eigen::VectorXd self_motion =
      Eigen::JacobiSVD<Eigen::MatrixXd>(j, Eigen::ComputeFullV).matrixV().col(6);
  compute_control(model, ee, options, data, q, 0.5 * self_motion, {});
  compute_coriolis(model, d, 0.5 * self_motion);
  const Eigen::VectorXd passive = data.tau - compute_gravity(model, d) - d.coriolis;
  EXPECT_LT(passive.dot(self_motion), 0.0);  // power drawn from the self-motion
}

// The tracking task of Fig. 4: a point 5 cm off link 4's origin, a 2 cm step along z, at the
// pose of scenarios/paper/fig4_*.yaml, where the point's controllable direction is 57° from z
// (at the fixture's pose it is horizontal, and eq. 14 would give no force along z).
class Tracking : public Controller {
 protected:
  void SetUp() override {
    Controller::SetUp();
    q << 1.364, -1.249, -0.646, -2.282, -0.661, 1.194, 1.636;
    hold_current_pose(model, ee, data, q);
    options.tracking.link = link4;
    options.tracking.point = Eigen::Vector3d(0, 0.05, 0);
    options.tracking.axis = Eigen::Vector3d::UnitZ();
    options.tracking.amplitude = 0.02;
    options.tracking.start_time = 0.5;
    options.tracking.kp = 2000;
    options.tracking.kv = 110;
    hold_tracking_origin(model, options.tracking, data, q);
    data.tracking.target_offset = options.tracking.target_offset(1.0);
  }
};

TEST_F(Tracking, TargetProfilesStartAtTheirStartTime) {
  EXPECT_EQ(options.tracking.target_offset(0.49), 0.0);
  EXPECT_EQ(options.tracking.target_offset(0.5), 0.02);
  options.tracking.profile = TargetProfile::kSine;
  options.tracking.period = 2.0;
  EXPECT_EQ(options.tracking.target_offset(0.2), 0.0);
  EXPECT_NEAR(options.tracking.target_offset(1.0), 0.02, 1e-15);   // a quarter period in
  EXPECT_NEAR(options.tracking.target_offset(2.0), -0.02, 1e-15);  // three quarters
  EXPECT_NEAR(options.tracking.target_offset(2.5), 0.0, 1e-15);
}

TEST_F(Tracking, UnprojectedPullsAlongTheAxisThroughTheNullSpace) {
  options.mode = AvoidanceMode::kUnprojected;
  compute_control(model, ee, options, data, q, zero, {});
  const TrackingState& t = data.tracking;
  EXPECT_NEAR(t.offset, 0.0, 1e-12);  // the origin is the point at q
  EXPECT_NEAR(t.error, 0.02, 1e-12);
  EXPECT_TRUE(CompareMatrices(t.applied_force, Eigen::Vector3d(0, 0, 40.0), 1e-9));
  // τ_avoid = N̄ᵀ J_Sᵀ F, and the end effector does not feel it.
  Data d(model);
  forward_kinematics(model, d, q);
  Eigen::MatrixXd j_s(3, 7);
  point_jacobian(model, d, link4, options.tracking.point, j_s);
  const Eigen::VectorXd expected = data.projector.transpose * (j_s.transpose() * t.applied_force);
  EXPECT_TRUE(CompareMatrices(data.tau_avoidance, expected, 1e-9));
  EXPECT_TRUE(CompareMatrices(ee_acceleration(data.tau), Eigen::VectorXd::Zero(6), 1e-9));
}

TEST_F(Tracking, ProjectedKeepsTheMagnitudeAlongTheControllableDirection) {
  options.mode = AvoidanceMode::kProjected;
  compute_control(model, ee, options, data, q, zero, {});
  const TrackingState& t = data.tracking;
  // At rest no damping: |F| = K_p |e| = 40 N, along ±V on the side that agrees with +z.
  EXPECT_NEAR(t.applied_force.norm(), 40.0, 1e-9);
  EXPECT_NEAR(std::abs(t.applied_force.normalized().dot(t.direction)), 1.0, 1e-12);
  EXPECT_GT(t.applied_force.z(), 0.0);
  EXPECT_NEAR(std::cos(t.angle), std::abs(t.direction.z()), 1e-12);
  EXPECT_GT(t.quality, 0.0);
  EXPECT_GT(t.manipulability, 0.0);
  EXPECT_TRUE(CompareMatrices(ee_acceleration(data.tau), Eigen::VectorXd::Zero(6), 1e-9));
}

TEST_F(Tracking, DampingOpposesThePointsVelocityInBothModes) {
  // Moving along the null space only (no primary-task velocity), on target: F = −K_v ẋ.
  data.tracking.target_offset = 0.0;
  compute_control(model, ee, options, data, q, zero, {});  // for the projector's basis at q
  const Eigen::VectorXd v = data.projector.joint_basis.col(0) * 0.1;
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    options.mode = mode;
    compute_control(model, ee, options, data, q, v, {});
    EXPECT_GT(data.tracking.velocity.norm(), 1e-4);
    EXPECT_TRUE(CompareMatrices(data.tracking.applied_force, -110.0 * data.tracking.velocity, 1e-9))
        << mode_name(mode);
  }
}

TEST_F(Tracking, NoneAppliesNoTrackingForce) {
  options.mode = AvoidanceMode::kNone;
  compute_control(model, ee, options, data, q, zero, {});
  EXPECT_EQ(data.tracking.applied_force.norm(), 0.0);
  EXPECT_GT(data.tracking.raw_force.norm(), 0.0);
  EXPECT_EQ(data.tau_avoidance.norm(), 0.0);
}

}  // namespace
}  // namespace nsq::core
