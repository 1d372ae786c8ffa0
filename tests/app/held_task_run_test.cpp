// Each mechanism of the held task (issue 14), switched off in turn on a closed-loop run that
// needs it: the run then breaks what the mechanism keeps (drift, a joint speed, the torque
// rate, a position limit, a contact), and keeps it with the mechanism on. The safety yield's
// mechanisms are shown without the planned escape (avoidance.escape), which would otherwise
// keep clear what the yield alone lets touch (escape_supervisor_test.cpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/files/sweep.hpp"
#include "app/sim/run.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/model_perturbation.hpp"
#include "core/nullspace_projector.hpp"
#include "csv_support.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

Scenario held(const std::string& name) {
  return load_scenario(test::source_path("tests/data/scenarios/held/" + name + ".yaml"));
}

RunSummary run(const Scenario& s, AvoidanceMode mode = AvoidanceMode::kProjected) {
  return run_scenario(s, mode, {});
}

// One column of a time series (the file timeseries.csv), by name.
std::vector<double> column(const std::string& csv, const std::string& name) {
  std::ifstream in(csv);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<double> values;
  for (const std::string& cell : test::csv_column(text.str(), name))
    values.push_back(std::stod(cell));
  return values;
}

// The run's (projected) time series in a fresh folder, named `tag`.
std::string series(const Scenario& s, const std::string& tag) {
  RunOptions options;
  options.out_dir = ::testing::TempDir() + "held_" + tag;
  run_scenario(s, AvoidanceMode::kProjected, options);
  return options.out_dir.string() + "/timeseries.csv";
}

class FastElbow : public ::testing::Test {
 protected:
  Scenario scenario = held("fast_elbow");
};

// With every mechanism on, in both modes: no reflex, within every limit, the end effector held.
TEST_F(FastElbow, EndEffectorHeldWithinTheLimits) {
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    const RunSummary s = run(scenario, mode);
    EXPECT_EQ(s.contact_steps, 0) << core::mode_name(mode);
    EXPECT_FALSE(s.reflex.has_value()) << core::mode_name(mode);
    EXPECT_LE(*s.max_joint_speed_ratio, 1.0);
    EXPECT_LE(*s.max_torque_rate_ratio, 1.0);
    EXPECT_GT(*s.max_joint_speed_ratio, 0.5);  // the arm does move fast
    EXPECT_LT(s.ee_pos_drift_max_m, 1e-3) << core::mode_name(mode);
    EXPECT_EQ(s.limit_violation_steps, 0);
  }
}

// Without J̇_P q̇ in the task the self-motion at speed moves the end effector by millimetres.
TEST_F(FastElbow, WithoutTheBiasTermTheEndEffectorDrifts) {
  scenario.controller.cancel_bias = false;
  EXPECT_GT(run(scenario).ee_pos_drift_max_m, 2e-3);
}

// Without the velocity and acceleration bounds the field drives joints past their limits.
TEST_F(FastElbow, WithoutTheJointBoundsTheVelocityLimitBreaks) {
  scenario.controller.limits.velocity.resize(0);
  scenario.controller.limits.acceleration.resize(0);
  const RunSummary s = run(scenario);
  EXPECT_GT(*s.max_joint_speed_ratio, 1.0);
  ASSERT_TRUE(s.reflex.has_value());
  EXPECT_EQ(s.reflex->limit, "velocity");
}

// Without the torque-rate mechanism the commanded torque jumps faster than the FCI allows.
TEST_F(FastElbow, WithoutTheRateLimitTheTorqueRateBreaks) {
  scenario.controller.limits.torque_rate = 0.0;
  const RunSummary s = run(scenario);
  EXPECT_GT(*s.max_torque_rate_ratio, 1.0);
  EXPECT_GT(s.limit_violation_steps, 0);
}

