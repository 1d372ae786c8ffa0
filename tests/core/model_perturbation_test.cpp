// Payloads and mass errors: the payload's gravity torque is the closed form J_cᵀ (−m g) at its
// centre of mass; mass errors stay within their bound, are seeded, and vanish at zero.

#include <gtest/gtest.h>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/model_perturbation.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

TEST(Payload, AddsItsGravityTorqueAtItsCentreOfMass) {
  const Model model = load_urdf(test::panda_urdf());
  const int ee = model.link_index("panda_link8");
  Inertial payload;
  payload.mass = 0.5;
  payload.com = Eigen::Vector3d(0.01, -0.02, 0.05);
  payload.inertia = 1e-4 * Eigen::Matrix3d::Identity();
  const Model loaded = with_payload(model, ee, payload);
  EXPECT_NEAR(loaded.total_mass(), model.total_mass() + 0.5, 1e-12);
  Data d(model), dl(loaded);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    forward_kinematics(model, d, q);
    forward_kinematics(loaded, dl, q);
    Eigen::MatrixXd j(3, 7);
    point_jacobian(model, d, ee, payload.com, j);
    const Eigen::VectorXd expected =
        compute_gravity(model, d) - j.transpose() * (0.5 * kStandardGravity);
    EXPECT_TRUE(CompareMatrices(compute_gravity(loaded, dl), expected, 1e-12)) << trial;
  }
}

TEST(MassError, IsBoundedSeededAndZeroAtZero) {
  const Model model = load_urdf(test::panda_urdf());
  const Model same = with_mass_error(model, 0.0, 1);
  const Model a = with_mass_error(model, 0.1, 7), b = with_mass_error(model, 0.1, 7);
  const Model c = with_mass_error(model, 0.1, 8);
  bool differs = false;
  for (int i = 0; i < model.nq(); ++i) {
    const double m = model.joints[i].body.mass;
    EXPECT_EQ(same.joints[i].body.mass, m);
    EXPECT_EQ(a.joints[i].body.mass, b.joints[i].body.mass);
    const double ratio = a.joints[i].body.mass / m;
    EXPECT_GE(ratio, 0.9);
    EXPECT_LE(ratio, 1.1);
    EXPECT_TRUE(
        CompareMatrices(a.joints[i].body.inertia, ratio * model.joints[i].body.inertia, 1e-15));
    differs = differs || a.joints[i].body.mass != c.joints[i].body.mass;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace nsq::core
