// Null-space quality (eq. 7–13): a hand-solved planar 3R arm with a 2-D primary task, the
// Panda against PANDA.md §6's independent (KDL) reference values and against a brute-force
// SVD at seeded random configurations, the rank rule at a singular primary task, and the null
// axis of a 6-D secondary task (eq. 15).

#include "core/null_space_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_axis.hpp"
#include "core/nullspace_projector.hpp"
#include "core/urdf_loader.hpp"
#include "nsq_brute_force.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;
using test::sign_free_distance;

// ---------------------------------------------------------------------------------------------
// Planar 3R (tests/data/planar_3r.urdf: links 1.0, 0.8, 0.6 m, joint axes along z).

class PlanarArm : public ::testing::Test {
 protected:
  Model model = load_urdf(test::source_path("tests/data/planar_3r.urdf"));
  Data data{model};

  // Primary task: the end effector's x-y position (m_P = 2).
  Eigen::MatrixXd primary(const Eigen::VectorXd& q) {
    forward_kinematics(model, data, q);
    Eigen::MatrixXd j(6, 3);
    link_jacobian(model, data, model.link_index("ee"), j);
    return j.topRows(2);
  }
  // Secondary task: the point `along` metres down link 2 (its frame sits at joint 2).
  Eigen::MatrixXd secondary(const Eigen::VectorXd& q, double along) {
    forward_kinematics(model, data, q);
    Eigen::MatrixXd j(3, 3);
    point_jacobian(model, data, model.link_index("l2"), Eigen::Vector3d(along, 0, 0), j);
    return j;
  }
};