// A self-motion at 80 % of the velocity limits, no damping: without the position bound the arm
// coasts until a joint runs into its limit; with it the joints brake (in the null space) before
// their margin.
TEST(PositionLimit, TheJointBrakesBeforeItsLimit) {
  Scenario scenario = held("fast_elbow");
  scenario.obstacles.clear();
  scenario.controller.null_inertia_damping = 0.0;
  scenario.controller.null_damping = 0.0;
  const core::Model& model = scenario.model;
  core::Data d(model);
  core::forward_kinematics(model, d, scenario.robot.q0);
  Eigen::MatrixXd j(6, 7);
  core::link_jacobian(model, d, model.link_index("panda_link8"), j);
  Eigen::VectorXd z = core::kinematic_projector(j).joint_basis.col(0);
  z *= 0.8 / (z.cwiseAbs().array() / model.velocity_limits().array()).maxCoeff();
  scenario.robot.v0 = z;
  scenario.simulation.duration = 4.0;  // coasting, some joint gets to a limit in this time
  // The smallest distance of any joint to either of its limits over the run.
  const auto closest = [&](bool bound) {
    Scenario s = scenario;
    if (!bound) {
      s.controller.limits.lower.resize(0);
      s.controller.limits.upper.resize(0);
    }
    const std::string csv = series(s, "position_" + std::to_string(bound));
    double room = INFINITY;
    for (int i = 0; i < model.nq(); ++i) {
      for (double x : column(csv, "q" + std::to_string(i + 1)))
        room = std::min({room, model.joints[i].upper - x, x - model.joints[i].lower});
    }
    return room;
  };
  EXPECT_GT(closest(true), 0.5 * scenario.controller.limits.position_margin);
  EXPECT_LT(closest(false), 0.005);
}

// Both modes' runs of `scenario`, each checked to keep the arm within its limits (no reflex,
// no joint past its velocity limit) and to touch the obstacle or not, as `touches` says; the
// summaries (unprojected, projected) for the caller's own checks.
std::vector<RunSummary> ExpectWithinTheLimits(const Scenario& scenario, bool touches) {
  std::vector<RunSummary> summaries;
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    const RunSummary& s = summaries.emplace_back(run(scenario, mode));
    EXPECT_EQ(s.contact_steps > 0, touches) << core::mode_name(mode);
    EXPECT_FALSE(s.reflex.has_value()) << core::mode_name(mode);
    EXPECT_LE(*s.max_joint_speed_ratio, 1.0) << core::mode_name(mode);
  }
  return summaries;
}

// In both modes the obstacle touches, and the arm keeps its limits (no reflex).
std::vector<RunSummary> ExpectTouchedWithinTheLimits(const Scenario& scenario) {
  return ExpectWithinTheLimits(scenario, true);
}

// In both modes the obstacle never touches, and the arm keeps its limits (no reflex).
std::vector<RunSummary> ExpectClearWithinTheLimits(const Scenario& scenario) {
  return ExpectWithinTheLimits(scenario, false);
}

// A scenario under safety priority in which, in both modes, the task yields and the arm keeps
// the obstacle more than `clearance` away, within its limits.
void ExpectYieldingClearOf(const Scenario& scenario, double clearance) {
  ASSERT_EQ(scenario.controller.priority.priority, core::Priority::kSafety);
  for (const RunSummary& s : ExpectClearWithinTheLimits(scenario)) {
    EXPECT_GT(s.min_clearance_m, clearance);
    EXPECT_GT(s.task_yield_time_s, 0.0);
  }
}

// In both modes the obstacle touches (the limits unchecked: the run of a mechanism switched off).
void ExpectTouchedInBothModes(const Scenario& scenario) {
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected})
    EXPECT_GT(run(scenario, mode).contact_steps, 0) << core::mode_name(mode);
}

// A run that broke a velocity limit, and stopped on it.
void ExpectVelocityReflex(const RunSummary& s) {
  EXPECT_GT(*s.max_joint_speed_ratio, 1.0);
  ASSERT_TRUE(s.reflex.has_value());
  EXPECT_EQ(s.reflex->limit, "velocity");
}

// A box at 23 cm/s pressing 2-3 cm into the upper arm (link 3) for half a second: the push
// drives a self-motion the controller's model does not know of. With the external-torque
// estimate the joint bounds see it and brake; without it (the bounds and the override then trust
// the model alone) a joint runs past its velocity limit. (The arm reaches 0.95 of its limits with
// it, 1.28 and 1.16 without: in sweeps/poses_and_links.yaml 14 and 11 runs of 200 break a limit
// without it, none with it.)
TEST(ExternalTorque, TheBoundsBrakeAgainstAPushTheModelDoesNotKnow) {
  Scenario scenario = held("box_push");
  ExpectTouchedWithinTheLimits(scenario);
  scenario.controller.limits.external_torque_filter = 0.0;
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected})
    ExpectVelocityReflex(run(scenario, mode));
}

