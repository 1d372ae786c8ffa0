// Null-space projectors (eq. 3, 4–6, 17–19) on the Panda at seeded random configurations:
// idempotent, kinematic symmetric, (J_Pᵀ)⁺ N_Pᵀ = 0, J_P A⁻¹ N̄_Pᵀ = 0, both equal to the
// paper's formulas typed in literally; the joint basis and torques along it; a singular
// primary task; the planar 3R arm's closed-form null vector. The weighted projector
// (Dietrich, Ott & Albu-Schäffer 2015): W = I is the kinematic one, W = A the dynamic one, and
// the stiffness-consistent one (W = K_q) has J_P K_q⁻¹ N_Kᵀ = 0.

#include "core/nullspace_projector.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"
#include "core/pseudo_inverse.hpp"
#include "core/urdf_loader.hpp"
#include "nsq_brute_force.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

class PandaProjector : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  Data data{model};
  std::mt19937 rng{42};
  Eigen::MatrixXd j_p{6, 7};
  Eigen::MatrixXd a{7, 7};

  // J_P (flange 6-D pose) and A at a random configuration.
  void random_state() {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    forward_kinematics(model, data, q);
    link_jacobian(model, data, model.link_index("panda_link8"), j_p);
    a = compute_mass_matrix(model, data);
  }

  // A seeded random symmetric positive-definite joint stiffness (N·m/rad): R Rᵀ plus a diagonal
  // from 10 to 1000, so it is well away from both I and A.
  Eigen::MatrixXd random_stiffness() {
    std::uniform_real_distribution<double> entry(-1.0, 1.0), diagonal(10.0, 1000.0);
    Eigen::MatrixXd r(7, 7);
    for (int i = 0; i < r.size(); ++i)
      r(i) = 30.0 * entry(rng);
    Eigen::MatrixXd k = r * r.transpose();
    for (int i = 0; i < 7; ++i)
      k(i, i) += diagonal(rng);
    return k;
  }
};

TEST_F(PandaProjector, KinematicProjectorIsSymmetricIdempotentAndAnnihilatesThePrimaryTask) {
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const NullSpaceProjector p = kinematic_projector(j_p);
    const Eigen::MatrixXd n = p.transpose;
    ASSERT_EQ(p.task_rank, 6);
    ASSERT_EQ(p.null_dimension(), 1);
    EXPECT_TRUE(CompareMatrices(n * n, n, 1e-13)) << "idempotent, trial " << trial;
    EXPECT_TRUE(CompareMatrices(n, n.transpose(), 1e-15)) << "symmetric, trial " << trial;
    // (J_Pᵀ)⁺ N_Pᵀ = 0: null-space torque has no component the primary task's force could make.
    const Eigen::MatrixXd j_p_transpose_pinv = pseudo_inverse(j_p.transpose()).matrix;
    EXPECT_TRUE(CompareMatrices(j_p_transpose_pinv * n, Eigen::MatrixXd::Zero(6, 7), 1e-12));
    EXPECT_TRUE(CompareMatrices(j_p * n, Eigen::MatrixXd::Zero(6, 7), 1e-13));
    EXPECT_NEAR(n.trace(), 1.0, 1e-13);  // rank n − m_P
    EXPECT_TRUE(CompareMatrices(n, test::brute_kinematic_projector_transpose(j_p), 1e-10));
  }
}

TEST_F(PandaProjector, DynamicProjectorIsIdempotentAndDynamicallyConsistent) {
  double largest_asymmetry = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const NullSpaceProjector p = dynamic_projector(j_p, a);
    const Eigen::MatrixXd n = p.transpose;
    EXPECT_TRUE(CompareMatrices(n * n, n, 1e-12)) << "idempotent, trial " << trial;
    // J_P A⁻¹ N̄_Pᵀ = 0: null-space torques cause no primary-task acceleration.
    EXPECT_TRUE(CompareMatrices(j_p * a.inverse() * n, Eigen::MatrixXd::Zero(6, 7), 1e-10))
        << "trial " << trial;
    EXPECT_TRUE(CompareMatrices(n, test::brute_dynamic_projector_transpose(j_p, a), 1e-9))
        << "eq. 17-19, trial " << trial;
    // Eq. 18 with this library's J̄_P (eq. 19).
    const DynamicallyConsistentInverse j_bar = dynamically_consistent_inverse(j_p, a);
    EXPECT_EQ(j_bar.rank, 6);
    // J̄_P reaches ~1e3 near singular configurations: compare relative to its size.
    const Eigen::MatrixXd j_bar_brute = test::brute_dynamically_consistent_inverse(j_p, a);
    EXPECT_TRUE(CompareMatrices(j_bar.matrix, j_bar_brute,
                                1e-10 * (1 + j_bar_brute.cwiseAbs().maxCoeff())));
    EXPECT_TRUE(CompareMatrices(j_p * j_bar.matrix, Eigen::MatrixXd::Identity(6, 6), 1e-11));
    EXPECT_TRUE(CompareMatrices(
        n, Eigen::MatrixXd::Identity(7, 7) - j_p.transpose() * j_bar.matrix.transpose(), 1e-10));
    largest_asymmetry = std::max(largest_asymmetry, (n - n.transpose()).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest_asymmetry, 1e-2) << "N̄_Pᵀ is not symmetric in general";
}

