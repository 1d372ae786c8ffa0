// The held task at speed and within the limits (issue 14): the operational-space law is exact
// with J̇_P q̇, null-space terms never reach the end effector, the joint-limit scale keeps the
// bounds one step ahead, the null-space brake takes no other joint past its speed bounds, the
// override brakes through the braked joints' own motors and returns a joint pushed near its
// position limit, the torque rate stays within its limit, and safety priority yields smoothly.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>

#include "core/avoidance_controller.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::CompareMatrices;

class HeldTask : public ::testing::Test {
 protected:
  Model model = load_urdf(test::panda_urdf());
  int ee = model.link_index("panda_link8");
  int link4 = model.link_index("panda_link4");
  ControllerData data{model};
  ControllerOptions options;
  std::mt19937 rng{14};
  std::uniform_real_distribution<double> unit{-1.0, 1.0};

  void SetUp() override {
    options.torque_limits = Eigen::VectorXd::Constant(7, 1e12);  // nothing clamps
  }
  // The Panda's position and velocity limits (the URDF's) and acceleration limits (PANDA.md
  // §1.3) for the joint bounds.
  void use_panda_limits() {
    options.limits.lower = model.lower_limits();
    options.limits.upper = model.upper_limits();
    options.limits.velocity = model.velocity_limits();
    options.limits.acceleration = Eigen::VectorXd(7);
    options.limits.acceleration << 15, 7.5, 10, 12.5, 15, 20, 20;
  }
  // A random configuration at least `margin` (rad) inside every position limit.
  Eigen::VectorXd random_configuration_inside(double margin) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    return q.array()
        .max(model.lower_limits().array() + margin)
        .min(model.upper_limits().array() - margin)
        .matrix();
  }
  Eigen::VectorXd random_velocity(double fraction) {
    Eigen::VectorXd v(7);
    for (int i = 0; i < 7; ++i)
      v[i] = fraction * unit(rng) * model.joints[i].velocity_limit;
    return v;
  }
  // The override alone: the Panda's limits, the null-space bounds at the limits, no damping of
  // the joint speeds (the task's or the null space's) that would brake them first.
  void use_override_alone() {
    use_panda_limits();
    options.limits.external_torque_filter = 0.0;
    options.limits.velocity_fraction = 1.0;
    options.kd_position = options.kd_orientation = 0.0;
    options.null_damping = options.null_inertia_damping = 0.0;
  }
  // A state the override must brake: a random pose, joints 1 and 6 at 0.995 of their velocity
  // limits (opposite ways), the task held there; returns this tick's torque without the
  // override, which is also made the last torque (so the override's is all that changes, and
  // the rate clamp allows 0.99 N·m of it per joint).
  Eigen::VectorXd override_state(Eigen::VectorXd& q, Eigen::VectorXd& v, double dt) {
    q = random_configuration_inside(0.3);
    v = random_velocity(0.3);
    v[0] = 0.995 * model.velocity_limits()[0];
    v[5] = -0.995 * model.velocity_limits()[5];
    hold_current_pose(model, ee, data, q);
    ControllerOptions without = options;
    without.limits.override_fraction = 0.0;
    without.limits.torque_rate = 0.0;
    compute_control(model, ee, without, data, q, v, {}, dt);
    data.tau_previous = data.tau;
    return data.tau;
  }
  // The end-effector acceleration the model predicts under τ at (q, q̇):
  // J_P A⁻¹ (τ − h − g) + J̇_P q̇.
  Vector6d predicted_acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& tau) {
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::VectorXd accel =
        compute_mass_matrix(model, d).llt().solve(tau - compute_nonlinear_effects(model, d, v));
    Eigen::MatrixXd j(6, 7);
    link_jacobian(model, d, ee, j);
    return j * accel + link_bias_acceleration(model, d, ee, v);
  }
  // A pair at link 4 with a random normal and distance inside ρ_0.
  LinkProximity random_pair(const Eigen::VectorXd& q) {
    Data d(model);
    forward_kinematics(model, d, q);
    LinkProximity p;
    p.link = link4;
    p.obstacle = 0;
    p.distance = 0.01 + 0.13 * (0.5 + 0.5 * unit(rng));
    p.normal = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    p.p_link = link_pose(model, d, link4) * Eigen::Vector3d(0.05 * unit(rng), 0.05 * unit(rng), 0);
    p.p_obstacle = p.p_link - p.distance * p.normal;
    return p;
  }
};

