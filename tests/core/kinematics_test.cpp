// Forward kinematics and Jacobians: against the Panda's DH table, PANDA.md's reference values,
// a hand-solved planar arm, and finite differences.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

// Craig's modified DH: T = RotX(α) TransX(a) RotZ(θ) TransZ(d) (PANDA.md §1.1).
Eigen::Isometry3d craig(double a, double d, double alpha, double theta) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  t.translate(Eigen::Vector3d(a, 0, 0));
  t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, d));
  return t;
}

std::vector<Eigen::Isometry3d> panda_dh_frames(const Eigen::VectorXd& q) {
  const double a[] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double alpha[] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, 0};
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    t = t * craig(a[i], d[i], alpha[i], i < 7 ? q[i] : 0.0);
    frames.push_back(t);
  }
  return frames;
}

class PandaKinematics : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  Data data{model};
  std::mt19937 rng{42};
  Eigen::VectorXd random_q() {
    return test::random_configuration(rng, model.lower_limits(), model.upper_limits());
  }
};

TEST_F(PandaKinematics, MatchesTheDhTableAtRandomConfigurations) {
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = random_q();
    forward_kinematics(model, data, q);
    const std::vector<Eigen::Isometry3d> frames = panda_dh_frames(q);
    for (int i = 1; i <= 8; ++i) {
      const Eigen::Isometry3d pose =
          link_pose(model, data, model.link_index("panda_link" + std::to_string(i)));
      ASSERT_TRUE(CompareMatrices(pose.matrix(), frames[i - 1].matrix(), 1e-12))
          << "frame " << i << " at trial " << trial;
    }
  }
}

TEST_F(PandaKinematics, MatchesReferencePosesAtReadyAndZero) {
  forward_kinematics(model, data, test::panda_ready());
  const Eigen::Isometry3d flange = link_pose(model, data, model.link_index("panda_link8"));
  EXPECT_TRUE(CompareMatrices(flange.translation(), Eigen::Vector3d(0.306891, 0, 0.590282), 1e-6));
  Eigen::Matrix3d rotation;
  rotation << 0.707107, -0.707107, 0, -0.707107, -0.707107, 0, 0, 0, -1;
  EXPECT_TRUE(CompareMatrices(flange.linear(), rotation, 1e-6));
  const Eigen::Vector3d link4 =
      link_pose(model, data, model.link_index("panda_link4")).translation();
  EXPECT_TRUE(CompareMatrices(link4, Eigen::Vector3d(-0.165109, 0, 0.614782), 1e-6));

  forward_kinematics(model, data, Eigen::VectorXd::Zero(7));
  EXPECT_TRUE(CompareMatrices(link_pose(model, data, model.link_index("panda_link8")).translation(),
                              Eigen::Vector3d(0.088, 0, 0.926), 1e-12));
}

// Angular velocity ω with R(q + h·e) ≈ exp([ω h]) R(q): central difference of log(R₊ R₋ᵀ).
Eigen::Vector3d rotation_difference(const Eigen::Matrix3d& plus, const Eigen::Matrix3d& minus) {
  const Eigen::AngleAxisd aa(plus * minus.transpose());
  return aa.angle() * aa.axis();
}

TEST_F(PandaKinematics, LinkJacobianMatchesFiniteDifferences) {
  const double h = 1e-6;
  Eigen::MatrixXd jacobian(6, 7), numeric(6, 7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q();
    for (const std::string name : {"panda_link8", "panda_link4", "panda_link6"}) {
      const int link = model.link_index(name);
      forward_kinematics(model, data, q);
      link_jacobian(model, data, link, jacobian);
      for (int j = 0; j < 7; ++j) {
        Eigen::VectorXd qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        forward_kinematics(model, data, qp);
        const Eigen::Isometry3d plus = link_pose(model, data, link);
        forward_kinematics(model, data, qm);
        const Eigen::Isometry3d minus = link_pose(model, data, link);
        numeric.col(j).head<3>() = (plus.translation() - minus.translation()) / (2 * h);
        numeric.col(j).tail<3>() = rotation_difference(plus.linear(), minus.linear()) / (2 * h);
      }
      ASSERT_TRUE(CompareMatrices(jacobian, numeric, 1e-8)) << name << " trial " << trial;
    }
  }
}

// J̇ q̇ is the derivative of J along q̇: (J(q + h q̇) − J(q − h q̇)) q̇ / 2h, at joint speeds up to
// the velocity limits (the operational-space law's drift term at self-motion speed).
TEST_F(PandaKinematics, BiasAccelerationIsJacobianDerivativeAlongVelocity) {
  const double h = 1e-6;
  const Eigen::VectorXd v_max = model.velocity_limits();
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Eigen::MatrixXd plus(6, 7), minus(6, 7);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_q();
    Eigen::VectorXd v(7);
    for (int j = 0; j < 7; ++j)
      v[j] = unit(rng) * v_max[j];
    for (const std::string name : {"panda_link8", "panda_link4", "panda_link2"}) {
      const int link = model.link_index(name);
      forward_kinematics(model, data, q + h * v);
      link_jacobian(model, data, link, plus);
      forward_kinematics(model, data, q - h * v);
      link_jacobian(model, data, link, minus);
      const Vector6d numeric = (plus - minus) * v / (2 * h);
      forward_kinematics(model, data, q);
      const Vector6d analytic = link_bias_acceleration(model, data, link, v);
      ASSERT_TRUE(CompareMatrices(analytic, numeric, 1e-6)) << name << " trial " << trial;
    }
  }
}