TEST_F(PandaProjector, JointBasisIsTheEigenvectorOfEigenvalueOne) {
  for (int trial = 0; trial < 50; ++trial) {
    random_state();
    const NullSpaceProjector kinematic = kinematic_projector(j_p);
    const Eigen::MatrixXd z = kinematic.joint_basis;
    ASSERT_EQ(z.cols(), 1);
    EXPECT_NEAR(z.norm(), 1.0, 1e-14);
    EXPECT_TRUE(CompareMatrices(j_p * z, Eigen::MatrixXd::Zero(6, 1), 1e-13));
    // Eq. 4: N_Pᵀ's spectrum is {0 ×6, 1}, and the eigenvalue-1 eigenvector is z.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(kinematic.transpose);
    EXPECT_NEAR(eigen.eigenvalues()[6], 1.0, 1e-13);
    EXPECT_NEAR(eigen.eigenvalues()[5], 0.0, 1e-13);
    EXPECT_NEAR(std::abs(eigen.eigenvectors().col(6).dot(z.col(0))), 1.0, 1e-12);
    EXPECT_TRUE(CompareMatrices(kinematic.torque_basis, z, 0));
    // The sign convention: the largest-magnitude component is positive.
    Eigen::Index largest = 0;
    z.col(0).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(z(largest, 0), 0.0);

    // Dynamic: same joint basis; its torque eigenvector A z drives the joints along z.
    const NullSpaceProjector dynamic = dynamic_projector(j_p, a);
    EXPECT_TRUE(CompareMatrices(dynamic.joint_basis, z, 1e-14));
    const Eigen::VectorXd b = dynamic.torque_basis.col(0);
    EXPECT_NEAR(b.norm(), 1.0, 1e-14);
    EXPECT_TRUE(CompareMatrices(dynamic.transpose * b, b, 1e-12));
    EXPECT_NEAR(std::abs((a.inverse() * b).normalized().dot(z.col(0))), 1.0, 1e-12);
    EXPECT_TRUE(CompareMatrices(dynamic.transpose.transpose() * z, z, 1e-12));  // N̄_P z = z
  }
}

TEST_F(PandaProjector, TorqueAlongABasisVectorPassesTheProjectorUnchanged) {
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 50; ++trial) {
    random_state();
    Eigen::VectorXd tau(7);
    for (int i = 0; i < 7; ++i)
      tau[i] = normal(rng);
    for (const NullSpaceProjector& p : {kinematic_projector(j_p), dynamic_projector(j_p, a)}) {
      const Eigen::VectorXd tau_0 = project_onto_basis(p, 0, tau);
      EXPECT_TRUE(CompareMatrices(p.transpose * tau_0, tau_0, 1e-11)) << projector_name(p.kind);
      EXPECT_NEAR(tau_0.dot(p.torque_basis.col(0)), tau.dot(p.torque_basis.col(0)), 1e-12);
    }
    // Kinematic, one redundant DoF: the basis torque is the whole projected torque (eq. 5–6).
    const NullSpaceProjector kinematic = kinematic_projector(j_p);
    EXPECT_TRUE(
        CompareMatrices(project_onto_basis(kinematic, 0, tau), kinematic.transpose * tau, 1e-13));
    // Dynamic: the torque accelerates the joints along z alone, and not the end effector.
    const NullSpaceProjector dynamic = dynamic_projector(j_p, a);
    const Eigen::VectorXd acceleration = a.inverse() * project_onto_basis(dynamic, 0, tau);
    EXPECT_TRUE(CompareMatrices(j_p * acceleration, Eigen::VectorXd::Zero(6), 1e-10));
  }
}