// The decoupling the comparison rests on: at 1 000 random states with joint speeds up to the
// velocity limits, a random null-space torque added to the command, the end effector
// accelerates exactly as the task commands. Without J̇_P q̇ the error is of order |q̇|² (m/s²).
TEST_F(HeldTask, EndEffectorAccelerationIsTheCommandAtAnySpeed) {
  std::normal_distribution<double> torque(0.0, 20.0);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const Eigen::VectorXd v = random_velocity(1.0);
    // A target a few millimetres off, so that a_P is not zero.
    forward_kinematics(model, data.dynamics, q);
    data.target = link_pose(model, data.dynamics, ee);
    data.target.translation() += 0.003 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    options.mode = trial % 2 ? AvoidanceMode::kProjected : AvoidanceMode::kUnprojected;
    compute_control(model, ee, options, data, q, v, {random_pair(q), random_pair(q)});
    Eigen::VectorXd extra(7);
    for (int i = 0; i < 7; ++i)
      extra[i] = torque(rng);
    const Eigen::VectorXd tau = data.tau + data.projector.transpose * extra;
    const Vector6d error = predicted_acceleration(q, v, tau) - data.task_acceleration;
    const double scale = std::max(1.0, data.task_acceleration.norm());
    worst = std::max(worst, error.norm() / scale);
    ASSERT_LT(error.norm(), 1e-9 * scale) << "trial " << trial;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

// A task scaled to the joint bounds (strict priority, recovering from a push: its error beyond the
// clamp) still cancels the drift term: at random states with joint speeds up to 0.8 of the
// velocity limits and a target 5 cm off, the end effector accelerates along the commanded a_P,
// ẍ = c a_P with c in [recovery_share, 1], whatever J̇_P q̇ is. Scaled with the rest of the task
// the cancellation left (1 − c) J̇_P q̇, quadratic in the speed, which fed back on the task's
// return (poses_and_links_safety variant 196 with yield_speed 0.1: joint 7 at 3.7 times its
// velocity limit).
TEST_F(HeldTask, ATaskScaledToTheBoundsStillCancelsTheDriftTerm) {
  use_panda_limits();
  options.limits.torque_rate = 0.0;
  options.limits.override_fraction = 0.0;
  options.limits.external_torque_filter = 0.0;
  int scaled = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd q = random_configuration_inside(0.3);
    const Eigen::VectorXd v = random_velocity(0.8);
    forward_kinematics(model, data.dynamics, q);
    data.target = link_pose(model, data.dynamics, ee);
    data.target.translation() +=
        0.05 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    compute_control(model, ee, options, data, q, v, {}, 1e-3);
    if (data.saturated) continue;  // a clamped torque is not the law
    const Vector6d x_ddot = predicted_acceleration(q, v, data.tau);
    const Vector6d& a_p = data.task_acceleration;
    const double c = x_ddot.dot(a_p) / a_p.squaredNorm();
    ASSERT_LT((x_ddot - c * a_p).norm(), 1e-9 * std::max(1.0, a_p.norm())) << "trial " << trial;
    EXPECT_GE(c, options.limits.recovery_share - 1e-9) << "trial " << trial;
    EXPECT_LE(c, 1.0 + 1e-9) << "trial " << trial;
    if (c < 0.999) ++scaled;
  }
  EXPECT_GT(scaled, 30);  // the scaling acted
}

// Under the kinematic projector the same law is not decoupled (J_P A⁻¹ N_Pᵀ ≠ 0): the test
// above could fail, and does, with it.
TEST_F(HeldTask, KinematicProjectorIsNotDecoupled) {
  options.projector = ProjectorKind::kKinematic;
  const Eigen::VectorXd q = test::panda_ready();
  hold_current_pose(model, ee, data, q);
  compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {});
  Eigen::VectorXd extra = Eigen::VectorXd::Zero(7);
  extra[0] = 10.0;
  extra[3] = -10.0;
  const Vector6d error = predicted_acceleration(q, Eigen::VectorXd::Zero(7),
                                                data.tau + data.projector.transpose * extra) -
                         data.task_acceleration;
  EXPECT_GT(error.norm(), 1e-3);
}

// With the limits on, whatever the field asks, the joint accelerations the model predicts stay
// within their bounds, so the velocity one horizon ahead stays within its fraction of the limit.
TEST_F(HeldTask, LimitScaleKeepsAccelerationAndVelocityBounds) {
  use_panda_limits();
  options.limits.torque_rate = 0.0;             // this test is about the kinematic bounds
  options.limits.external_torque_filter = 0.0;  // its "plant" does not move between ticks
  options.field.gain = 0.05;                    // a field 25 times the Fig. 5 one
  int scaled = 0, checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd q = random_configuration_inside(0.1);
    hold_current_pose(model, ee, data, q);
    // A self-motion at up to half the velocity limits: the end effector still.
    compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {}, 1e-3);
    const Eigen::VectorXd z = data.projector.joint_basis.col(0);
    const Eigen::VectorXd v =
        0.5 * unit(rng) * z / (z.cwiseAbs().array() / model.velocity_limits().array()).maxCoeff();
    const long infeasible = data.infeasible_ticks;
    compute_control(model, ee, options, data, q, v, {random_pair(q)}, 1e-3);
    if (data.infeasible_ticks > infeasible) continue;  // counted; checked below
    if (data.limit_scale < 1.0) ++scaled;
    ++checked;
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::VectorXd accel = compute_mass_matrix(model, d).llt().solve(
        data.tau - compute_nonlinear_effects(model, d, v));
    for (int i = 0; i < 7; ++i) {
      const double a_max = options.limits.acceleration_fraction * options.limits.acceleration[i];
      const double v_max = options.limits.velocity_fraction * options.limits.velocity[i];
      // The damping is not scaled: allow its share on top of the bound.
      const double damping = options.null_inertia_damping * std::abs(v[i]) + 1e-6;
      EXPECT_LE(std::abs(v[i] + options.limits.horizon * accel[i]), v_max + damping * 0.01)
          << "joint " << i << " trial " << trial;
      EXPECT_LE(std::abs(accel[i]), a_max + damping) << "joint " << i << " trial " << trial;
    }
  }
  // The test exercised the scale. Where no scale keeps every bound (a joint moving fast towards
  // its position limit, say) the tick is counted in infeasible_ticks and not checked here.
  EXPECT_GT(scaled, 30);
  EXPECT_GT(checked, 100);
}

