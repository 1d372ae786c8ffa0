// Dynamics: CRBA against RNEA, both against PANDA.md's independent (KDL) reference values,
// gravity against the gradient of the potential energy, Coriolis terms against Lagrange's
// equations by finite differences, and a hand-solved planar arm.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

class PandaDynamics : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  Data data{model};
  std::mt19937 rng{42};
  Eigen::VectorXd random_q() {
    return test::random_configuration(rng, model.lower_limits(), model.upper_limits());
  }
  Eigen::VectorXd random_v(double scale) {
    return test::random_configuration(rng, -scale * Eigen::VectorXd::Ones(7),
                                      scale * Eigen::VectorXd::Ones(7));
  }
  Eigen::MatrixXd mass_matrix_at(const Eigen::VectorXd& q) {
    forward_kinematics(model, data, q);
    return compute_mass_matrix(model, data);
  }
  double kinetic_at(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    forward_kinematics(model, data, q);
    return kinetic_energy(model, data, v);
  }
};

TEST_F(PandaDynamics, MatchesReferenceValuesAtReady) {
  forward_kinematics(model, data, test::panda_ready());
  Eigen::VectorXd g(7), diagonal(7);
  g << 0, -1.771376, -0.644000, 18.573590, 0.633846, 1.693685, 0;
  diagonal << 0.461178, 1.444959, 0.878925, 0.788736, 0.027855, 0.032557, 0.004910;
  EXPECT_TRUE(CompareMatrices(compute_gravity(model, data), g, 1e-6));
  EXPECT_TRUE(CompareMatrices(compute_mass_matrix(model, data).diagonal(), diagonal, 1e-6));
}

TEST_F(PandaDynamics, MatchesReferenceGravityAtASecondPose) {
  Eigen::VectorXd q(7), g(7);
  q << 0.3, -0.5, 0.4, -2.0, 0.2, 1.8, -0.3;
  g << 0, -7.431582, -5.241643, 18.155150, 0.718610, 1.799891, 0.012811;
  forward_kinematics(model, data, q);
  EXPECT_TRUE(CompareMatrices(compute_gravity(model, data), g, 1e-6));
}

TEST_F(PandaDynamics, MassMatrixIsSymmetricPositiveDefinite) {
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::MatrixXd a = mass_matrix_at(random_q());
    EXPECT_TRUE(CompareMatrices(a, a.transpose(), 0));
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(a).info(), Eigen::Success);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a).eigenvalues().minCoeff(), 0);
  }
}

TEST_F(PandaDynamics, CrbaEqualsRneaColumns) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::MatrixXd a = mass_matrix_at(random_q());
    for (int j = 0; j < 7; ++j) {
      const Eigen::VectorXd column =
          rnea(model, data, zero, Eigen::VectorXd::Unit(7, j), Eigen::Vector3d::Zero());
      ASSERT_TRUE(CompareMatrices(column, a.col(j), 1e-12)) << "column " << j;
    }
  }
}

TEST_F(PandaDynamics, RneaSplitsIntoInertiaCoriolisAndGravity) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(), v = random_v(2.0), a = random_v(5.0);
    forward_kinematics(model, data, q);
    const Eigen::VectorXd tau = rnea(model, data, v, a);
    const Eigen::VectorXd expected = compute_mass_matrix(model, data) * a +
                                     compute_coriolis(model, data, v) +
                                     compute_gravity(model, data);
    ASSERT_TRUE(CompareMatrices(tau, expected, 1e-10));
  }
}

TEST_F(PandaDynamics, NonlinearEffectsAreCoriolisPlusGravity) {
  // The controller's one-pass h + g (compute_nonlinear_effects) against the two separate passes.
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(), v = random_v(2.0);
    forward_kinematics(model, data, q);
    const Eigen::VectorXd expected =
        compute_coriolis(model, data, v) + compute_gravity(model, data);
    ASSERT_TRUE(CompareMatrices(compute_nonlinear_effects(model, data, v), expected, 1e-12));
  }
}

