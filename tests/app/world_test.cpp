// The Bullet plant against core's model: same torque, same acceleration (the Panda and a
// branched tree with a prismatic joint); gravity torques hold the arm; energy is conserved up to
// the integrator's first-order error; torques act for one step only; contacts with obstacles
// name the right link with the geometric depth, and a soft contact's push does not grow with
// Bullet's count of points; joint limits and damping act; a steady-state step does not allocate.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "app/sim/world.hpp"
#include "collision/mesh.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

using test::CompareMatrices;

const core::Model& panda() {
  static const core::Model model = core::load_urdf(test::panda_urdf());
  return model;
}

WorldOptions free_dynamics() {
  WorldOptions options;
  options.joint_limits = false;
  options.joint_damping = false;
  return options;
}

/// A one-joint arm whose body carries two URDF links: a box arm and, through a fixed joint, a
/// tool (a sphere and a cylinder). Hinge about y at height 0.5 m; `damping` in N·m·s/rad.
std::string stick_urdf(double damping = 0.0) {
  return R"(<?xml version="1.0"?>
<robot name="stick">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
    <dynamics damping=")" +
         std::to_string(damping) + R"(" friction="0"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.2 0 0" rpy="0.3 0.2 0.1"/><mass value="1"/>
      <inertia ixx="0.001" ixy="0.0002" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.04 0.04"/></geometry></collision>
  </link>
  <joint name="mount" type="fixed">
    <parent link="arm"/><child link="tool"/><origin xyz="0.4 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <collision><geometry><sphere radius="0.05"/></geometry></collision>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.01" length="0.1"/></geometry></collision>
  </link>
</robot>)";
}

/// A branched tree with a prismatic joint, oblique axes, rotated inertial frames with
/// off-diagonal inertias, and a fixed joint whose child adds mass to its parent's body.
const char* const kTreeUrdf = R"(<?xml version="1.0"?>
<robot name="tree">
  <link name="root"/>
  <joint name="yaw" type="revolute">
    <parent link="root"/><child link="a"/>
    <origin xyz="0.1 0 0.3" rpy="0.2 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="10"/>
  </joint>
  <link name="a">
    <inertial><origin xyz="0.05 0.02 0.1" rpy="0.4 -0.3 0.2"/><mass value="2"/>
      <inertia ixx="0.02" ixy="0.003" ixz="-0.002" iyy="0.03" iyz="0.001" izz="0.015"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0.05 0.2" rpy="0.3 0.5 0"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="10"/>
  </joint>
  <link name="b">
    <inertial><origin xyz="-0.03 0.01 0.05" rpy="0 0.7 0"/><mass value="1.2"/>
      <inertia ixx="0.004" ixy="-0.001" ixz="0.0005" iyy="0.006" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="b"/><child link="c"/>
    <origin xyz="0.02 0 0.15" rpy="-0.4 0 0.6"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="10"/>
  </joint>
  <link name="c">
    <inertial><origin xyz="0.1 0 0.02" rpy="0 0 0"/><mass value="0.8"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="tip" type="fixed">
    <parent link="c"/><child link="d"/><origin xyz="0.2 0 0" rpy="0 1.0 0"/>
  </joint>
  <link name="d">
    <inertial><origin xyz="0 0.01 0.03" rpy="0.5 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0004" ixy="0.0001" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/></inertial>
  </link>
  <joint name="branch" type="continuous">
    <parent link="a"/><child link="e"/>
    <origin xyz="0.1 -0.1 0.05" rpy="1.2 0 0"/><axis xyz="0 0.8 0.6"/>
  </joint>
  <link name="e">
    <inertial><origin xyz="0 0.08 0" rpy="0.1 0.2 0.3"/><mass value="0.5"/>
      <inertia ixx="0.002" ixy="0.0003" ixz="0.0001" iyy="0.001" iyz="-0.0002" izz="0.002"/></inertial>
  </link>
</robot>)";