// τ̂_ext: on a plant that is the controller's own model plus a constant joint torque the
// model does not know (q̈ = A⁻¹ (τ + τ_ext − h − g) at the state a step starts from, explicit
// Euler), the estimate converges to that torque at the filter's rate: after 40 time constants
// what is left is e⁻⁴⁰ of it.
TEST_F(HeldTask, ExternalTorqueEstimateConvergesToTheUnknownTorque) {
  options.torque_limits = model.effort_limits();
  Eigen::VectorXd q = test::panda_ready();
  hold_current_pose(model, ee, data, q);
  reset_torque_history(model, options, data);
  Eigen::VectorXd external(7);
  external << 2.0, -1.5, 1.0, 0.5, -0.3, 0.2, 0.1;  // N·m
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  const double dt = 1e-3;
  const int ticks = static_cast<int>(40 * options.limits.external_torque_filter / dt) + 1;
  Data plant(model);
  for (int k = 0; k < ticks; ++k) {
    compute_control(model, ee, options, data, q, v, {}, dt);
    forward_kinematics(model, plant, q);
    const Eigen::VectorXd accel =
        compute_mass_matrix(model, plant)
            .llt()
            .solve(data.tau + external - compute_nonlinear_effects(model, plant, v));
    v += dt * accel;
  }
  compute_control(model, ee, options, data, q, v, {}, dt);  // sees the last step
  EXPECT_TRUE(CompareMatrices(data.tau_external, external, 1e-9));
  // Without the estimate the bounds see nothing of it.
  options.limits.external_torque_filter = 0.0;
  reset_torque_history(model, options, data);
  compute_control(model, ee, options, data, q, v, {}, dt);
  EXPECT_EQ(data.tau_external.norm(), 0.0);
}

// The inertia-shaped damping: at a pure self-motion velocity v (J_P v = 0) it adds exactly the
// joint acceleration −K_N v, whatever the inertia (A⁻¹ N̄_Pᵀ A v = N̄_P v = v).
TEST_F(HeldTask, InertiaDampingDeceleratesSelfMotionAtItsRate) {
  options.null_damping = 0.0;
  const Eigen::VectorXd q = test::panda_ready();
  hold_current_pose(model, ee, data, q);
  compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {});
  const Eigen::VectorXd v = 0.8 * data.projector.joint_basis.col(0);
  Data d(model);
  forward_kinematics(model, d, q);
  const Eigen::MatrixXd a = compute_mass_matrix(model, d);
  const Eigen::VectorXd h_plus_g = compute_nonlinear_effects(model, d, v);
  const auto acceleration = [&](double rate) {
    options.null_inertia_damping = rate;
    compute_control(model, ee, options, data, q, v, {});
    return Eigen::VectorXd(a.llt().solve(data.tau - h_plus_g));
  };
  const Eigen::VectorXd undamped = acceleration(0.0);
  EXPECT_TRUE(CompareMatrices(acceleration(7.0) - undamped, -7.0 * v, 1e-9));
  EXPECT_TRUE(CompareMatrices(acceleration(20.0) - undamped, -20.0 * v, 1e-9));
}