TEST_F(PandaProjector, SingularPrimaryTaskGrowsTheNullSpace) {
  random_state();
  Eigen::MatrixXd singular = j_p;
  singular.row(5) = singular.row(4);  // rank 5
  for (const NullSpaceProjector& p :
       {kinematic_projector(singular), dynamic_projector(singular, a)}) {
    EXPECT_EQ(p.task_rank, 5);
    EXPECT_EQ(p.null_dimension(), 2);
    const Eigen::MatrixXd n = p.transpose;
    EXPECT_TRUE(CompareMatrices(n * n, n, 1e-12)) << projector_name(p.kind);
    EXPECT_TRUE(CompareMatrices(singular * p.joint_basis, Eigen::MatrixXd::Zero(6, 2), 1e-13));
    EXPECT_TRUE(CompareMatrices(p.joint_basis.transpose() * p.joint_basis,
                                Eigen::MatrixXd::Identity(2, 2), 1e-14));
    EXPECT_NEAR(n.trace(), 2.0, 1e-12);
    EXPECT_LT(n.norm(), 1e3) << "undamped but rank-truncated: no blow-up";
  }
  EXPECT_TRUE(CompareMatrices(singular * a.inverse() * dynamic_projector(singular, a).transpose,
                              Eigen::MatrixXd::Zero(6, 7), 1e-10));
  EXPECT_EQ(dynamically_consistent_inverse(singular, a).rank, 5);
}

TEST_F(PandaProjector, QrPathAgreesWithTheSvd) {
  // A well-conditioned J_P takes the QR path (singular values from J_P J_Pᵀ, null space from
  // Householder); qr_min_sigma_ratio = 1 forces the SVD. Both describe the same projector.
  ProjectorOptions svd_only;
  svd_only.qr_min_sigma_ratio = 1.0;
  int qr_taken = 0;
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const NullSpaceProjector svd = dynamic_projector(j_p, a, svd_only);
    const NullSpaceProjector fast = dynamic_projector(j_p, a);
    qr_taken += svd.task_sigma[5] > 1e-2 * svd.task_sigma[0] ? 1 : 0;
    ASSERT_EQ(fast.task_rank, svd.task_rank);
    EXPECT_TRUE(CompareMatrices(fast.task_sigma, svd.task_sigma, 1e-12 * svd.task_sigma[0]));
    EXPECT_TRUE(CompareMatrices(fast.joint_basis, svd.joint_basis, 1e-10)) << "trial " << trial;
    EXPECT_TRUE(CompareMatrices(fast.transpose, svd.transpose, 1e-10)) << "trial " << trial;
    EXPECT_TRUE(CompareMatrices(fast.range_basis.transpose() * fast.range_basis,
                                Eigen::MatrixXd::Identity(1, 1), 1e-14));
    EXPECT_TRUE(CompareMatrices(fast.range_basis * (fast.range_basis.transpose() * fast.transpose),
                                fast.transpose, 1e-12));
  }
  EXPECT_GT(qr_taken, 50);  // most random poses are well conditioned
}

TEST_F(PandaProjector, WithoutSingularValuesTheProjectorIsTheSame) {
  // task_singular_values = false certifies J_P's conditioning by ‖R‖_F ‖R⁻¹‖_F instead of
  // its singular values: the same projector, task_sigma empty when that bound sufficed (then
  // J_P is well conditioned), and near a singularity the same SVD as with them.
  ProjectorOptions without;
  without.task_singular_values = false;
  int certified = 0;
  for (int trial = 0; trial < 200; ++trial) {
    random_state();
    const NullSpaceProjector with_sigma = dynamic_projector(j_p, a);
    const NullSpaceProjector fast = dynamic_projector(j_p, a, without);
    ASSERT_EQ(fast.task_rank, with_sigma.task_rank);
    EXPECT_TRUE(CompareMatrices(fast.transpose, with_sigma.transpose, 0.0)) << "trial " << trial;
    EXPECT_TRUE(CompareMatrices(fast.joint_basis, with_sigma.joint_basis, 0.0));
    if (fast.task_sigma.size() == 0) {
      ++certified;
      EXPECT_GT(with_sigma.task_sigma[5], 1e-2 * with_sigma.task_sigma[0]);
    } else {
      EXPECT_TRUE(CompareMatrices(fast.task_sigma, with_sigma.task_sigma, 0.0));
    }
  }
  EXPECT_GT(certified, 100);  // the bound is at most 6 times pessimistic: it usually suffices
  // A rank-5 J_P: no bound certifies it, and the SVD gives its singular values anyway.
  Eigen::MatrixXd singular = j_p;
  singular.row(5) = singular.row(4);
  const NullSpaceProjector projector = dynamic_projector(singular, a, without);
  EXPECT_EQ(projector.task_rank, 5);
  EXPECT_EQ(projector.task_sigma.size(), 6);
}

