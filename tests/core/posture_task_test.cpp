// The null-space posture task (eq. 5 and the projected PD) on the Panda at seeded random states:
// eq. 5's torque lies in the range of the kinematic N_Pᵀ and exerts no end-effector force; at
// q = q_d it is −K_v q̇ for a self-motion; with one redundant joint it is the paper's formula
// typed in literally (the eigenvector found independently); through the dynamic projector it
// causes no end-effector acceleration; in the controller it is limited with the avoidance torque
// and leaves the task untouched; off by default.

#include "core/posture_task.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "core/avoidance_controller.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

class PandaPosture : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  int ee = model.link_index("panda_link8");
  Data data{model};
  std::mt19937 rng{42};
  Eigen::MatrixXd j_p{6, 7};
  Eigen::MatrixXd a{7, 7};
  Eigen::VectorXd q, q_d, v;

  // A random state: q within the limits, q_d near it (up to 0.5 rad a joint), q̇ up to 2 rad/s.
  void random_state() {
    q = test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    std::uniform_real_distribution<double> offset(-0.5, 0.5), speed(-2.0, 2.0);
    q_d = q;
    v.resize(7);
    for (int i = 0; i < 7; ++i) {
      q_d[i] += offset(rng);
      v[i] = speed(rng);
    }
    forward_kinematics(model, data, q);
    link_jacobian(model, data, ee, j_p);
    a = compute_mass_matrix(model, data);
  }
};

TEST_F(PandaPosture, PaperTorqueLiesInTheNullSpaceAndExertsNoEndEffectorForce) {
  for (int trial = 0; trial < 200; ++trial) {
    random_state();
    const NullSpaceProjector p = kinematic_projector(j_p);
    const Eigen::VectorXd tau = paper_posture_torque(p, q, q_d, v, 30.0, 5.0);
    ASSERT_GT(tau.norm(), 1e-3);
    // In the range of N_Pᵀ: N_Pᵀ τ = τ.
    EXPECT_TRUE(CompareMatrices(Eigen::MatrixXd(p.transpose) * tau, tau, 1e-12 * tau.norm()));
    // No end-effector force: the static wrench (J_Pᵀ)⁺ τ that τ would balance is 0, to 1e-12
    // of the largest a torque of that size could give (‖(J_Pᵀ)⁺‖ ‖τ‖, large near singularities).
    const Eigen::MatrixXd jt_pinv =
        j_p.transpose().completeOrthogonalDecomposition().pseudoInverse();
    const double scale = jt_pinv.jacobiSvd().singularValues()[0] * tau.norm();
    EXPECT_TRUE(CompareMatrices(jt_pinv * tau, Eigen::VectorXd::Zero(6), 1e-12 * scale));
  }
}

TEST_F(PandaPosture, PaperTorqueAtThePostureIsMinusKvTimesTheSelfMotion) {
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const NullSpaceProjector p = kinematic_projector(j_p);
    // A self-motion (J_P q̇ = 0): its damping passes N_Pᵀ whole.
    const Eigen::VectorXd self_motion = 1.5 * p.joint_basis.col(0);
    EXPECT_TRUE(CompareMatrices(paper_posture_torque(p, q, q, self_motion, 30.0, 5.0),
                                -5.0 * self_motion, 1e-12));
    // Any q̇: the damping is projected, −K_v N_Pᵀ q̇.
    EXPECT_TRUE(CompareMatrices(paper_posture_torque(p, q, q, v, 30.0, 5.0),
                                -5.0 * Eigen::MatrixXd(p.transpose) * v, 1e-12));
  }
}

// Eq. 5 typed in literally: Γ = K_p P_1 (P_1·(q_d − q))/|P_1·(q_d − q)| |q_d − q|, P_1 the
// eigenvector of N_Pᵀ = I − J_Pᵀ (J_Pᵀ)⁺ with eigenvalue 1, both found here without the
// library's projector.
TEST_F(PandaPosture, PaperTorqueIsEquationFiveForOneRedundantJoint) {
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const Eigen::MatrixXd jt = j_p.transpose();
    const Eigen::MatrixXd n_t =
        Eigen::MatrixXd::Identity(7, 7) - jt * jt.completeOrthogonalDecomposition().pseudoInverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(n_t);
    const Eigen::VectorXd p_1 = eigen.eigenvectors().col(6);  // the largest: 1
    ASSERT_NEAR(eigen.eigenvalues()[6], 1.0, 1e-9);
    ASSERT_NEAR(eigen.eigenvalues()[5], 0.0, 1e-9);
    const Eigen::VectorXd e = q_d - q;
    const double along = p_1.dot(e);
    const Eigen::VectorXd expected = 30.0 * p_1 * (along / std::abs(along)) * e.norm();
    const NullSpaceProjector p = kinematic_projector(j_p);
    EXPECT_TRUE(
        CompareMatrices(paper_posture_torque(p, q, q_d, Eigen::VectorXd::Zero(7), 30.0, 5.0),
                        expected, 1e-10 * expected.norm()));
  }
}