TEST_F(PlanarArm, QualityAndDirectionAreTheHandSolution) {
  // q = (0, 0, π/2): links 1 and 2 along x, link 3 up. End effector (1.8, 0.6), joints at
  // (0, 0), (1, 0), (1.8, 0). J_P columns (−Δy, Δx) to the end effector: (−0.6, 1.8),
  // (−0.6, 0.8), (−0.6, 0). Null vector: a + b + c = 0, 1.8a + 0.8b = 0 → n ∝ (1, −2.25, 1.25),
  // ‖·‖ = √7.625. The point 0.4 m down link 2 sits at (1.4, 0): J_S columns (0, 1.4), (0, 0.4),
  // (0, 0), so J_S n ∝ (0, 1.4 − 0.9, 0) = (0, 0.5, 0): Q = 0.5/√7.625, direction +y.
  const Eigen::Vector3d q(0, 0, M_PI / 2);
  const NullSpaceProjector projector = kinematic_projector(primary(q));
  const NullSpaceQuality quality = null_space_quality(projector, secondary(q, 0.4));
  EXPECT_EQ(quality.rank, 1);
  EXPECT_EQ(quality.available_rank, 1);
  ASSERT_EQ(quality.sigma.size(), 1);
  EXPECT_NEAR(quality.quality, 0.5 / std::sqrt(7.625), 1e-12);
  EXPECT_NEAR(quality.sigma[0], 0.5 / std::sqrt(7.625), 1e-12);
  EXPECT_TRUE(CompareMatrices(quality.directions, Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(CompareMatrices(quality.axes, Eigen::Vector3d(0, 1, 0), 1e-12));
  // The point moves in the plane only: J_S has rank 2 of 3, so w = 0 while Q is not.
  EXPECT_NEAR(quality.manipulability, 0.0, 1e-12);
}

TEST_F(PlanarArm, QualityIsTheClosedFormAtRandomConfigurations) {
  // With one redundant joint, N_Pᵀ = n nᵀ (n the unit null vector of J_P, here r_1 × r_2 of its
  // two rows) and N̄_Pᵀ = A n nᵀ / (nᵀ A n), so σ = ‖J_S n‖ (kinematic) and
  // ‖A n‖ ‖J_S n‖ / (nᵀ A n) (dynamic); the direction is J_S n for both.
  const double l1 = 1.0;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const double along = std::uniform_real_distribution<double>(0.1, 0.8)(rng);
    const double s1 = q[0], s12 = q[0] + q[1];
    Eigen::Matrix3d j_s = Eigen::Matrix3d::Zero();
    j_s.row(0) << -l1 * std::sin(s1) - along * std::sin(s12), -along * std::sin(s12), 0;
    j_s.row(1) << l1 * std::cos(s1) + along * std::cos(s12), along * std::cos(s12), 0;
    const Eigen::MatrixXd j_p = primary(q);
    const Eigen::Vector3d n =
        Eigen::Vector3d(j_p.row(0)).cross(Eigen::Vector3d(j_p.row(1))).normalized();
    const Eigen::Vector3d motion = j_s * n;
    forward_kinematics(model, data, q);
    const Eigen::Matrix3d a = compute_mass_matrix(model, data);

    const NullSpaceQuality kinematic =
        null_space_quality(kinematic_projector(j_p), secondary(q, along));
    EXPECT_NEAR(kinematic.quality, motion.norm(), 1e-12) << "trial " << trial;
    EXPECT_LT(sign_free_distance(kinematic.directions.col(0), motion.normalized()), 1e-10);

    const NullSpaceQuality dynamic =
        null_space_quality(dynamic_projector(j_p, a), secondary(q, along));
    const double expected = (a * n).norm() * motion.norm() / n.dot(a * n);
    EXPECT_NEAR(dynamic.quality, expected, 1e-10 * expected) << "trial " << trial;
    EXPECT_LT(sign_free_distance(dynamic.directions.col(0), motion.normalized()), 1e-10);
  }
}

TEST_F(PlanarArm, FullRankPrimaryLeavesNothingToControl) {
  // A 3-D primary task (x, y, θ_z) takes all three joints: k = 0, Q = 0.
  const Eigen::Vector3d q(0.3, 0.7, -0.4);
  forward_kinematics(model, data, q);
  Eigen::MatrixXd j(6, 3);
  link_jacobian(model, data, model.link_index("ee"), j);
  Eigen::MatrixXd j_p(3, 3);
  j_p << j.row(0), j.row(1), j.row(5);
  const NullSpaceQuality quality = null_space_quality(kinematic_projector(j_p), secondary(q, 0.4));
  EXPECT_EQ(quality.rank, 0);
  EXPECT_EQ(quality.available_rank, 0);
  EXPECT_EQ(quality.sigma.size(), 0);
  EXPECT_EQ(quality.directions.cols(), 0);
  EXPECT_EQ(quality.quality, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Panda.

class PandaQuality : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  Data data{model};
  int flange = model.link_index("panda_link8");
  int link4 = model.link_index("panda_link4");
  Eigen::MatrixXd j_p{6, 7};
  Eigen::MatrixXd a{7, 7};

  // Kinematics and dynamics at q: J_P (flange 6-D pose) and A.
  void at(const Eigen::VectorXd& q) {
    forward_kinematics(model, data, q);
    link_jacobian(model, data, flange, j_p);
    a = compute_mass_matrix(model, data);
  }
  Eigen::MatrixXd point(int link, const Eigen::Vector3d& offset) {
    Eigen::MatrixXd j(3, 7);
    point_jacobian(model, data, link, offset, j);
    return j;
  }
  Eigen::VectorXd random_q(std::mt19937& rng) {
    return test::random_configuration(rng, model.lower_limits(), model.upper_limits());
  }
};

TEST_F(PandaQuality, MatchesReferenceValuesAtReady) {
  // PANDA.md §6 (KDL): link-4 origin under the flange's 6-D task.
  at(test::panda_ready());
  const Eigen::MatrixXd j_s = point(link4, Eigen::Vector3d::Zero());
  const NullSpaceQuality kinematic = null_space_quality(kinematic_projector(j_p), j_s);
  const NullSpaceQuality dynamic = null_space_quality(dynamic_projector(j_p, a), j_s);
  EXPECT_EQ(kinematic.rank, 1);
  EXPECT_NEAR(kinematic.quality, 0.157584, 1e-6);
  EXPECT_NEAR(dynamic.quality, 0.187340, 1e-6);
  EXPECT_TRUE(CompareMatrices(kinematic.directions, Eigen::Vector3d(0, 1, 0), 1e-6));
  EXPECT_TRUE(CompareMatrices(dynamic.directions, Eigen::Vector3d(0, 1, 0), 1e-6));
  // The link-4 origin moves on a sphere about the shoulder: rank-2 J_S, w = 0.
  EXPECT_NEAR(kinematic.manipulability, 0.0, 1e-12);

  const Eigen::MatrixXd j_offset = point(link4, Eigen::Vector3d(0, 0.05, 0));
  const NullSpaceQuality offset = null_space_quality(kinematic_projector(j_p), j_offset);
  EXPECT_NEAR(offset.quality, 0.138008, 1e-6);
  EXPECT_NEAR(offset.manipulability, 0.002321, 1e-6);
}

TEST_F(PandaQuality, MatchesReferenceValuesAtASecondPose) {
  Eigen::VectorXd q(7);
  q << 0.3, -0.5, 0.4, -2.0, 0.2, 1.8, -0.3;
  at(q);
  const Eigen::MatrixXd j_s = point(link4, Eigen::Vector3d::Zero());
  const NullSpaceQuality kinematic = null_space_quality(kinematic_projector(j_p), j_s);
  const NullSpaceQuality dynamic = null_space_quality(dynamic_projector(j_p, a), j_s);
  EXPECT_NEAR(kinematic.quality, 0.107607, 1e-6);
  EXPECT_NEAR(dynamic.quality, 0.158167, 1e-6);
  const Eigen::Vector3d direction(-0.591505, 0.784854, -0.184735);
  EXPECT_LT(sign_free_distance(kinematic.directions.col(0), direction), 1e-6);
  EXPECT_LT(sign_free_distance(dynamic.directions.col(0), direction), 1e-6);
  // The sign convention: the largest-magnitude component is positive.
  EXPECT_TRUE(CompareMatrices(kinematic.directions, direction, 1e-6));
}

TEST_F(PandaQuality, AgreesWithBruteForceSvdAtRandomConfigurations) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> offset(-0.08, 0.08);
  const int links[] = {model.link_index("panda_link3"), link4, model.link_index("panda_link5"),
                       model.link_index("panda_link6")};
  for (int trial = 0; trial < 100; ++trial) {
    at(random_q(rng));
    const Eigen::MatrixXd j_s =
        point(links[trial % 4], Eigen::Vector3d(offset(rng), offset(rng), offset(rng)));
    const Eigen::MatrixXd brute[] = {test::brute_kinematic_projector_transpose(j_p),
                                     test::brute_dynamic_projector_transpose(j_p, a)};
    const NullSpaceProjector projectors[] = {kinematic_projector(j_p), dynamic_projector(j_p, a)};
    for (int kind = 0; kind < 2; ++kind) {
      const NullSpaceQuality quality = null_space_quality(projectors[kind], j_s);
      const auto svd = test::brute_null_svd(brute[kind], j_s);
      ASSERT_EQ(quality.rank, 1);
      const double q_brute = svd.singularValues()[0];
      EXPECT_NEAR(quality.quality, q_brute, 1e-9 * q_brute) << "trial " << trial;
      EXPECT_NEAR(quality.sigma[0], q_brute, 1e-10);
      EXPECT_LT(sign_free_distance(quality.axes.col(0), svd.matrixV().col(0)), 1e-8);
      EXPECT_TRUE(
          CompareMatrices(quality.null_jacobian_transpose, brute[kind] * j_s.transpose(), 1e-10));
      // sqrt(det) amplifies det's rounding (~1e-20) to ~1e-10 where w ≈ 0: compare w² too.
      EXPECT_NEAR(quality.manipulability, test::brute_manipulability(j_s), 1e-9);
      EXPECT_NEAR(quality.manipulability * quality.manipulability,
                  (j_s * j_s.transpose()).determinant(), 1e-15);
      // Without w (the controller's tick) everything else is the same, bit for bit.
      NullSpaceQualityOptions without_w;
      without_w.manipulability = false;
      const NullSpaceQuality lean = null_space_quality(projectors[kind], j_s, without_w);
      EXPECT_EQ(lean.manipulability, 0.0);
      EXPECT_EQ(lean.quality, quality.quality);
      EXPECT_EQ(lean.axes, quality.axes);
      EXPECT_EQ(lean.directions, quality.directions);
    }
  }
}

TEST_F(PandaQuality, KinematicQualityIsBoundedByTheSecondaryJacobian) {
  // An orthogonal projection cannot stretch: σ_1(N_Pᵀ J_Sᵀ) ≤ σ_max(J_S).
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    at(random_q(rng));
    const Eigen::MatrixXd j_s = point(model.link_index("panda_link5"), Eigen::Vector3d(0, 0.1, 0));
    const NullSpaceQuality quality = null_space_quality(kinematic_projector(j_p), j_s);
    const double sigma_max = Eigen::JacobiSVD<Eigen::MatrixXd>(j_s).singularValues()[0];
    EXPECT_LE(quality.quality, sigma_max * (1 + 1e-12)) << "trial " << trial;
    EXPECT_GE(quality.quality, 0.0);
  }
}