TEST(PlanarProjector, NullVectorIsTheCrossProductOfATwoRowTask) {
  const Model model = load_urdf(test::source_path("tests/data/planar_3r.urdf"));
  Data data(model);
  std::mt19937 rng(6);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    forward_kinematics(model, data, q);
    Eigen::MatrixXd j(6, 3);
    link_jacobian(model, data, model.link_index("ee"), j);
    const Eigen::MatrixXd j_p = j.topRows(2);  // a 2-D primary task: the end effector's x, y
    const NullSpaceProjector p = kinematic_projector(j_p);
    ASSERT_EQ(p.task_dimension, 2);
    ASSERT_EQ(p.null_dimension(), 1);
    const Eigen::Vector3d n =
        Eigen::Vector3d(j_p.row(0)).cross(Eigen::Vector3d(j_p.row(1))).normalized();
    EXPECT_NEAR(std::abs(p.joint_basis.col(0).dot(n)), 1.0, 1e-12);
    EXPECT_TRUE(CompareMatrices(p.transpose, n * n.transpose(), 1e-12));
  }
}

TEST_F(PandaProjector, WeightedProjectorWithIdentityWeightIsTheKinematicOne) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(7, 7);
  Eigen::MatrixXd point(3, 7);
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    point_jacobian(model, data, model.link_index("panda_link4"), Eigen::Vector3d(0, 0.05, 0),
                   point);
    const NullSpaceProjector weighted =
        weighted_projector(ProjectorKind::kKinematic, j_p, identity);
    const NullSpaceProjector kinematic = kinematic_projector(j_p);
    EXPECT_TRUE(CompareMatrices(weighted.transpose, kinematic.transpose, 1e-12))
        << "trial " << trial;
    EXPECT_TRUE(CompareMatrices(weighted.torque_basis, kinematic.torque_basis, 1e-12));
    EXPECT_NEAR(null_space_quality(weighted, point).quality,
                null_space_quality(kinematic, point).quality, 1e-12);
    // The inverse with W = I is the Moore–Penrose pseudo-inverse.
    EXPECT_TRUE(
        CompareMatrices(weighted_inverse(j_p, identity).matrix, pseudo_inverse(j_p).matrix, 1e-12));
  }
}

TEST_F(PandaProjector, WeightedProjectorWithInertiaIsTheDynamicOne) {
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const NullSpaceProjector weighted = weighted_projector(ProjectorKind::kDynamic, j_p, a);
    const NullSpaceProjector dynamic = dynamic_projector(j_p, a);
    EXPECT_TRUE(CompareMatrices(weighted.transpose, dynamic.transpose, 1e-12)) << trial;
    // N_Wᵀ = I − J_Pᵀ (J^W)ᵀ with J^W = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹ from weighted_inverse, and
    // J^A is the dynamically consistent inverse.
    const Eigen::MatrixXd j_w = weighted_inverse(j_p, a).matrix;
    EXPECT_TRUE(CompareMatrices(j_w, dynamically_consistent_inverse(j_p, a).matrix, 1e-12));
    const Eigen::MatrixXd formula =
        Eigen::MatrixXd::Identity(7, 7) - j_p.transpose() * j_w.transpose();
    EXPECT_TRUE(CompareMatrices(weighted.transpose, formula, 1e-10)) << trial;
  }
}