/// Core's forward dynamics q̈ = A⁻¹(τ − h − g).
Eigen::VectorXd core_acceleration(const core::Model& model, core::Data& data,
                                  const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& tau, const Eigen::Vector3d& gravity) {
  core::forward_kinematics(model, data, q);
  const Eigen::MatrixXd a = core::compute_mass_matrix(model, data);
  const Eigen::VectorXd rhs =
      tau - core::compute_coriolis(model, data, v) - core::compute_gravity(model, data, gravity);
  return a.ldlt().solve(rhs);
}

Eigen::VectorXd uniform(std::mt19937& rng, double scale, int n) {
  return test::random_configuration(rng, -scale * Eigen::VectorXd::Ones(n),
                                    scale * Eigen::VectorXd::Ones(n));
}

/// Runs τ = g(q) (at the state Bullet reports) for `steps` steps; returns the largest joint
/// excursion from the start, rad.
double hold_drift(const core::Model& model, World& world, const Eigen::VectorXd& q0, int steps) {
  core::Data data(model);
  world.set_state(q0, Eigen::VectorXd::Zero(model.nq()));
  Eigen::VectorXd q(model.nq()), v(model.nq());
  double drift = 0.0;
  for (int k = 0; k < steps; ++k) {
    world.read_state(q, v);
    drift = std::max(drift, (q - q0).cwiseAbs().maxCoeff());
    core::forward_kinematics(model, data, q);
    world.step(core::compute_gravity(model, data, world.options().gravity));
  }
  world.read_state(q, v);
  return std::max(drift, (q - q0).cwiseAbs().maxCoeff());
}

TEST(World, SameTorqueGivesSameAccelerationAsCore) {
  const core::Model& model = panda();
  core::Data data(model);
  World world(model, free_dynamics());
  const double dt = world.options().time_step;
  std::mt19937 rng{42};
  Eigen::VectorXd effort(7);
  effort << 40, 40, 40, 40, 6, 6, 6;  // about half the Panda's effort limits
  Eigen::VectorXd q1(7), v1(7);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q =
        test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    const Eigen::VectorXd v = uniform(rng, 1.5, 7);
    const Eigen::VectorXd tau = uniform(rng, 1.0, 7).cwiseProduct(effort);
    world.set_state(q, v);
    world.step(tau);
    world.read_state(q1, v1);
    const Eigen::VectorXd bullet = (v1 - v) / dt;
    const Eigen::VectorXd core = core_acceleration(model, data, q, v, tau, world.options().gravity);
    const double relative = (bullet - core).norm() / core.norm();
    worst = std::max(worst, relative);
    EXPECT_LT(relative, 1e-8) << "trial " << trial << "\nbullet " << bullet.transpose()
                              << "\ncore   " << core.transpose();
    // Semi-implicit Euler: the position moves with the new velocity.
    EXPECT_TRUE(CompareMatrices(q1, q + dt * v1, 1e-12));
  }
  std::cout << "[ measured ] worst relative acceleration error " << worst << "\n";
}

TEST(World, SameAccelerationAsCoreForBranchedModelWithPrismaticJoint) {
  // Checks the frame conventions where the Panda does not reach: prismatic and continuous
  // joints, a branch, oblique axes, rotated inertial frames and a merged fixed child.
  const core::Model model = core::load_urdf_string(kTreeUrdf, "tree.urdf", ".");
  ASSERT_EQ(model.nq(), 4);
  core::Data data(model);
  World world(model, free_dynamics());
  const double dt = world.options().time_step;
  std::mt19937 rng{3};
  Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  lower = lower.cwiseMax(-M_PI);
  upper = upper.cwiseMin(M_PI);
  Eigen::VectorXd q1(4), v1(4);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = test::random_configuration(rng, lower, upper);
    const Eigen::VectorXd v = uniform(rng, 1.5, 4);
    const Eigen::VectorXd tau = uniform(rng, 5.0, 4);
    world.set_state(q, v);
    world.step(tau);
    world.read_state(q1, v1);
    const Eigen::VectorXd bullet = (v1 - v) / dt;
    const Eigen::VectorXd core = core_acceleration(model, data, q, v, tau, world.options().gravity);
    const double relative = (bullet - core).norm() / core.norm();
    worst = std::max(worst, relative);
    EXPECT_LT(relative, 1e-8) << "trial " << trial << "\nbullet " << bullet.transpose()
                              << "\ncore   " << core.transpose();
  }
  std::cout << "[ measured ] worst relative acceleration error (tree) " << worst << "\n";
}

