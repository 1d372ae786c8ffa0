// Numerical edge cases of the avoidance path: ρ → 0 and interpenetration (bounded force along
// the signed-distance normal), Q → 0 at both singularity types (nothing non-finite, eq. 14 at
// σ ≈ 0 gives zero or a bounded force), joint limits reached, torque saturation, and broken
// sensor input (NaN distances or normals) that must not poison the torque.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/avoidance_controller.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"
#include "core/nullspace_projector.hpp"
#include "core/projected_force.hpp"
#include "core/singularity.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(RepulsiveFieldEdges, BoundedAsRhoGoesToZeroAndUnderPenetration) {
  RepulsiveFieldOptions field;
  const double bound = repulsive_magnitude(field.rho_min, field);
  EXPECT_TRUE(std::isfinite(bound));
  const Eigen::Vector3d normal = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double rho : {1e-3, 1e-9, 1e-300, 0.0, -0.0, -1e-6, -0.05, -10.0, -kInf}) {
    const Eigen::Vector3d f = repulsive_force(rho, normal, field);
    EXPECT_TRUE(f.allFinite()) << rho;
    EXPECT_DOUBLE_EQ(f.norm(), bound) << rho;
    EXPECT_NEAR(f.normalized().dot(normal), 1.0, 1e-15) << rho;  // along ∂ρ/∂x
  }
  // No force at or beyond ρ_0, and none for a distance that is not a number.
  EXPECT_EQ(repulsive_magnitude(kInf, field), 0.0);
  EXPECT_EQ(repulsive_magnitude(kNaN, field), 0.0);
}

TEST(ProjectedForceEdges, SigmaAtZeroGivesZeroAndTinySigmaStaysBounded) {
  // k = 1 in 3-D with the axis along x: σ = 0 (no controllable direction), σ at the threshold,
  // and σ just above it: eq. 14 keeps ‖F‖ (it re-directs, never amplifies), so the result is
  // bounded by ‖F‖ however small σ is; at σ ≤ min_sigma it is exactly 0.
  NullSpaceQuality quality;
  quality.rank = 1;
  quality.sigma.setZero(1);
  quality.axes.setZero(3, 1);
  quality.axes(0, 0) = 1.0;
  const Eigen::Vector3d force(3.0, 4.0, 0.0);
  const ProjectedForceOptions options;
  for (double sigma : {0.0, 1e-300, options.min_sigma, 2 * options.min_sigma, 1e-6, 1.0}) {
    quality.sigma[0] = sigma;
    const ProjectedForce p = projected_force(quality, force, options);
    EXPECT_TRUE(p.force.allFinite()) << sigma;
    EXPECT_LE(p.force.norm(), force.norm() * (1 + 1e-15)) << sigma;
    if (sigma <= options.min_sigma) {
      EXPECT_EQ(p.force.norm(), 0.0) << sigma;
      EXPECT_EQ(p.directions_used, 0) << sigma;
    } else {
      EXPECT_NEAR(p.force.norm(), force.norm(), 1e-12) << sigma;
      EXPECT_NEAR(p.force.x(), force.norm(), 1e-12) << sigma;  // along +V, the side of F
    }
  }
  // A NaN σ counts as not controllable.
  quality.sigma[0] = kNaN;
  EXPECT_EQ(projected_force(quality, force, options).force.norm(), 0.0);
}