// A cylinder driving into the elbow at 21 cm/s: the hit throws joint 3 past its velocity
// limit faster than the null-space bounds can brake; the joint-space override keeps it.
TEST(Override, TheJointLimitsOverrideTheTaskWhenAHitOverwhelmsTheNullSpace) {
  Scenario scenario = held("forearm_hit");
  ExpectTouchedWithinTheLimits(scenario);
  scenario.controller.limits.override_fraction = 0.0;
  ExpectVelocityReflex(run(scenario));
}

// A cylinder pushing 4-5 cm into link 4 for a second drives joints 1 and 6 to their velocity
// bounds at once; the override brakes both while the torque-rate clamp binds. Through the braked
// joints' own motors it keeps them (as A Δq̈ clamped joint by joint, joint 1 reached 1.05 of its
// velocity limit in the projected run).
TEST(Override, TheBrakeOfTwoJointsAtTheTorqueRateKeepsBoth) {
  for (const RunSummary& s : ExpectTouchedWithinTheLimits(held("elbow_crush"))) {
    EXPECT_GT(s.override_steps, 0);
    EXPECT_GT(*s.max_joint_speed_ratio, 0.95);  // the push does take the arm to its bounds
  }
}

// A box at the upper arm under safety priority: the arm yields and swings clear, and the null
// space brakes the joints the task's return would take past their speed bounds. Scaled back to
// what keeps the other joints' speed bounds, the brake keeps every limit; the whole least-squares
// brake took joint 3 past its velocity limit (in sweeps/poses_and_links_safety.yaml, 4 and 2 runs
// of 200 broke a limit without the scaling, none with it). The same holds for a sphere pushing
// link 7 for six seconds into joint 1's position margin under strict priority.
TEST(Brake, TheNullSpaceBrakeKeepsTheOtherJointsWithinTheirLimits) {
  for (const RunSummary& s : ExpectClearWithinTheLimits(held("box_yield_brake")))
    EXPECT_GT(s.task_yield_time_s, 0.0);
  for (const RunSummary& s : ExpectTouchedWithinTheLimits(held("wrist_crush")))
    EXPECT_EQ(s.limit_violation_steps, 0);
}

// A self-motion with joint 1 at 0.9 of its velocity limit towards its position limit (a sphere
// at the elbow, variant 22 of sweeps/approach_directions.yaml): the null space stops it as a
// whole, so joint 1's position bound is planned on the slowest joint's braking time and the brake
// keeps every other joint's acceleration bounds. The projected run then holds the end effector to
// 0.09 mm within 0.90 of the acceleration limits, without the override; on joint 1's own braking
// time the override pushed joint 1 back (101 ticks, 1.75 mm), and with the brake scaled to the
// speed bounds only the other joints reached 2.7 times their acceleration limits.
TEST(Brake, ASelfMotionStopsAsAWholeWithinTheAccelerationLimits) {
  const RunSummary s = run(held("self_motion_limit"));
  EXPECT_EQ(s.contact_steps, 0);
  EXPECT_FALSE(s.reflex.has_value());
  EXPECT_EQ(s.override_steps, 0);
  EXPECT_LT(s.ee_pos_drift_max_m, 1e-3);
  EXPECT_LE(*s.max_joint_speed_ratio, 0.9 + 1e-6);
  EXPECT_LE(*s.max_joint_accel_ratio, 0.9 + 1e-6);
}

// The time series shows the limit mechanisms at work, tick by tick (log_rate = 1/dt): the
// override's torque is non-zero in exactly the ticks summary.json counts as override_steps, the
// null-space brake acts, the shares s and r stay in [0, 1], and λ is 0 under strict priority
// and rises towards 1 where safety priority yields (to 0.88 here: the yield stops the box first).
TEST(TimeSeries, ShowsTheLimitMechanismsActing) {
  Scenario crush = held("elbow_crush");
  crush.simulation.log_rate = 1.0 / crush.simulation.dt;
  const std::string csv = series(crush, "trace_crush");
  const RunSummary summary = run(crush);
  const std::vector<double> overridden = column(csv, "override"), braked = column(csv, "brake");
  ASSERT_EQ(overridden.size(), static_cast<size_t>(summary.steps));
  EXPECT_EQ(std::count_if(overridden.begin(), overridden.end(), [](double x) { return x > 0.0; }),
            summary.override_steps);
  EXPECT_GT(*std::max_element(braked.begin(), braked.end()), 0.0);
  for (const char* share : {"limit_scale", "rate_scale"}) {
    for (double x : column(csv, share)) {
      ASSERT_GE(x, 0.0) << share;
      ASSERT_LE(x, 1.0) << share;
    }
  }
  const std::vector<double> strict = column(csv, "activation");
  EXPECT_EQ(*std::max_element(strict.begin(), strict.end()), 0.0);

  const std::vector<double> safety =
      column(series(held("box_yield_brake"), "trace_yield"), "activation");
  EXPECT_GT(*std::max_element(safety.begin(), safety.end()), 0.5);
  EXPECT_LE(*std::max_element(safety.begin(), safety.end()), 1.0);
  EXPECT_GE(*std::min_element(safety.begin(), safety.end()), 0.0);
}