TEST_F(PandaQuality, DirectionIsTheSelfMotionOfThePointForEitherProjector) {
  // PANDA.md §6: with k = 1 the direction is J_S n, n spanning null(J_P).
  std::mt19937 rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    at(random_q(rng));
    const Eigen::MatrixXd j_s = point(link4, Eigen::Vector3d(0.02, 0.05, -0.03));
    const Eigen::VectorXd n = Eigen::FullPivLU<Eigen::MatrixXd>(j_p).kernel().col(0);
    const Eigen::Vector3d self_motion = (j_s * n).normalized();
    for (const NullSpaceProjector& projector :
         {kinematic_projector(j_p), dynamic_projector(j_p, a)}) {
      const NullSpaceQuality quality = null_space_quality(projector, j_s);
      EXPECT_LT(sign_free_distance(quality.directions.col(0), self_motion), 1e-9)
          << projector_name(projector.kind) << " trial " << trial;
    }
  }
}

TEST_F(PandaQuality, SingularPrimaryTaskKeepsTheRankOfEquationNine) {
  // Decision under test: k = min(n − m_P, m_S) (eq. 9) even when J_P has lost rank. Here two
  // equal rows leave a 2-D null space: the projector allows both motions (available_rank 2),
  // and Q is the largest singular value that projector produces.
  std::mt19937 rng(9);
  at(random_q(rng));
  Eigen::MatrixXd singular = j_p;
  singular.row(5) = singular.row(4);
  const NullSpaceProjector projector = kinematic_projector(singular);
  ASSERT_EQ(projector.task_rank, 5);
  const Eigen::MatrixXd j_s = point(link4, Eigen::Vector3d(0, 0.05, 0));
  const NullSpaceQuality quality = null_space_quality(projector, j_s);
  EXPECT_EQ(quality.rank, 1);
  EXPECT_EQ(quality.available_rank, 2);
  // Brute force: projector from an independent null-space basis of the singular task.
  const Eigen::MatrixXd kernel = Eigen::FullPivLU<Eigen::MatrixXd>(singular).kernel();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(kernel);
  const Eigen::MatrixXd z = qr.householderQ() * Eigen::MatrixXd::Identity(7, 2);
  const double expected = test::brute_quality(z * z.transpose(), j_s, 1);
  EXPECT_NEAR(quality.quality, expected, 1e-9 * expected);
}