class PandaEdges : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  int ee = model.link_index("panda_link8");
  ControllerOptions options;
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);

  void SetUp() override { options.torque_limits = model.effort_limits(); }

  // A proximity at `point` on `link`, `distance` away from an obstacle along `normal`.
  static LinkProximity pair(int link, const Eigen::Vector3d& point, double distance,
                            const Eigen::Vector3d& normal) {
    LinkProximity p;
    p.link = link;
    p.obstacle = 0;
    p.distance = distance;
    p.p_link = point;
    p.p_obstacle = point - distance * normal;
    p.normal = normal;
    return p;
  }

  // One tick of every mode at q with `pairs`; checks the torque is finite and within limits.
  void expect_sane_ticks(const Eigen::VectorXd& q, const std::vector<LinkProximity>& pairs) {
    for (AvoidanceMode mode : {AvoidanceMode::kNone, AvoidanceMode::kUnprojected,
                               AvoidanceMode::kProjected, AvoidanceMode::kFull}) {
      for (ProjectorKind kind : {ProjectorKind::kKinematic, ProjectorKind::kDynamic}) {
        ControllerData data(model);
        hold_current_pose(model, ee, data, q);
        options.mode = mode;
        options.projector = kind;
        compute_control(model, ee, options, data, q, zero, pairs);
        SCOPED_TRACE(std::string(mode_name(mode)) + " " + projector_name(kind));
        EXPECT_TRUE(data.tau.allFinite());
        EXPECT_TRUE((data.tau.cwiseAbs().array() <= options.torque_limits.array()).all());
        EXPECT_TRUE(data.tau_avoidance.allFinite());
        for (const LinkAvoidance& a : data.active) {
          EXPECT_TRUE(a.raw_force.allFinite());
          EXPECT_TRUE(a.applied_force.allFinite());
          EXPECT_TRUE(std::isfinite(a.quality));
          EXPECT_TRUE(std::isfinite(a.angle));
          EXPECT_LE(a.applied_force.norm(),
                    repulsive_magnitude(options.field.rho_min, options.field) * (1 + 1e-12));
        }
        EXPECT_EQ(data.non_finite_ticks, 0);
      }
    }
  }

  Eigen::Vector3d origin_of(int link, const Eigen::VectorXd& q) const {
    Data d(model);
    forward_kinematics(model, d, q);
    return link_pose(model, d, link).translation();
  }
};

TEST_F(PandaEdges, InterpenetrationGivesTheBoundedForceAlongTheWitnessNormal) {
  const Eigen::VectorXd q = test::panda_ready();
  const int link4 = model.link_index("panda_link4");
  const Eigen::Vector3d point = origin_of(link4, q);
  // Witness points 2 cm deep: the link's point is inside the obstacle, the normal (from the
  // obstacle's witness point to the link's, flipped for ρ < 0) still points out of it.
  const Eigen::Vector3d normal = Eigen::Vector3d(0.2, -1.0, 0.1).normalized();
  for (double rho : {0.0, -0.02, -0.5}) {
    ControllerData data(model);
    hold_current_pose(model, ee, data, q);
    options.mode = AvoidanceMode::kUnprojected;
    compute_control(model, ee, options, data, q, zero, {pair(link4, point, rho, normal)});
    ASSERT_EQ(data.active.size(), 1u);
    const LinkAvoidance& a = data.active.front();
    EXPECT_NEAR(a.raw_force.norm(), repulsive_magnitude(options.field.rho_min, options.field),
                1e-9);
    EXPECT_NEAR(a.raw_force.normalized().dot(normal), 1.0, 1e-12);
    EXPECT_TRUE(data.tau.allFinite());
  }
  expect_sane_ticks(q, {pair(link4, point, -0.03, normal)});
}

TEST_F(PandaEdges, TypeOneSingularityStretchedElbowStaysFinite) {
  // q4 = 0: the elbow is stretched (outside the Panda's q4 range, reachable kinematically); the
  // wrist's control point loses the rank the null space needs, so Q → 0 with w.
  Eigen::VectorXd q = test::panda_ready();
  q[3] = 0.0;
  q[1] = 0.0;
  const int link5 = model.link_index("panda_link5");
  const Eigen::Vector3d point = origin_of(link5, q);
  expect_sane_ticks(q, {pair(link5, point, 0.01, Eigen::Vector3d::UnitX()),
                        pair(link5, point, -0.01, Eigen::Vector3d::UnitY())});
}