// A sphere driving 5-6 cm into links 1 and 2 (which no self-motion moves away) pushes the end
// effector 6-7 cm off; when it lets go, the task's return would whip joint 3 past its velocity
// limit. Scaled to the joint bounds while it recovers (recovery_share 0.5) it stays within them.
// Unscaled, the override is left to catch it: braking with every motor (the default) it keeps the
// limit, but overrides the task for 235 ticks instead of 76 (unprojected); with the braked
// joint's own motor alone joint 3 runs past its velocity limit.
TEST(Recovery, TheTaskReturnsFromAPushWithinTheJointBounds) {
  Scenario scenario = held("base_push");
  ASSERT_EQ(scenario.controller.priority.priority, core::Priority::kStrict);
  const std::vector<RunSummary> scaled = ExpectTouchedWithinTheLimits(scenario);
  for (const RunSummary& s : scaled)
    EXPECT_GT(s.ee_pos_drift_max_m, 0.05);
  scenario.controller.limits.recovery_share = 1.0;
  const RunSummary unscaled = run(scenario, AvoidanceMode::kUnprojected);
  EXPECT_FALSE(unscaled.reflex.has_value());
  EXPECT_GT(unscaled.override_steps, 2 * scaled[0].override_steps);
  scenario.controller.limits.override_all_motors = false;
  ExpectVelocityReflex(run(scenario, AvoidanceMode::kUnprojected));
}

// Where the null space cannot move the elbow aside, strict priority lets the sphere touch; safety
// priority yields the task for a while, avoids the contact, and gives the task back.
TEST(Priority, SafetyAvoidsTheContactStrictCannot) {
  Scenario scenario = held("behind_elbow");
  const RunSummary strict = run(scenario);
  EXPECT_GT(strict.contact_steps, 0);
  EXPECT_EQ(strict.task_yield_time_s, 0.0);
  scenario.controller.priority.priority = core::Priority::kSafety;
  for (const RunSummary& safety : ExpectClearWithinTheLimits(scenario))
    EXPECT_GT(safety.task_yield_time_s, 0.0);
}

// A box at 12 cm/s at the upper arm (link 3) under safety priority: the task pulling the
// yielding end effector back takes a joint past its acceleration bound, which leaves the joint
// bounds no room for the yield, and the box touches (5.2 and 8.9 mm deep); with the task scaled
// towards the bounds while the pair is activated (the default yield_task_share, 0.5) both modes
// keep it more than 1.5 cm away within the limits. (The yield taking the bounds first and the
// yield keeping the joint bounds itself, below, are switched off with it: either would keep this
// box clear on its own. In sweeps/poses_and_links_safety.yaml, before the yield kept the joint
// bounds itself, with yield_task_share 1, 27 and 22 runs of 200 touched and 1 and 1 broke a
// velocity limit; 18 and 15 touched with it, none broke one.)
TEST(Priority, TheTaskGivesTheYieldRoomWithinTheJointBounds) {
  Scenario scenario = held("box_yield_room");
  scenario.avoidance.escape.enabled = false;  // the yield alone, no planned escape behind it
  ExpectYieldingClearOf(scenario, 0.015);
  scenario.controller.priority.task_share = 1.0;
  scenario.controller.priority.yield_task_floor = 1.0;
  scenario.controller.priority.yield_joint_bounds = false;
  ExpectTouchedInBothModes(scenario);
}

// A box at 21 cm/s at the forearm (link 5) under safety priority: while the arm yields, the
// task's torque (its damping of the end effector the yield moves) fills the acceleration bounds
// of joints 3 and 5; ranked before the yield there (yield_task_floor 1), it leaves the yield
// nothing and the box touches (3.0 and 3.4 mm deep). With the yield taking the bounds first (the
// default, the task kept at no less than 0.15 of its torque) both modes keep it more than 5 mm
// away, within the limits. (The yield keeping the joint bounds itself, below, is switched off
// with it: it would keep this box clear on its own. sweeps/poses_and_links_safety.yaml, before
// it: 31 and 28 runs of 200 touched with yield_task_floor 1, 18 and 15 with it; none broke a
// limit either way.)
TEST(Priority, TheYieldTakesTheJointBoundsBeforeTheTask) {
  Scenario scenario = held("forearm_yield_first");
  scenario.avoidance.escape.enabled = false;  // the yield alone, no planned escape behind it
  ExpectYieldingClearOf(scenario, 0.005);
  scenario.controller.priority.yield_task_floor = 1.0;
  scenario.controller.priority.yield_joint_bounds = false;
  ExpectTouchedInBothModes(scenario);
}