// The override's position limit: a joint a push has left within half the position margin of its
// limit (at rest) is accelerated back at the acceleration limit; one within the margin but
// outside that half is left alone (the null-space bounds keep it from moving further).
TEST_F(HeldTask, OverrideReturnsAJointPushedNearItsPositionLimit) {
  use_panda_limits();
  options.limits.external_torque_filter = 0.0;
  const double margin = options.limits.position_margin;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  struct Case {
    int joint;
    bool upper;       // near the upper limit, else the lower
    double offset;    // rad from the limit, inwards
    double returned;  // the joint's expected acceleration, rad/s²
  };
  const Case cases[] = {{0, true, 0.2 * margin, -15.0},  // joint 1, minus its acceleration limit
                        {3, false, 0.2 * margin, 12.5},  // joint 4
                        {0, true, 0.8 * margin, 0.0},
                        {3, false, 0.8 * margin, 0.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE("joint " + std::to_string(c.joint + 1) + " at " + std::to_string(c.offset));
    Eigen::VectorXd q = test::panda_ready();
    q[c.joint] = c.upper ? model.upper_limits()[c.joint] - c.offset
                         : model.lower_limits()[c.joint] + c.offset;
    hold_current_pose(model, ee, data, q);
    compute_control(model, ee, options, data, q, v, {});
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::VectorXd accel = compute_mass_matrix(model, d).llt().solve(
        data.tau - compute_nonlinear_effects(model, d, v));
    EXPECT_NEAR(accel[c.joint], c.returned, 1e-6);
    if (c.returned == 0.0) {
      EXPECT_EQ(data.tau_override.norm(), 0.0);
    }
  }
}

// The speeds joint i may have at q (DESIGN.md §10): `fraction` of its velocity limit and the
// speed it can still stop from before `margin` from its position limits, braking at half the
// allowed deceleration.
void speed_bounds(const JointLimitOptions& limits, int i, double q, double fraction, double margin,
                  double& lo, double& hi) {
  const double braking = 0.5 * limits.acceleration_fraction * limits.acceleration[i];
  hi = std::min(fraction * limits.velocity[i],
                std::sqrt(2.0 * braking * std::max(0.0, limits.upper[i] - margin - q)));
  lo = std::max(-fraction * limits.velocity[i],
                -std::sqrt(2.0 * braking * std::max(0.0, q - limits.lower[i] - margin)));
}

// The null-space brake of a joint coasting into its position limit takes no other joint past its
// acceleration bounds: at random poses, joint 1 (or 4) moving in a self-motion towards its lower
// limit faster than it can stop before the margin, every joint whose acceleration kept its bounds
// without the brake keeps them with it. Where the null space barely moves the braked joint, the
// least-squares brake alone asked the others for several times their limits
// (held/wrist_crush.yaml: joints 2, 5 and 6 at 50-70 rad/s²); scaled to the speed bounds only,
// near q2 = 0 joints 1 and 3 were whipped at 200 rad/s² into a velocity reflex.
TEST_F(HeldTask, NullSpaceBrakeKeepsTheOtherJointsAccelerationBounds) {
  use_panda_limits();
  options.limits.torque_rate = 0.0;
  options.limits.external_torque_filter = 0.0;
  options.limits.override_fraction = 0.0;  // the brake alone
  const double margin = options.limits.position_margin;
  int braked = 0, held_back = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int joint = trial % 2 == 0 ? 0 : 3;
    Eigen::VectorXd q = random_configuration_inside(0.3);
    q[joint] = model.lower_limits()[joint] + margin + 0.01;
    hold_current_pose(model, ee, data, q);
    compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {}, 1e-3);
    Eigen::VectorXd v = data.projector.joint_basis.col(0);
    if (!(std::abs(v[joint]) > 1e-3)) continue;
    v *= -0.6 / v[joint];  // 0.6 rad/s towards the lower limit: more than it can stop from
    if ((v.cwiseAbs().array() > 0.8 * model.velocity_limits().array()).any()) continue;
    compute_control(model, ee, options, data, q, v, {}, 1e-3);
    if (data.tau_brake.norm() == 0.0) continue;
    ++braked;
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::MatrixXd a = compute_mass_matrix(model, d);
    const Eigen::VectorXd accel = a.llt().solve(data.tau - compute_nonlinear_effects(model, d, v));
    const Eigen::VectorXd brake = a.llt().solve(data.tau_brake);
    bool at_bound = false;
    for (int i = 0; i < 7; ++i) {
      const double lo = data.accel_bound_lo[i], hi = data.accel_bound_hi[i];
      const double before = accel[i] - brake[i];
      if (before < lo || before > hi) continue;  // a joint the brake is for
      const double tolerance = 1e-9 * (1.0 + std::abs(accel[i]));
      EXPECT_GE(accel[i], lo - tolerance) << "joint " << i + 1 << " trial " << trial;
      EXPECT_LE(accel[i], hi + tolerance) << "joint " << i + 1 << " trial " << trial;
      if (std::abs(accel[i] - lo) < tolerance || std::abs(accel[i] - hi) < tolerance)
        at_bound = true;
    }
    if (at_bound) ++held_back;
  }
  // The test exercised the brake, and the cases where the whole brake would have taken another
  // joint past its bounds (it is then held at that bound).
  EXPECT_GT(braked, 100);
  EXPECT_GT(held_back, 10);
}