TEST_F(PandaEdges, TypeTwoSingularityPointHeldByThePrimaryTaskStaysFinite) {
  // A control point at the flange: the primary task holds it, so J_N = 0 (Q = 0) while J_S is
  // full rank: type 2. The projected force is then zero; unprojected and full stay bounded.
  const Eigen::VectorXd q = test::panda_ready();
  const int link7 = model.link_index("panda_link7");
  Data d(model);
  forward_kinematics(model, d, q);
  const Eigen::Vector3d flange = link_pose(model, d, ee).translation();
  Eigen::MatrixXd j_p(6, 7), j_s(3, 7);
  link_jacobian(model, d, ee, j_p);
  world_point_jacobian(model, d, link7, flange, j_s);
  const NullSpaceProjector projector = kinematic_projector(j_p);
  const NullSpaceQuality quality = null_space_quality(projector, j_s);
  EXPECT_LT(quality.quality, 1e-9);
  EXPECT_TRUE(quality.sigma.allFinite());
  EXPECT_TRUE(quality.directions.allFinite());
  EXPECT_EQ(classify_singularity(projector, quality, j_s).type, SingularityType::kType2);
  const ProjectedForce projected = projected_force(quality, Eigen::Vector3d(0, 5, 0));
  EXPECT_TRUE(projected.force.allFinite());
  EXPECT_LT(projected.force.norm(), 1e-6);

  ControllerData data(model);
  hold_current_pose(model, ee, data, q);
  options.mode = AvoidanceMode::kProjected;
  compute_control(model, ee, options, data, q, zero,
                  {pair(link7, flange, 0.01, Eigen::Vector3d::UnitY())});
  ASSERT_EQ(data.active.size(), 1u);
  EXPECT_LT(data.active.front().applied_force.norm(), 1e-6);
  expect_sane_ticks(q, {pair(link7, flange, 0.01, Eigen::Vector3d::UnitY())});
}

TEST_F(PandaEdges, SingularPrimaryTaskAtZeroConfigurationStaysFinite) {
  // q = 0: the Panda stretched upright, J_P singular (the shoulder and wrist axes align).
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const int link4 = model.link_index("panda_link4");
  expect_sane_ticks(q, {pair(link4, origin_of(link4, q), 0.02, Eigen::Vector3d::UnitX())});
}

TEST_F(PandaEdges, JointLimitsReachedStayFinite) {
  const int link6 = model.link_index("panda_link6");
  for (const Eigen::VectorXd& q : {model.lower_limits(), model.upper_limits()}) {
    expect_sane_ticks(q, {pair(link6, origin_of(link6, q), 0.005, Eigen::Vector3d::UnitZ())});
  }
}

TEST_F(PandaEdges, SaturationClampsEveryModeWithAnActivePair) {
  options.torque_limits = Eigen::VectorXd::Constant(7, 0.5);
  const Eigen::VectorXd q = test::panda_ready();
  const int link4 = model.link_index("panda_link4");
  ControllerData data(model);
  hold_current_pose(model, ee, data, q);
  compute_control(model, ee, options, data, q, zero,
                  {pair(link4, origin_of(link4, q), -0.01, Eigen::Vector3d::UnitY())});
  EXPECT_TRUE(data.saturated);
  EXPECT_LE(data.tau.cwiseAbs().maxCoeff(), 0.5);
  expect_sane_ticks(q, {pair(link4, origin_of(link4, q), -0.01, Eigen::Vector3d::UnitY())});
}

TEST_F(PandaEdges, NonFiniteProximitiesAreSkippedAndCounted) {
  const Eigen::VectorXd q = test::panda_ready();
  const int link4 = model.link_index("panda_link4");
  const Eigen::Vector3d point = origin_of(link4, q);
  ControllerData data(model);
  hold_current_pose(model, ee, data, q);
  compute_control(model, ee, options, data, q, zero,
                  {pair(link4, point, kNaN, Eigen::Vector3d::UnitY()),
                   pair(link4, point, 0.02, Eigen::Vector3d(kNaN, 0, 0)),
                   pair(link4, Eigen::Vector3d(kInf, 0, 0), 0.02, Eigen::Vector3d::UnitY())});
  EXPECT_EQ(data.skipped_pairs, 3);
  EXPECT_TRUE(data.active.empty());
  EXPECT_TRUE(data.tau.allFinite());
}

TEST_F(PandaEdges, NonFiniteStateGivesZeroTorqueNotNaN) {
  // A NaN velocity (a plant that blew up) must not become a NaN command.
  const Eigen::VectorXd q = test::panda_ready();
  ControllerData data(model);
  hold_current_pose(model, ee, data, q);
  Eigen::VectorXd v = zero;
  v[2] = kNaN;
  compute_control(model, ee, options, data, q, v, {});
  EXPECT_TRUE(data.tau.allFinite());
  EXPECT_EQ(data.non_finite_ticks, 1);
}

}  // namespace
}  // namespace nsq::core