// A sphere at 10 cm/s into the crook between links 4 and 5 under safety priority (variant 52 of
// sweeps/approach_directions_safety.yaml): both links yield at once and the torque rate binds.
// The yield's torque J_nᵀ f is not a null-space torque: re-projected through N_Pᵀ with the rest
// of last tick's avoidance torque before the rate-limited blend, the carried-over yield was bent
// into other joints and the contact threw joint 6 to 1.002 of its velocity limit (projected).
// Carried over as it was, both modes keep every limit: with the yield scaled by the limit scale
// (yield_joint_bounds off) they touch (the crook is where that yield cannot hold both links); with
// the yield keeping the joint bounds itself (the default) neither does.
TEST(Priority, TheYieldCarriedOverTheRateLimitIsNotReprojected) {
  Scenario scenario = held("crook_carry_over");
  scenario.avoidance.escape.enabled = false;  // the yield alone, no planned escape behind it
  ASSERT_EQ(scenario.controller.priority.priority, core::Priority::kSafety);
  for (const RunSummary& s : ExpectClearWithinTheLimits(scenario))
    EXPECT_EQ(s.limit_violation_steps, 0);
  scenario.controller.priority.yield_joint_bounds = false;
  for (const RunSummary& s : ExpectTouchedWithinTheLimits(scenario))
    EXPECT_EQ(s.limit_violation_steps, 0);
}

// A sphere at 20 cm/s into the elbow from the front: strict priority lets it touch; under safety
// priority the yield (an acceleration task on the elbow above the end-effector task, planned with
// the closing speed) keeps it clear within the limits in both modes, by more than a centimetre;
// with almost no yield acceleration (0.05 m/s²) the sphere touches.
TEST(Priority, TheYieldAccelerationKeepsAFastObstacleClear) {
  Scenario scenario = held("fast_front");
  scenario.avoidance.escape.enabled = false;  // the yield alone, no planned escape behind it
  EXPECT_GT(run(scenario).contact_steps, 0);
  scenario.controller.priority.priority = core::Priority::kSafety;
  for (const RunSummary& safety : ExpectClearWithinTheLimits(scenario)) {
    EXPECT_GT(safety.min_clearance_m, 0.01);
    EXPECT_LE(*safety.max_torque_rate_ratio, 1.0);
  }
  scenario.controller.priority.yield_acceleration = 0.05;
  EXPECT_GT(run(scenario).contact_steps, 0);
}

// poses_and_links_safety's variant 196: a sphere at 17 cm/s at the forearm, whose link 5 is two
// capsules. With one yield constraint per link and obstacle, the yield holds one capsule clear
// and the other, once the nearest, is already closing fast: unprojected, the sphere touches.
// With a constraint per element (avoidance.yield_per_element) both modes keep it clear, within
// the limits. (With the yield keeping the joint bounds itself, the default, one constraint per
// link keeps it clear too: that is switched off here.)
TEST(Priority, AYieldConstraintPerElementKeepsBothCapsulesOfALinkClear) {
  const Sweep sweep = load_sweep(test::source_path("scenarios/sweeps/poses_and_links_safety.yaml"));
  Scenario scenario = sweep_variant(sweep, sweep_points(sweep).at(196), 196);
  scenario.avoidance.escape.enabled = false;  // the yield alone, no planned escape behind it
  ASSERT_FALSE(scenario.controller.priority.per_element);
  scenario.controller.priority.yield_joint_bounds = false;
  EXPECT_GT(run(scenario, AvoidanceMode::kUnprojected).contact_steps, 0);
  scenario.controller.priority.per_element = true;
  for (const RunSummary& s : ExpectClearWithinTheLimits(scenario))
    EXPECT_GT(s.min_clearance_m, 0.002);
}