// A joint's position bound is planned on the braking time of the slowest other joint: with
// joint 1 near its upper limit and joint 4 moving fast, joint 1's acceleration bound is the one
// that takes it one horizon ahead to min(0.9 of its velocity limit, sqrt(2 b_1 room),
// 2 room / T_4), T_4 = |q̇_4| / b_4, b_i half the allowed deceleration (DESIGN.md §10); with the
// other joints still, its own braking alone.
TEST_F(HeldTask, PositionBoundPlansOnTheSlowestJointsBrakingTime) {
  use_panda_limits();
  const JointLimitOptions& limits = options.limits;
  Eigen::VectorXd q = test::panda_ready();
  const double room = 0.1;
  q[0] = model.upper_limits()[0] - limits.position_margin - room;
  hold_current_pose(model, ee, data, q);
  const auto braking = [&](int i) {
    return 0.5 * limits.acceleration_fraction * limits.acceleration[i];
  };
  for (const double v4 : {0.0, 0.5, 1.5}) {
    SCOPED_TRACE("joint 4 at " + std::to_string(v4) + " rad/s");
    Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
    v[0] = 0.7;
    v[3] = v4;
    compute_control(model, ee, options, data, q, v, {}, 1e-3);
    double speed =
        std::min(limits.velocity_fraction * limits.velocity[0], std::sqrt(2.0 * braking(0) * room));
    const double others = std::abs(v4) / braking(3);  // the only other joint moving
    if (others > 0.0) speed = std::min(speed, 2.0 * room / others);
    const double expected = std::min(limits.acceleration_fraction * limits.acceleration[0],
                                     (speed - v[0]) / limits.horizon);
    EXPECT_NEAR(data.accel_bound_hi[0], expected, 1e-9);
  }
  // At 1.5 rad/s joint 4 needs 0.27 s to brake: joint 1 may then reach 0.75 rad/s (2 · 0.1 /
  // 0.27) one horizon ahead, 5 rad/s² from its 0.7 rad/s, where its own braking (to 1.16 rad/s)
  // left it the whole acceleration bound, 13.5 rad/s².
  EXPECT_NEAR(data.accel_bound_hi[0], 5.0, 1e-9);
}

// With override_motors `own`, the override brakes through the braked joints' own motors, scaled
// as a whole to their torque rate: at random poses with joints 1 and 6 past the override's share of
// their velocity limits and the torque-rate clamp binding (the last torque is this tick's without
// the override), the torque of every joint the override does not brake is unchanged and every
// braked joint gets the same share of its Δq̈, towards its bound. As A Δq̈ clamped joint by joint, a
// braked joint could be driven away from its bound (held/elbow_crush.yaml: joint 1 past its
// velocity limit).
TEST_F(HeldTask, OverrideBrakesThroughTheBrakedJointsOwnMotors) {
  use_override_alone();
  options.limits.override_all_motors = false;
  const double dt = 1e-3, fraction = options.limits.override_fraction;
  const double horizon = options.limits.horizon;
  int overridden = 0, clamped = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::VectorXd q, v;
    const Eigen::VectorXd tau_without = override_state(q, v, dt);
    compute_control(model, ee, options, data, q, v, {}, dt);
    const Eigen::VectorXd change = data.tau - tau_without;
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::MatrixXd a = compute_mass_matrix(model, d);
    const Eigen::VectorXd h = compute_nonlinear_effects(model, d, v);
    const Eigen::VectorXd accel_without = a.llt().solve(tau_without - h);
    const Eigen::VectorXd accel = a.llt().solve(data.tau - h);
    // Each joint's Δq̈ to the override's bound one horizon ahead (0 where it keeps it).
    Eigen::VectorXd wanted = Eigen::VectorXd::Zero(7);
    for (int i = 0; i < 7; ++i) {
      double lo, hi;
      speed_bounds(options.limits, i, q[i], fraction, 0.5 * options.limits.position_margin, lo, hi);
      const double a_max = options.limits.acceleration[i];
      const double upper = std::max((hi - v[i]) / horizon, -a_max) - accel_without[i];
      const double lower = std::min((lo - v[i]) / horizon, a_max) - accel_without[i];
      wanted[i] = upper < 0.0 ? upper : (lower > 0.0 ? lower : 0.0);
    }
    if (!(wanted[0] < 0.0 && wanted[5] > 0.0)) continue;  // the override not needed by both
    ++overridden;
    const double share = (accel[0] - accel_without[0]) / wanted[0];
    EXPECT_GT(share, 0.0) << "trial " << trial;
    EXPECT_LE(share, 1.0 + 1e-9) << "trial " << trial;
    for (int i = 0; i < 7; ++i) {
      if (wanted[i] == 0.0) {
        EXPECT_NEAR(change[i], 0.0, 1e-9) << "joint " << i + 1 << " trial " << trial;
      } else {
        EXPECT_NEAR(accel[i] - accel_without[i], share * wanted[i], 1e-6 * std::abs(wanted[i]))
            << "joint " << i + 1 << " trial " << trial;
      }
    }
    EXPECT_LE(change.cwiseAbs().maxCoeff(), options.limits.torque_rate * dt + 1e-9);
    if (share < 1.0 - 1e-9) ++clamped;
  }
  EXPECT_GT(overridden, 150);
  EXPECT_GT(clamped, 50);  // the rate bound the override
}