// The planar 3R arm at constant joint speeds: each segment's tip turns at the sum of the speeds
// before it, so the tip's acceleration is the sum of the segments' centripetal terms.
TEST(PlanarArm, BiasAccelerationIsTheCentripetalClosedForm) {
  const Model model = load_urdf(test::source_path("tests/data/planar_3r.urdf"));
  Data data(model);
  const double l1 = 1.0, l2 = 0.8, l3 = 0.6;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> speed(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const Eigen::Vector3d v(speed(rng), speed(rng), speed(rng));
    const double w1 = v[0], w12 = v[0] + v[1], w123 = v[0] + v[1] + v[2];
    const double s1 = q[0], s12 = q[0] + q[1], s123 = q[0] + q[1] + q[2];
    Vector6d expected = Vector6d::Zero();
    expected.head<2>() = -w1 * w1 * l1 * Eigen::Vector2d(std::cos(s1), std::sin(s1)) -
                         w12 * w12 * l2 * Eigen::Vector2d(std::cos(s12), std::sin(s12)) -
                         w123 * w123 * l3 * Eigen::Vector2d(std::cos(s123), std::sin(s123));
    forward_kinematics(model, data, q);
    const Vector6d bias = link_bias_acceleration(model, data, model.link_index("ee"), v);
    EXPECT_TRUE(CompareMatrices(bias, expected, 1e-12)) << "trial " << trial;
  }
}

TEST_F(PandaKinematics, PointJacobianMatchesFiniteDifferences) {
  const double h = 1e-6;
  const Eigen::Vector3d offset(0.03, 0.05, -0.02);
  const int link = model.link_index("panda_link5");
  Eigen::MatrixXd jacobian(3, 7), world(3, 7), numeric(3, 7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q();
    forward_kinematics(model, data, q);
    point_jacobian(model, data, link, offset, jacobian);
    world_point_jacobian(model, data, link, link_pose(model, data, link) * offset, world);
    EXPECT_TRUE(CompareMatrices(jacobian, world, 1e-15));
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      forward_kinematics(model, data, qp);
      const Eigen::Vector3d plus = link_pose(model, data, link) * offset;
      forward_kinematics(model, data, qm);
      const Eigen::Vector3d minus = link_pose(model, data, link) * offset;
      numeric.col(j) = (plus - minus) / (2 * h);
    }
    ASSERT_TRUE(CompareMatrices(jacobian, numeric, 1e-8)) << "trial " << trial;
    // Joints after link 5 do not move it.
    EXPECT_TRUE(CompareMatrices(jacobian.rightCols<2>(), Eigen::MatrixXd::Zero(3, 2), 0));
  }
}

TEST_F(PandaKinematics, BaseLinkDoesNotMove) {
  forward_kinematics(model, data, random_q());
  Eigen::MatrixXd jacobian(6, 7);
  link_jacobian(model, data, model.link_index("panda_link0"), jacobian);
  EXPECT_TRUE(CompareMatrices(jacobian, Eigen::MatrixXd::Zero(6, 7), 0));
  EXPECT_TRUE(link_pose(model, data, model.link_index("panda_link0"))
                  .isApprox(Eigen::Isometry3d::Identity()));
}

TEST(PlanarArm, PoseAndJacobianAreTheClosedForm) {
  const Model model = load_urdf(test::source_path("tests/data/planar_3r.urdf"));
  Data data(model);
  const double l1 = 1.0, l2 = 0.8, l3 = 0.6;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const double s1 = q[0], s12 = q[0] + q[1], s123 = q[0] + q[1] + q[2];
    forward_kinematics(model, data, q);
    const int ee = model.link_index("ee");
    const Eigen::Vector3d expected(l1 * std::cos(s1) + l2 * std::cos(s12) + l3 * std::cos(s123),
                                   l1 * std::sin(s1) + l2 * std::sin(s12) + l3 * std::sin(s123), 0);
    EXPECT_TRUE(CompareMatrices(link_pose(model, data, ee).translation(), expected, 1e-12));
    Eigen::MatrixXd jacobian(6, 3), closed_form = Eigen::MatrixXd::Zero(6, 3);
    link_jacobian(model, data, ee, jacobian);
    closed_form.row(0) << -expected.y(), -(l2 * std::sin(s12) + l3 * std::sin(s123)),
        -l3 * std::sin(s123);
    closed_form.row(1) << expected.x(), l2 * std::cos(s12) + l3 * std::cos(s123),
        l3 * std::cos(s123);
    closed_form.row(5) << 1, 1, 1;
    EXPECT_TRUE(CompareMatrices(jacobian, closed_form, 1e-12));
  }
}

TEST(MixedJoints, PrismaticAndContinuousJointsMoveAsTheyShould) {
  UrdfOptions options;
  options.package_path.push_back(test::source_path("assets"));
  const Model model = load_urdf(test::source_path("tests/data/mixed_joints.urdf"), options);
  Data data(model);
  Eigen::VectorXd q(3);
  q << 0.25, M_PI / 2, 0.0;
  forward_kinematics(model, data, q);
  // Slide 0.25 along x, then the arm turned by π/2: the tip is 0.4 along +y.
  const Eigen::Vector3d tip = link_pose(model, data, model.link_index("tip")).translation();
  EXPECT_TRUE(CompareMatrices(tip, Eigen::Vector3d(0.25, 0.4, 0.15), 1e-12));
  Eigen::MatrixXd jacobian(6, 3);
  link_jacobian(model, data, model.link_index("tip"), jacobian);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 3);
  expected.col(0).head<3>() = Eigen::Vector3d::UnitX();  // prismatic along x
  expected.col(1) << -0.4, 0, 0, 0, 0, 1;                // spin about z
  EXPECT_TRUE(CompareMatrices(jacobian, expected, 1e-12));
}

}  // namespace
}  // namespace nsq::core