TEST(World, GravityTorqueHoldsArmStill) {
  const core::Model& model = panda();
  World world(model);
  const int steps = 5000;  // 5 s at 1 kHz
  const double ready = hold_drift(model, world, test::panda_ready(), steps);
  std::mt19937 rng{7};
  const Eigen::VectorXd margin = Eigen::VectorXd::Constant(7, 0.2);
  const Eigen::VectorXd q_random =
      test::random_configuration(rng, model.lower_limits() + margin, model.upper_limits() - margin);
  const double random = hold_drift(model, world, q_random, steps);
  std::cout << "[ measured ] hold drift over 5 s: ready " << ready << " rad, random " << random
            << " rad\n";
  EXPECT_LT(ready, 1e-4);
  EXPECT_LT(random, 1e-4);
}

struct EnergyRun {
  double worst_deviation = 0.0;  ///< max |E(t) − E(0)|, J
  double peak_kinetic = 0.0;     ///< J
  double potential_range = 0.0;  ///< max V − min V over the run, J
  double swing = 0.0;            ///< largest joint excursion from the start, rad
};

/// Releases the arm at rest from q0 with τ = 0 and tracks core's energy of Bullet's state.
EnergyRun run_free(const core::Model& model, const Eigen::VectorXd& q0, double time_step,
                   double duration) {
  WorldOptions options = free_dynamics();
  options.time_step = time_step;
  World world(model, options);
  core::Data data(model);
  world.set_state(q0, Eigen::VectorXd::Zero(model.nq()));
  core::forward_kinematics(model, data, q0);
  const double e0 = core::potential_energy(model, data, options.gravity);
  double v_min = e0, v_max = e0;
  EnergyRun run;
  Eigen::VectorXd q(model.nq()), v(model.nq());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nq());
  const int steps = static_cast<int>(std::lround(duration / time_step));
  for (int k = 0; k < steps; ++k) {
    world.step(zero);
    world.read_state(q, v);
    core::forward_kinematics(model, data, q);
    const double kinetic = core::kinetic_energy(model, data, v);
    const double potential = core::potential_energy(model, data, options.gravity);
    run.worst_deviation = std::max(run.worst_deviation, std::abs(kinetic + potential - e0));
    run.peak_kinetic = std::max(run.peak_kinetic, kinetic);
    v_min = std::min(v_min, potential);
    v_max = std::max(v_max, potential);
    run.swing = std::max(run.swing, (q - q0).cwiseAbs().maxCoeff());
  }
  run.potential_range = v_max - v_min;
  return run;
}

TEST(World, EnergyIsConservedWithoutTorque) {
  const core::Model& model = panda();
  // The arm hanging below its base (joint 2 beyond its limit; limits are off), released
  // 0.3 rad at joint 2 from its stable equilibrium (0, 2.925, −0.027, −0.508, 0.988, 2.108,
  // 0.120). Released from upright poses the light wrist is whipped to 50–100 rad/s within
  // 2 s, and a 1 ms first-order step then loses several per cent of the energy.
  Eigen::VectorXd q0(7);
  q0 << 0.0, 2.625, 0.0, -0.51, 0.99, 2.11, 0.12;
  const EnergyRun run = run_free(model, q0, 1e-3, 2.0);
  // Reference: the peak kinetic energy, the energy that changes form during the run.
  const double relative = run.worst_deviation / run.peak_kinetic;
  std::cout << "[ measured ] energy over 2 s at 1 kHz: peak kinetic " << run.peak_kinetic
            << " J, potential range " << run.potential_range << " J, worst |E - E0| "
            << run.worst_deviation << " J = " << 100.0 * relative
            << " % of peak kinetic, largest swing " << run.swing << " rad\n";
  EXPECT_GT(run.swing, 1.0);
  EXPECT_LT(relative, 0.005);
  // What remains is the integrator's (semi-implicit Euler, first order): a 10× smaller step
  // gives a ~10× smaller deviation, so Bullet and core agree on the energy itself.
  const EnergyRun fine = run_free(model, q0, 1e-4, 2.0);
  const double ratio = run.worst_deviation / fine.worst_deviation;
  std::cout << "[ measured ] at 10 kHz: worst |E - E0| " << fine.worst_deviation << " J, ratio "
            << ratio << "\n";
  EXPECT_GT(ratio, 8.0);
}