// The override with every motor (the default), in the same states as the test above: each
// joint's torque changes by at most the rate, and the joints' predicted accelerations end up at
// least as near their override bounds (every joint's, capped at ± its acceleration limit) as the
// braked joints' own motors leave them, in squared distance summed over the joints, and nearer in
// most states; where the rate does not bind, every bound is met exactly.
TEST_F(HeldTask, OverrideWithEveryMotorComesNearerTheBoundsThanTheBrakedJointsOwn) {
  use_override_alone();
  ASSERT_TRUE(options.limits.override_all_motors);
  const double dt = 1e-3, fraction = options.limits.override_fraction;
  const double horizon = options.limits.horizon, rate = options.limits.torque_rate * dt;
  int overridden = 0, nearer = 0, exact = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::VectorXd q, v;
    const Eigen::VectorXd tau_without = override_state(q, v, dt);
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::MatrixXd a = compute_mass_matrix(model, d);
    const Eigen::VectorXd h = compute_nonlinear_effects(model, d, v);
    const Eigen::VectorXd accel_without = a.llt().solve(tau_without - h);
    Eigen::VectorXd lower(7), upper(7);
    bool needed = false;
    for (int i = 0; i < 7; ++i) {
      double lo, hi;
      speed_bounds(options.limits, i, q[i], fraction, 0.5 * options.limits.position_margin, lo, hi);
      const double a_max = options.limits.acceleration[i];
      upper[i] = std::min(std::max((hi - v[i]) / horizon, -a_max), a_max);
      lower[i] = std::max(std::min((lo - v[i]) / horizon, a_max), -a_max);
      needed = needed || accel_without[i] > upper[i] || accel_without[i] < lower[i];
    }
    if (!needed) continue;
    ++overridden;
    const auto missed = [&](const Eigen::VectorXd& tau) {
      const Eigen::VectorXd accel = a.llt().solve(tau - h);
      double sum = 0.0;
      for (int i = 0; i < 7; ++i) {
        const double excess = std::max({accel[i] - upper[i], lower[i] - accel[i], 0.0});
        sum += excess * excess;
      }
      return sum;
    };
    const ControllerData before = data;  // each variant below starts from this state
    compute_control(model, ee, options, data, q, v, {}, dt);
    const Eigen::VectorXd every = data.tau;
    EXPECT_LE((every - tau_without).cwiseAbs().maxCoeff(), rate + 1e-9) << "trial " << trial;
    ControllerOptions own = options;
    own.limits.override_all_motors = false;
    data = before;
    compute_control(model, ee, own, data, q, v, {}, dt);
    const double missed_every = missed(every), missed_own = missed(data.tau);
    EXPECT_LE(missed_every, missed_own + 1e-9) << "trial " << trial;
    if (missed_every < 0.5 * missed_own) ++nearer;
    // Unbounded in rate, every motor meets every bound.
    ControllerOptions free = options;
    free.limits.torque_rate = 0.0;
    data = before;
    compute_control(model, ee, free, data, q, v, {}, dt);
    if (missed(data.tau) < 1e-6) ++exact;
  }
  EXPECT_GT(overridden, 150);
  EXPECT_GT(nearer, overridden / 2);
  EXPECT_GT(exact, overridden * 9 / 10);
}

// The commanded torque never changes by more than the rate times dt, from the torque at rest.
TEST_F(HeldTask, TorqueRateStaysWithinItsLimit) {
  options.torque_limits = model.effort_limits();
  options.field.gain = 0.05;
  const Eigen::VectorXd q = test::panda_ready();
  hold_current_pose(model, ee, data, q);
  reset_torque_history(model, options, data);
  Eigen::VectorXd previous = data.tau_previous;
  const double dt = 1e-3;
  bool limited = false;
  for (int k = 0; k < 200; ++k) {
    compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {random_pair(q)}, dt);
    EXPECT_LE((data.tau - previous).cwiseAbs().maxCoeff(), options.limits.torque_rate * dt + 1e-12)
        << "tick " << k;
    limited = limited || data.rate_limited || data.limit_scale < 1.0;
    previous = data.tau;
  }
  EXPECT_TRUE(limited);
}

// Safety priority: no activation above the critical distance, a smooth rise below it; at full
// activation the task no longer pushes the link towards the obstacle.
TEST_F(HeldTask, SafetyActivationIsSmoothAndRemovesTheTaskPush) {
  options.priority.priority = Priority::kSafety;
  const Eigen::VectorXd q = test::panda_ready();
  hold_current_pose(model, ee, data, q);
  LinkProximity pair = random_pair(q);
  double previous = 0.0;
  for (double rho = 0.06; rho > 0.0; rho -= 0.001) {
    pair.distance = rho;
    compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {pair});
    const double lambda = data.active.at(0).activation;
    if (rho >= options.priority.critical_distance) {
      EXPECT_EQ(lambda, 0.0);
    }
    EXPECT_GE(lambda, previous);
    EXPECT_LE(lambda - previous, 0.16);  // C¹ smoothstep over 20 steps: at most 1.5/20 a step
    previous = lambda;
  }
  EXPECT_EQ(previous, 1.0);
  options.priority.priority = Priority::kStrict;
  compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {pair});
  EXPECT_EQ(data.active.at(0).activation, 0.0);
}