TEST_F(PandaProjector, StiffnessProjectorIsIdempotentAndStiffnessConsistent) {
  double kinematic_violation = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    ProjectorOptions options;
    options.stiffness = random_stiffness();
    const Eigen::MatrixXd k = options.stiffness;
    const NullSpaceProjector p = stiffness_projector(j_p, options);
    EXPECT_EQ(p.kind, ProjectorKind::kStiffness);
    ASSERT_EQ(p.null_dimension(), 1);
    const Eigen::MatrixXd n = p.transpose;
    EXPECT_TRUE(CompareMatrices(n * n, n, 1e-12)) << "idempotent, trial " << trial;
    // J_P K_q⁻¹ N_Kᵀ = 0: a null-space torque's static deflection K_q⁻¹ τ leaves the task still.
    EXPECT_TRUE(CompareMatrices(j_p * k.inverse() * n, Eigen::MatrixXd::Zero(6, 7), 1e-10))
        << "trial " << trial;
    // The formula of the generalised inverse, literally and through weighted_inverse.
    EXPECT_TRUE(CompareMatrices(n, test::brute_dynamic_projector_transpose(j_p, k), 1e-9));
    const Eigen::MatrixXd j_k = weighted_inverse(j_p, k).matrix;
    EXPECT_TRUE(CompareMatrices(j_p * j_k, Eigen::MatrixXd::Identity(6, 6), 1e-10));
    EXPECT_TRUE(CompareMatrices(
        n, Eigen::MatrixXd::Identity(7, 7) - j_p.transpose() * j_k.transpose(), 1e-10));
    // Its torque drives the joints along the null motion: K_q⁻¹ b_1 ∥ z_1.
    const Eigen::VectorXd deflection = k.inverse() * p.torque_basis.col(0);
    EXPECT_NEAR(std::abs(deflection.normalized().dot(p.joint_basis.col(0))), 1.0, 1e-12);
    // Scaling K_q changes nothing; the dispatcher picks options.stiffness.
    ProjectorOptions scaled = options;
    scaled.stiffness *= 1e3;
    EXPECT_TRUE(CompareMatrices(stiffness_projector(j_p, scaled).transpose, n, 1e-12));
    EXPECT_TRUE(CompareMatrices(
        nullspace_projector(ProjectorKind::kStiffness, j_p, a, options).transpose, n, 0.0));
    // The property is the stiffness kind's own: the kinematic projector does not have it.
    kinematic_violation = std::max(kinematic_violation,
                                   (j_p * k.inverse() * kinematic_projector(j_p).transpose).norm());
  }
  EXPECT_GT(kinematic_violation, 1e-4);
}

TEST_F(PandaProjector, UnitDiagonalStiffnessGivesTheKinematicProjector) {
  ProjectorOptions options;
  options.stiffness = JointMatrix::Identity(7, 7) * 250.0;
  for (int trial = 0; trial < 20; ++trial) {
    random_state();
    EXPECT_TRUE(CompareMatrices(stiffness_projector(j_p, options).transpose,
                                kinematic_projector(j_p).transpose, 1e-12));
  }
}

TEST(ProjectorWeight, AcceptsSymmetricPositiveDefiniteOnly) {
  Eigen::MatrixXd w = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
  w(0, 1) = w(1, 0) = 0.5;
  EXPECT_TRUE(is_projector_weight(w));
  Eigen::MatrixXd asymmetric = w;
  asymmetric(0, 1) = 0.6;
  EXPECT_FALSE(is_projector_weight(asymmetric));
  Eigen::MatrixXd indefinite = w;
  indefinite(2, 2) = -1.0;
  EXPECT_FALSE(is_projector_weight(indefinite));
  Eigen::MatrixXd singular = w;
  singular(2, 2) = 0.0;
  EXPECT_FALSE(is_projector_weight(singular));
  Eigen::MatrixXd not_finite = w;
  not_finite(1, 1) = std::nan("");
  EXPECT_FALSE(is_projector_weight(not_finite));
  EXPECT_FALSE(is_projector_weight(Eigen::MatrixXd::Identity(3, 2)));
}

TEST(ProjectorKind, NamesRoundTrip) {
  EXPECT_STREQ(projector_name(ProjectorKind::kKinematic), "kinematic");
  EXPECT_STREQ(projector_name(ProjectorKind::kDynamic), "dynamic");
  EXPECT_STREQ(projector_name(ProjectorKind::kStiffness), "stiffness");
  EXPECT_EQ(parse_projector_kind("kinematic"), ProjectorKind::kKinematic);
  EXPECT_EQ(parse_projector_kind("dynamic"), ProjectorKind::kDynamic);
  EXPECT_EQ(parse_projector_kind("stiffness"), ProjectorKind::kStiffness);
  EXPECT_FALSE(parse_projector_kind("dynamical").has_value());
}

}  // namespace
}  // namespace nsq::core