TEST(World, TorquesDoNotAccumulateAcrossSteps) {
  const core::Model& model = panda();
  core::Data data(model);
  World world(model, free_dynamics());
  const double dt = world.options().time_step;
  const Eigen::Vector3d gravity = world.options().gravity;
  Eigen::VectorXd tau(7);
  tau << 20, -15, 10, 25, 3, -2, 1;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd q0(7), v0(7), q1(7), v1(7);
  world.set_state(test::panda_ready(), zero);
  // The same τ twice acts as τ each time (not 2τ), then nothing acts as zero torque.
  const std::vector<Eigen::VectorXd> sequence = {tau, tau, zero, zero};
  for (const Eigen::VectorXd& applied : sequence) {
    world.read_state(q0, v0);
    world.step(applied);
    world.read_state(q1, v1);
    const Eigen::VectorXd expected = core_acceleration(model, data, q0, v0, applied, gravity);
    EXPECT_TRUE(CompareMatrices((v1 - v0) / dt, expected, 1e-8 * expected.norm()));
  }
}

TEST(World, ObstacleContactIsReported) {
  const core::Model& model = panda();
  core::Data data(model);
  const int link4 = model.link_index("panda_link4");
  ASSERT_GE(link4, 0);
  const Eigen::VectorXd q = test::panda_ready();
  core::forward_kinematics(model, data, q);
  const Eigen::Isometry3d w_T_link4 = core::link_pose(model, data, link4);
  // Link 4's capsule: axis z, hemisphere centres at z = ±0.06, radius 0.06, so its surface
  // reaches z = 0.12. The 0.1 m box sits on that end, its face 10 mm inside the capsule.
  const collision::TriangleMesh box =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  const double depth = 0.01;
  const Eigen::Isometry3d pose = w_T_link4 * Eigen::Translation3d(0, 0, 0.12 + 0.05 - depth);
  const Eigen::Vector3d link4_z = w_T_link4.linear().col(2);
  for (bool convex : {true, false}) {
    SCOPED_TRACE(convex ? "convex hull" : "triangle mesh");
    World w(model);
    const int obstacle = w.add_obstacle(box, pose, convex);
    EXPECT_EQ(w.obstacle_count(), 1);
    w.set_state(q, Eigen::VectorXd::Zero(7));
    core::forward_kinematics(model, data, q);
    w.step(core::compute_gravity(model, data));
    ASSERT_FALSE(w.contacts().empty());
    for (const Contact& contact : w.contacts()) {
      EXPECT_EQ(model.links[contact.link].name, "panda_link4");
      EXPECT_EQ(contact.obstacle, obstacle);
      EXPECT_GT(contact.depth, 0.0);
      // With zero collision margin the depth is the geometric one.
      EXPECT_NEAR(contact.depth, depth, 1e-3);
      EXPECT_GT(contact.normal.dot(-link4_z), 0.99) << contact.normal.transpose();
      EXPECT_NEAR((contact.p_obstacle - contact.p_link).dot(contact.normal), contact.depth, 1e-9);
    }
    w.set_obstacle_pose(obstacle, Eigen::Isometry3d(Eigen::Translation3d(5, 5, 5)));
    w.step(core::compute_gravity(model, data));
    EXPECT_TRUE(w.contacts().empty());
  }
}