TEST_F(PandaDynamics, GravityIsTheGradientOfPotentialEnergy) {
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q();
    forward_kinematics(model, data, q);
    const Eigen::VectorXd g = compute_gravity(model, data);
    Eigen::VectorXd gradient(7);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      forward_kinematics(model, data, qp);
      const double plus = potential_energy(model, data);
      forward_kinematics(model, data, qm);
      gradient[j] = (plus - potential_energy(model, data)) / (2 * h);
    }
    ASSERT_TRUE(CompareMatrices(g, gradient, 1e-7));
  }
}

// Lagrange: h(q, q̇) = Ȧ q̇ − ∂T/∂q with T = ½ q̇ᵀ A(q) q̇; both terms by central differences.
TEST_F(PandaDynamics, CoriolisTermsFollowFromLagrangesEquations) {
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(), v = random_v(2.0);
    forward_kinematics(model, data, q);
    const Eigen::VectorXd coriolis = compute_coriolis(model, data, v);
    const Eigen::MatrixXd a_dot = (mass_matrix_at(q + h * v) - mass_matrix_at(q - h * v)) / (2 * h);
    Eigen::VectorXd dt_dq(7);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      dt_dq[j] = (kinetic_at(qp, v) - kinetic_at(qm, v)) / (2 * h);
    }
    ASSERT_TRUE(CompareMatrices(coriolis, a_dot * v - dt_dq, 1e-6)) << "trial " << trial;
  }
}

TEST_F(PandaDynamics, KineticEnergyIsTheQuadraticForm) {
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(), v = random_v(2.0);
    const Eigen::MatrixXd a = mass_matrix_at(q);
    EXPECT_NEAR(kinetic_energy(model, data, v), 0.5 * v.dot(a * v), 1e-12);
  }
}

TEST(PlanarArmDynamics, MassMatrixAndGravityAreTheClosedForm) {
  const Model model = load_urdf(test::source_path("tests/data/planar_3r.urdf"));
  Data data(model);
  const double l[] = {1.0, 0.8, 0.6}, izz = 1e-6, g0 = 9.81;
  const Eigen::Vector3d gravity(0, -g0, 0);  // in the arm's plane
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    // Unit point masses at the link ends, tiny rotational inertia about z.
    Eigen::Vector2d joint[3], mass[3];
    double angle = 0;
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int k = 0; k < 3; ++k) {
      joint[k] = p;
      angle += q[k];
      p += l[k] * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      mass[k] = p;
    }
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix<double, 2, 3> jk = Eigen::Matrix<double, 2, 3>::Zero();
      for (int j = 0; j <= k; ++j) {
        const Eigen::Vector2d r = mass[k] - joint[j];
        jk.col(j) << -r.y(), r.x();
        g[j] += g0 * r.x();  // torque that holds mass k against −y gravity
      }
      a += jk.transpose() * jk;
      for (int i = 0; i <= k; ++i)
        for (int j = 0; j <= k; ++j)
          a(i, j) += izz;
    }
    forward_kinematics(model, data, q);
    EXPECT_TRUE(CompareMatrices(compute_mass_matrix(model, data), a, 1e-12));
    EXPECT_TRUE(CompareMatrices(compute_gravity(model, data, gravity), g, 1e-12));
  }
}

TEST(MixedJointDynamics, PrismaticJointCarriesEveryMassAlongItsAxis) {
  UrdfOptions options;
  options.package_path.push_back(test::source_path("assets"));
  const Model model = load_urdf(test::source_path("tests/data/mixed_joints.urdf"), options);
  Data data(model);
  Eigen::VectorXd q(3);
  q << 0.1, 0.7, -0.3;
  forward_kinematics(model, data, q);
  // Sliding along x moves every body: A(0,0) is the total moving mass.
  EXPECT_NEAR(compute_mass_matrix(model, data)(0, 0), 2.0 + 1.5 + 0.5 + 0.3, 1e-12);
  // Gravity along −z: the x slide and the z spin hold nothing.
  const Eigen::VectorXd g = compute_gravity(model, data);
  EXPECT_NEAR(g[0], 0, 1e-12);
  EXPECT_NEAR(g[1], 0, 1e-12);
}

}  // namespace
}  // namespace nsq::core