// The normal acceleration of a pair's link point under τ at rest (q̇ = 0): n · J A⁻¹ (τ − g).
double normal_acceleration(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& tau,
                           const LinkProximity& pair) {
  Data d(model);
  forward_kinematics(model, d, q);
  const Eigen::VectorXd accel = compute_mass_matrix(model, d).llt().solve(
      tau - compute_gravity(model, d, Eigen::Vector3d(0, 0, -9.81)));
  Eigen::MatrixXd j(3, model.nq());
  world_point_jacobian(model, d, pair.link, pair.p_link, j);
  return pair.normal.dot(j * accel);
}

// Safety priority, fully activated pairs at rest: the yield holds every pair's normal
// acceleration at least at ρ̈_d = 2ω·min(ω(ρ_c − ρ)/2, v_s) (3 m/s² here), exactly where it
// pushes (f > 0) and above where another pair's push already does (complementarity), solved
// for the pairs together; the joint limits are off so that nothing scales the command.
TEST_F(HeldTask, SafetyYieldHoldsEveryActivatedPairsNormalAcceleration) {
  options.priority.priority = Priority::kSafety;
  options.limits = JointLimitOptions{};
  const Eigen::VectorXd q = test::panda_ready();
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(7);
  const double desired = 2.0 * options.priority.yield_bandwidth * options.priority.yield_speed;
  ASSERT_LT(desired, options.priority.yield_acceleration);
  int pushing = 0;
  for (int trial = 0; trial < 50; ++trial) {
    hold_current_pose(model, ee, data, q);
    LinkProximity a = random_pair(q), b = random_pair(q);
    b.link = model.link_index("panda_link6");
    b.obstacle = 1;
    a.distance = 0.012;
    b.distance = 0.015;
    Data d(model);
    forward_kinematics(model, d, q);
    b.p_link = link_pose(model, d, b.link) * Eigen::Vector3d(0.03 * unit(rng), 0.03 * unit(rng), 0);
    compute_control(model, ee, options, data, q, rest, {a, b});
    ASSERT_EQ(data.active.size(), 2u);
    ASSERT_EQ(data.limit_scale, 1.0);
    for (int i = 0; i < 2; ++i) {
      const LinkProximity& pair = i == 0 ? a : b;
      const LinkAvoidance& out = data.active[i];
      EXPECT_EQ(out.activation, 1.0);
      const double accel = normal_acceleration(model, q, data.tau, pair);
      EXPECT_NEAR(out.yield_acceleration, accel, 1e-6);
      EXPECT_GE(accel, desired - 1e-6) << "trial " << trial << " pair " << i;
    }
    // Where the yield pushes, it pushes no more than it must: some pair sits at ρ̈_d.
    const double least = std::min(normal_acceleration(model, q, data.tau, a),
                                  normal_acceleration(model, q, data.tau, b));
    if (data.tau_direct.norm() > 0) {
      ++pushing;
      EXPECT_NEAR(least, desired, 1e-6) << "trial " << trial;
    }
  }
  EXPECT_GT(pushing, 25);
}

// The yield is an acceleration, bounded by a_max however close the obstacle, where Khatib's
// field grows to kN: at a millimetre the link point accelerates away at a_max, no more.
TEST_F(HeldTask, SafetyYieldAccelerationIsBoundedNearContact) {
  options.priority.priority = Priority::kSafety;
  options.priority.yield_speed = 1.0;  // the return's speed cap out of the way: ω²(ρ_c − ρ) > a_max
  options.limits = JointLimitOptions{};
  const Eigen::VectorXd q = test::panda_ready();
  for (double rho : {0.015, 0.005, 0.001}) {
    hold_current_pose(model, ee, data, q);
    LinkProximity pair = random_pair(q);
    pair.distance = rho;
    compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {pair});
    const LinkAvoidance& out = data.active.at(0);
    EXPECT_NEAR(normal_acceleration(model, q, data.tau, pair), options.priority.yield_acceleration,
                1e-6)
        << rho;
    if (rho == 0.001) {
      EXPECT_GT(out.raw_force.norm(), 1000.0);
    }
  }
}