TEST(World, ContactNamesTheMergedLinkItTouches) {
  // The stick: the contact must name the link whose geometry touches, and primitives work.
  const core::Model model = core::load_urdf_string(stick_urdf(), "stick.urdf", ".");
  ASSERT_EQ(model.nq(), 1);
  const collision::TriangleMesh box =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  WorldOptions options;
  options.gravity.setZero();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  struct Case {
    Eigen::Vector3d box_centre;
    const char* link;
    double depth;
  };
  // Sphere surface at x = 0.45 (z = 0.5); box arm's top face at z = 0.52; cylinder top at 0.65.
  const Case cases[] = {{{0.45 + 0.05 - 0.004, 0, 0.5}, "tool", 0.004},
                        {{0.2, 0, 0.52 + 0.05 - 0.003}, "arm", 0.003},
                        {{0.4, 0, 0.65 + 0.05 - 0.002}, "tool", 0.002}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.link);
    World world(model, options);
    world.add_obstacle(box, Eigen::Isometry3d(Eigen::Translation3d(c.box_centre)), true);
    world.set_state(zero, zero);
    world.step(zero);
    ASSERT_FALSE(world.contacts().empty());
    for (const Contact& contact : world.contacts()) {
      EXPECT_EQ(model.links[contact.link].name, c.link);
      EXPECT_NEAR(contact.depth, c.depth, 1e-6);
    }
  }
}

TEST(World, SoftContactForceDoesNotDependOnTheManifoldsPointCount) {
  // The stick's box arm (top face at z = 0.52) pressed 3 mm deep at x = 0.2 by the box
  // obstacle's face (as a triangle mesh: Bullet reports four points) and by the box's convex
  // hull (one point). The step starts the arm at rest, so the joint speed after it is the
  // contact's angular impulse: the surface's spring and damper at the same depth and lever give
  // the same one, whatever the count.
  const core::Model model = core::load_urdf_string(stick_urdf(), "stick.urdf", ".");
  WorldOptions options;
  options.gravity.setZero();
  options.joint_limits = false;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  const double depth = 0.003;
  const collision::TriangleMesh mesh =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  const auto impulse = [&](bool convex, std::size_t& points) {
    World world(model, options);
    world.add_obstacle(mesh, Eigen::Isometry3d(Eigen::Translation3d(0.2, 0, 0.52 + 0.05 - depth)),
                       convex);
    Eigen::VectorXd q(1), v(1);
    world.set_state(zero, zero);
    world.step(zero);
    world.read_state(q, v);
    points = world.contacts().size();
    return v[0];
  };
  std::size_t face_points = 0, hull_points = 0;
  const double face = impulse(false, face_points);
  const double hull = impulse(true, hull_points);
  ASSERT_GE(face_points, 3u);  // the face gives several points, or the case tests nothing
  ASSERT_EQ(hull_points, 1u);
  EXPECT_GT(hull, 0.0);  // pushed down at +x: about +y
  // 5 %: the points' levers and normals differ slightly; sharing off, the face gives 2.1x.
  EXPECT_NEAR(face, hull, 0.05 * hull);
}

TEST(World, JointLimitsAreEnforced) {
  const core::Model& model = panda();
  core::Data data(model);
  World world(model);
  const int joint4 = 3;
  const double upper = model.joints[joint4].upper;
  world.set_state(test::panda_ready(), Eigen::VectorXd::Zero(7));
  Eigen::VectorXd q(7), v(7);
  double highest = -1e9, fastest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    world.read_state(q, v);
    highest = std::max(highest, q[joint4]);
    fastest = std::max(fastest, v[joint4]);
    core::forward_kinematics(model, data, q);
    Eigen::VectorXd tau = core::compute_gravity(model, data);
    tau[joint4] += 10.0;  // N·m towards the upper limit
    world.step(tau);
  }
  world.read_state(q, v);
  std::cout << "[ measured ] joint 4 pushed to its limit " << upper << ": final " << q[joint4]
            << ", highest " << highest << " rad, fastest " << fastest << " rad/s\n";
  // Bullet's limit is a velocity-level constraint with position correction: the joint arrives
  // fast (the other joints only hold against gravity, so the arm whips), overshoots by less
  // than one step's travel, then is pushed back to the limit.
  EXPECT_NEAR(q[joint4], upper, 3e-3);
  EXPECT_LT(highest - upper, fastest * world.options().time_step);
  EXPECT_LT(std::abs(v[joint4]), 1e-2);
}