TEST_F(PandaQuality, QualityDoesNotCollapseWhereThePrimaryTaskIsSingular) {
  // Regression: with k taken from J_P's numerical rank (min(n − r_P, m_S)), the stretched pose
  // q = 0 (J_P of rank 5) gave k = 2 with σ_2 = 0 for the link-4 origin — Q = 0 and a "type 2"
  // singularity exactly where the null space had grown. With eq. 9's k, Q is σ_1 > 0.
  at(Eigen::VectorXd::Zero(7));
  const NullSpaceProjector projector = kinematic_projector(j_p);
  ASSERT_EQ(projector.task_rank, 5);
  const NullSpaceQuality quality =
      null_space_quality(projector, point(link4, Eigen::Vector3d::Zero()));
  EXPECT_EQ(quality.rank, 1);
  EXPECT_EQ(quality.available_rank, 2);
  EXPECT_GT(quality.quality, 0.05);
}

TEST_F(PandaQuality, PoseSecondaryTaskHasDirectionAndNullAxis) {
  // A 6-D secondary task (link 4's pose): V_1's translational part is the point's self-motion
  // direction, its rotational part the null axis (eq. 15): link 4's angular velocity under the
  // null motion n.
  std::mt19937 rng(12);
  for (int trial = 0; trial < 20; ++trial) {
    at(random_q(rng));
    Eigen::MatrixXd j_s(6, 7);
    link_jacobian(model, data, link4, j_s);
    const NullSpaceQuality quality = null_space_quality(kinematic_projector(j_p), j_s);
    ASSERT_EQ(quality.rank, 1);
    ASSERT_EQ(quality.null_axes.cols(), 1);
    const Eigen::VectorXd n = Eigen::FullPivLU<Eigen::MatrixXd>(j_p).kernel().col(0);
    const Eigen::VectorXd twist = j_s * n;
    EXPECT_LT(sign_free_distance(quality.directions.col(0), twist.head<3>().normalized()), 1e-9);
    EXPECT_LT(sign_free_distance(quality.null_axes.col(0), twist.tail<3>().normalized()), 1e-9);
    EXPECT_NEAR(quality.quality, twist.norm() / n.norm(), 1e-10);

    const NullAxis axis = null_axis(quality.null_axes.col(0));
    EXPECT_TRUE(CompareMatrices(axis.rotation.col(2), axis.axis, 1e-12));
    EXPECT_TRUE(CompareMatrices(axis.rotation * axis.rotation.transpose(),
                                Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(axis.rotation.determinant(), 1.0, 1e-12);
    EXPECT_NEAR(axis.theta, std::atan2(axis.axis.x(), axis.axis.z()), 1e-15);
  }
}

TEST(NullAxis, PitchAndYawOfKnownAxes) {
  // z: no rotation; x: θ = π/2; −y: φ = π/2 (R_x(π/2) turns z to −y).
  const NullAxis z = null_axis(Eigen::Vector3d(0, 0, 2));
  EXPECT_NEAR(z.theta, 0, 1e-15);
  EXPECT_NEAR(z.phi, 0, 1e-15);
  EXPECT_TRUE(CompareMatrices(z.rotation, Eigen::Matrix3d::Identity(), 1e-15));
  const NullAxis x = null_axis(Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(x.theta, M_PI / 2, 1e-15);
  EXPECT_NEAR(x.phi, 0, 1e-15);
  const NullAxis minus_y = null_axis(Eigen::Vector3d(0, -0.5, 0));
  EXPECT_NEAR(minus_y.phi, M_PI / 2, 1e-15);
  EXPECT_TRUE(CompareMatrices(minus_y.rotation.col(2), Eigen::Vector3d(0, -1, 0), 1e-15));
}

TEST(Manipulability, IsSqrtDetOfJJt) {
  Eigen::MatrixXd j(2, 3);
  j << 1, 2, 0, 0, 1, 3;  // J Jᵀ = [[5, 2], [2, 10]], det 46
  EXPECT_NEAR(manipulability(j), std::sqrt(46.0), 1e-13);
  EXPECT_EQ(manipulability(Eigen::MatrixXd::Ones(3, 2)), 0.0);  // more rows than joints
}

}  // namespace
}  // namespace nsq::core