// The activation plans with the closing speed: an obstacle closing at 0.2 m/s activates the
// pair 5 mm earlier (ρ̇²/2a_max at 4 m/s²) than a still one at the same distance, and the
// distance rate is the change of the distance from tick to tick.
TEST_F(HeldTask, SafetyActivationStartsEarlierForAClosingObstacle) {
  options.priority.priority = Priority::kSafety;
  const Eigen::VectorXd q = test::panda_ready();
  hold_current_pose(model, ee, data, q);
  reset_torque_history(model, options, data);
  LinkProximity pair = random_pair(q);
  const double dt = 1e-3, speed = 0.2;
  for (pair.distance = 0.06; pair.distance > 0.042; pair.distance -= speed * dt)
    compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {pair}, dt);
  const LinkAvoidance closing = data.active.at(0);
  EXPECT_NEAR(closing.distance_rate, -speed, 1e-3);
  const double stopping = speed * speed / (2.0 * options.priority.yield_acceleration);
  const double x = (options.priority.critical_distance - (closing.distance - stopping)) /
                   options.priority.transition;
  EXPECT_NEAR(closing.activation, x * x * (3.0 - 2.0 * x), 0.01);
  // The same distance, the obstacle still (a first tick: the link's own speed, 0).
  reset_torque_history(model, options, data);
  pair.distance = closing.distance;
  compute_control(model, ee, options, data, q, Eigen::VectorXd::Zero(7), {pair}, dt);
  EXPECT_EQ(data.active.at(0).activation, 0.0);
  EXPECT_GT(closing.activation, 0.05);
}

// Safety priority with the Panda's joint bounds, at 300 random states with joint speeds up to
// 0.95 of the velocity limits (so that velocity and position bounds bind; the states no bounds
// can brake in time skipped): the yield keeping the joint bounds itself (yield_joint_bounds, the
// default) leaves every joint's acceleration under the command within its bounds (or where the
// drift cancellation alone has it), with no limit scale (s = 1): exactly in 195 of the 226,
// elsewhere within 1 rad/s² (the 64 Gauss–Seidel sweeps of the joint rows converge slowly on the
// coupling of nearly parallel joints 1 and 3; solved exactly, by active set, the bounds held
// here but the closed loop broke more limits: a stiff hold of each velocity bound one 10 ms
// horizon ahead that the torque rate cannot follow). With the option off the limit
// scale cuts the yield, scaled as a whole, in most of these states, and in most of those the
// bounded yield accelerates the link away harder.
TEST_F(HeldTask, SafetyYieldKeepsTheJointBoundsItself) {
  options.priority.priority = Priority::kSafety;
  use_panda_limits();
  options.limits.override_fraction = 0.0;  // the yield's own bounds, not the override's
  int feasible = 0, within = 0, cut = 0, larger = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd q = random_configuration_inside(0.2);
    const Eigen::VectorXd v = random_velocity(0.95);
    LinkProximity pair = random_pair(q);
    pair.distance = 0.012;
    ControllerOptions bounded = options, scaled = options;
    scaled.priority.yield_joint_bounds = false;
    ControllerData with(model), without(model);
    hold_current_pose(model, ee, with, q);
    hold_current_pose(model, ee, without, q);
    compute_control(model, ee, bounded, with, q, v, {pair});
    compute_control(model, ee, scaled, without, q, v, {pair});
    ASSERT_EQ(with.active.size(), 1u);
    ASSERT_EQ(with.limit_scale, 1.0);
    // A state the bounds cannot brake in time (a joint faster than it can stop before its
    // position limit: one no bounded run reaches) has no acceleration within them.
    if (((with.accel_bound_hi - with.accel_bound_lo).array() < 0.0).any()) continue;
    ++feasible;
    Data d(model);
    forward_kinematics(model, d, q);
    const Eigen::MatrixXd a = compute_mass_matrix(model, d);
    const Eigen::VectorXd h_plus_g = compute_nonlinear_effects(model, d, v);
    const Eigen::VectorXd accel = a.llt().solve(with.tau - h_plus_g);
    const Eigen::VectorXd drift = a.llt().solve(with.tau_task_bias);
    double over = 0.0;  // rad/s², the farthest a joint's acceleration is outside its bounds
    for (int i = 0; i < 7; ++i) {
      over = std::max({over, std::min(with.accel_bound_lo[i], drift[i]) - accel[i],
                       accel[i] - std::max(with.accel_bound_hi[i], drift[i])});
    }
    worst = std::max(worst, over);
    if (over < 1e-6) ++within;
    if (without.limit_scale < 0.9) {
      ++cut;
      Eigen::MatrixXd j(3, 7);
      world_point_jacobian(model, d, pair.link, pair.p_link, j);
      const Eigen::VectorXd accel_scaled = a.llt().solve(without.tau - h_plus_g);
      bias_accelerations(model, d, v);
      const Eigen::Vector3d bias = world_point_bias_acceleration(model, d, pair.link, pair.p_link);
      const double normal_with = pair.normal.dot(j * accel + bias);
      const double normal_without = pair.normal.dot(j * accel_scaled + bias);
      if (normal_with > normal_without + 1e-3) ++larger;
    }
  }
  EXPECT_GT(feasible, 200);             // 226
  EXPECT_GT(within, feasible * 4 / 5);  // 195
  EXPECT_LT(worst, 1.0);                // 0.67 rad/s², against limits of 7.5-20 rad/s²
  EXPECT_GT(cut, 100);                  // 207
  EXPECT_GT(larger, cut / 2);  // 138: elsewhere the joint rows hold back the task and damping too
}

}  // namespace
}  // namespace nsq::core