TEST(World, JointDampingActsAsViscousFriction) {
  const double damping = 0.05;  // N·m·s/rad
  const core::Model model = core::load_urdf_string(stick_urdf(damping), "stick.urdf", ".");
  core::Data data(model);
  core::forward_kinematics(model, data, Eigen::VectorXd::Zero(1));
  const double inertia = core::compute_mass_matrix(model, data)(0, 0);  // constant: one joint
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  Eigen::VectorXd q(1), v(1);
  for (bool enabled : {true, false}) {
    WorldOptions options;
    options.gravity.setZero();
    options.joint_limits = false;
    options.joint_damping = enabled;
    World world(model, options);
    world.set_state(zero, Eigen::VectorXd::Constant(1, 2.0));
    const int steps = 1000;
    for (int k = 0; k < steps; ++k)
      world.step(zero);
    world.read_state(q, v);
    // −damping·q̇ at the start of each step: v_{k+1} = v_k (1 − damping·dt / I).
    const double factor = enabled ? 1.0 - damping * options.time_step / inertia : 1.0;
    EXPECT_NEAR(v[0], 2.0 * std::pow(factor, steps), 1e-9) << (enabled ? "damped" : "undamped");
  }
}

TEST(World, SteadyStateStepDoesNotAllocate) {
  NSQ_SKIP_WITHOUT_ALLOCATION_COUNTING();
  const core::Model& model = panda();
  core::Data data(model);
  World world(model);
  const Eigen::VectorXd q_ready = test::panda_ready();
  core::forward_kinematics(model, data, q_ready);
  const Eigen::Isometry3d w_T_link4 = core::link_pose(model, data, model.link_index("panda_link4"));
  const collision::TriangleMesh box =
      collision::load_mesh(test::source_path("assets/obstacles/box.obj"));
  // One box pressing on link 4, one convex and one triangle-mesh box nearby.
  world.add_obstacle(box, w_T_link4 * Eigen::Translation3d(0, 0, 0.16), true);
  world.add_obstacle(box, Eigen::Isometry3d(Eigen::Translation3d(0.5, 0.3, 0.4)), true);
  world.add_obstacle(box, Eigen::Isometry3d(Eigen::Translation3d(0.4, -0.3, 0.6)), false);
  world.set_state(q_ready, Eigen::VectorXd::Zero(7));
  // A joint PD hold (gains scaled by the joint inertia: 20 rad/s, critically damped) keeps
  // link 4 pressed against the box.
  Eigen::VectorXd q(7), v(7), tau(7);
  auto tick = [&] {
    world.read_state(q, v);
    core::forward_kinematics(model, data, q);
    tau = core::compute_gravity(model, data);
    tau += core::compute_mass_matrix(model, data)
               .diagonal()
               .cwiseProduct(400.0 * (q_ready - q) - 40.0 * v);
    world.step(tau);
  };
  for (int k = 0; k < 1000; ++k)
    tick();  // pairs, manifolds and solver rows come into being
  const long allocations = test::allocations_during([&] {
    for (int k = 0; k < 1000; ++k)
      tick();
  });
  EXPECT_FALSE(world.contacts().empty());
  EXPECT_EQ(allocations, 0);
}

TEST(World, UnusableMeshThrowsMeshError) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="broken">
  <link name="base"/>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="1" effort="10"/>
  </joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <collision><geometry><mesh filename="no_such_mesh.obj"/></geometry></collision>
  </link>
</robot>)";
  core::UrdfOptions urdf_options;
  urdf_options.require_meshes = false;
  const core::Model model =
      core::load_urdf_string(urdf, "broken.urdf", "/nonexistent", urdf_options);
  EXPECT_THROW(World world(model), collision::MeshError);
}

TEST(World, TimeCountsSteps) {
  World world(panda());
  for (int k = 0; k < 250; ++k)
    world.step(Eigen::VectorXd::Zero(7));
  EXPECT_DOUBLE_EQ(world.time(), 250 * world.options().time_step);
}

}  // namespace
}  // namespace nsq::app