// With the error along the self-motion both forms are the same torque K_p e (kinematic).
TEST_F(PandaPosture, BothFormsAgreeOnAnErrorAlongTheSelfMotion) {
  for (int trial = 0; trial < 50; ++trial) {
    random_state();
    const NullSpaceProjector p = kinematic_projector(j_p);
    const Eigen::VectorXd target = q - 0.2 * p.joint_basis.col(0);
    const Eigen::VectorXd paper = paper_posture_torque(p, q, target, v, 30.0, 5.0);
    const Eigen::VectorXd pd = projected_pd_posture_torque(p, q, target, v, 30.0, 5.0);
    EXPECT_TRUE(CompareMatrices(paper, pd, 1e-12));
    EXPECT_TRUE(
        CompareMatrices(pd, Eigen::MatrixXd(p.transpose) * (30.0 * (target - q) - 5.0 * v), 1e-12));
  }
}

// Through the dynamically consistent projector both forms cause no end-effector acceleration:
// J_P A⁻¹ τ = 0.
TEST_F(PandaPosture, DynamicProjectorTorquesCauseNoEndEffectorAcceleration) {
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    const NullSpaceProjector p = dynamic_projector(j_p, a);
    for (PostureForm form : {PostureForm::kPaper, PostureForm::kProjectedPd}) {
      PostureTaskOptions options;
      options.form = form;
      options.target = q_d;
      options.kp = 30.0;
      options.kv = 5.0;
      const Eigen::VectorXd tau = posture_torque(options, p, q, v);
      ASSERT_GT(tau.norm(), 1e-3);
      const Eigen::VectorXd accel = j_p * a.llt().solve(tau);
      EXPECT_TRUE(CompareMatrices(accel, Eigen::VectorXd::Zero(6), 1e-10 * tau.norm()))
          << posture_form_name(form);
    }
  }
}

TEST(PostureTask, OffByDefaultAndNamedForms) {
  EXPECT_FALSE(PostureTaskOptions{}.enabled());
  EXPECT_FALSE(ControllerOptions{}.posture.enabled());
  EXPECT_EQ(parse_posture_form("paper"), PostureForm::kPaper);
  EXPECT_EQ(parse_posture_form("projected_pd"), PostureForm::kProjectedPd);
  EXPECT_FALSE(parse_posture_form("pd").has_value());
  EXPECT_DOUBLE_EQ(posture_error(Eigen::Vector3d(0.1, -0.3, 0.2), Eigen::Vector3d::Zero()), 0.3);
}

// In the controller: the posture torque joins the null-space part before the limits, so the
// command with it differs from the command without it by a torque that moves no end effector,
// and it is scaled with the avoidance torque when the joint bounds bind.
TEST_F(PandaPosture, ControllerAddsItThroughTheNullSpaceInEveryMode) {
  ControllerOptions options;
  options.torque_limits = model.effort_limits();
  options.limits.velocity = model.velocity_limits();
  const AvoidanceMode modes[] = {AvoidanceMode::kNone, AvoidanceMode::kUnprojected,
                                 AvoidanceMode::kProjected, AvoidanceMode::kFull};
  for (int trial = 0; trial < 60; ++trial) {
    random_state();
    options.mode = modes[trial % 4];
    SCOPED_TRACE(mode_name(options.mode));
    v *= 0.1;
    ControllerData without(model), with(model);
    for (ControllerData* d : {&without, &with}) {
      hold_current_pose(model, ee, *d, q);
      reset_torque_history(model, options, *d);
    }
    compute_control(model, ee, options, without, q, v, {}, 0.0);
    options.posture.target = q_d;
    compute_control(model, ee, options, with, q, v, {}, 0.0);
    options.posture.target.resize(0);
    EXPECT_TRUE(CompareMatrices(without.tau_posture, Eigen::VectorXd::Zero(7), 0.0));
    const Eigen::VectorXd expected =
        with.limit_scale * with.rate_scale *
        paper_posture_torque(with.projector, q, q_d, v, options.posture.kp, options.posture.kv);
    const Eigen::VectorXd difference = with.tau - without.tau;
    if (!with.saturated && !with.rate_limited) {
      EXPECT_TRUE(CompareMatrices(difference, expected, 1e-9 * (1.0 + expected.norm())));
    }
    const Eigen::VectorXd accel = j_p * a.llt().solve(difference);
    EXPECT_TRUE(CompareMatrices(accel, Eigen::VectorXd::Zero(6), 1e-9 * (1.0 + difference.norm())));
  }
}

}  // namespace
}  // namespace nsq::core