// poses_and_links_safety's variant 148: a sphere at 21 cm/s across the upper arm (link 3), which
// stands almost upright. Joint 1 moves the link point only 3 cm from its axis and soon runs at
// its velocity bound; scaled as a whole by the limit scale (yield_joint_bounds off), the yield
// then lost joint 2's share with it and the sphere went 15 mm deep in both modes. Keeping the
// joint bounds itself (the default), the yield holds joint 1 near its bound through its own motor
// and moves the link with joint 2 (at up to 1.7 rad/s, against 0.3 before): both modes keep the
// sphere clear, within the limits.
TEST(Priority, TheYieldKeepsTheJointBoundsItself) {
  const Sweep sweep = load_sweep(test::source_path("scenarios/sweeps/poses_and_links_safety.yaml"));
  Scenario scenario = sweep_variant(sweep, sweep_points(sweep).at(148), 148);
  scenario.avoidance.escape.enabled = false;  // the yield alone, no planned escape behind it
  ASSERT_TRUE(scenario.controller.priority.yield_joint_bounds);
  for (const RunSummary& s : ExpectClearWithinTheLimits(scenario)) {
    EXPECT_GT(s.task_yield_time_s, 0.0);
    EXPECT_LE(*s.max_torque_rate_ratio, 1.0);
  }
  scenario.controller.priority.yield_joint_bounds = false;
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected})
    EXPECT_LT(run(scenario, mode).min_clearance_m, -0.005) << core::mode_name(mode);
}

// poses_and_links_holdout_safety drawn with seed 777 (`nsq sweep --seed 777`), variant 133: the
// yield spins the wrist at joint 6's velocity bound and joint 1, driven by its neighbours' torques
// through the inertia coupling (its own torque near 0), accelerates at 7-11 rad/s^2 against an
// acceleration bound of +7 to +27 (it must brake). Braked by its own motor alone
// (override_motors: own), whose torque moves at most 1 N*m per millisecond, joint 1 passed its
// velocity limit without any contact (1.003 of it, a reflex in both modes); braked by every motor
// within its rate (the default), the arm stays within its limits and clear of the cylinder.
TEST(Override, EveryMotorBrakesAJointItsNeighboursDrive) {
  Sweep sweep =
      load_sweep(test::source_path("scenarios/sweeps/poses_and_links_holdout_safety.yaml"));
  sweep.seed = 777;
  Scenario scenario = sweep_variant(sweep, sweep_points(sweep).at(133), 133);
  ASSERT_TRUE(scenario.controller.limits.override_all_motors);
  for (const RunSummary& s : ExpectClearWithinTheLimits(scenario)) {
    EXPECT_GT(s.override_steps, 0);
    EXPECT_LE(*s.max_torque_rate_ratio, 1.0);
  }
  scenario.controller.limits.override_all_motors = false;
  for (AvoidanceMode mode : {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}) {
    const RunSummary s = run(scenario, mode);
    EXPECT_EQ(s.contact_steps, 0) << core::mode_name(mode);
    ASSERT_TRUE(s.reflex.has_value()) << core::mode_name(mode);
    EXPECT_EQ(s.reflex->limit, "velocity") << core::mode_name(mode);
    EXPECT_EQ(s.reflex->joint, "panda_joint1") << core::mode_name(mode);
  }
}

// A payload the controller does not know, and a controller whose masses are off: with the
// null space damped the arm still holds within the limits; the unknown payload sags the end
// effector (no integral action) by more than the exact model does.
TEST(ModelError, UnknownPayloadAndMassErrorsStayWithinTheLimits) {
  // The gravity the controller gets wrong drives a self-motion that no posture task holds: the
  // inertia-shaped damping keeps it slow (without it joint 2 coasts into its limit).
  Scenario exact = held("fast_elbow");
  exact.controller.null_inertia_damping = 10.0;
  const RunSummary base = run(exact);
  Scenario loaded = held("fast_elbow");
  loaded.controller.null_inertia_damping = 10.0;
  core::Inertial payload;
  payload.mass = 0.5;
  payload.com = Eigen::Vector3d(0, 0, 0.05);
  loaded.model = core::with_payload(loaded.model, loaded.model.link_index("panda_link8"), payload);
  loaded.controller_model = core::with_mass_error(loaded.controller_model, 0.1, 3);
  const RunSummary s = run(loaded);
  EXPECT_GT(s.ee_pos_drift_max_m, base.ee_pos_drift_max_m);
  EXPECT_FALSE(s.reflex.has_value());
  EXPECT_LE(*s.max_joint_speed_ratio, 1.0);
}

}  // namespace
}  // namespace nsq::app
