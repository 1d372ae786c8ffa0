// The per-tick null-space algorithms allocate nothing in steady state, counted by
// tests/allocation_counter.hpp (glibc's allocator wrapped for the executable). This catches
// allocations anywhere in the production library as compiled, not only Eigen's
// (EIGEN_RUNTIME_NO_MALLOC would need the library rebuilt with it and assertions on).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>
#include <random>

#include "allocation_counter.hpp"
#include "core/avoidance_controller.hpp"
#include "core/bounded_matrix.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_axis.hpp"
#include "core/null_space_quality.hpp"
#include "core/nullspace_projector.hpp"
#include "core/posture_task.hpp"
#include "core/projected_force.hpp"
#include "core/pseudo_inverse.hpp"
#include "core/singularity.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

using test::allocations_during;

class NoAllocation : public ::testing::Test {
 protected:
  void SetUp() override { NSQ_SKIP_WITHOUT_ALLOCATION_COUNTING(); }
  Model model = load_urdf(test::panda_urdf());
  Data data{model};
  std::mt19937 rng{42};
  // Preallocated per-run buffers, as the controller holds them.
  TaskJacobian j_p{6, 7};
  TaskJacobian j_s{3, 7};
  JointVector tau{7};
  Eigen::VectorXd q{7};

  // One tick's kinematics and dynamics at a fresh random q (outside the counted region).
  void random_state() {
    q = test::random_configuration(rng, model.lower_limits(), model.upper_limits());
    forward_kinematics(model, data, q);
    link_jacobian(model, data, model.link_index("panda_link8"), j_p);
    point_jacobian(model, data, model.link_index("panda_link4"), Eigen::Vector3d(0, 0.05, 0), j_s);
    compute_mass_matrix(model, data);
    tau.setOnes();
  }
};

TEST_F(NoAllocation, TheCounterSeesAnAllocation) {
  // Guards the test itself: a dynamic-size Eigen matrix must be counted.
  const long counted = allocations_during([] {
    Eigen::MatrixXd m = Eigen::MatrixXd::Ones(20, 20);
    volatile double sink = m.sum();
    (void)sink;
  });
  EXPECT_GE(counted, 1);
}

TEST_F(NoAllocation, NullSpaceAlgorithmsDoNotAllocate) {
  ProjectorOptions stiffness_options;  // a full joint stiffness K_q for the stiffness kind
  stiffness_options.stiffness = JointMatrix::Identity(7, 7) * 600.0;
  stiffness_options.stiffness(0, 1) = stiffness_options.stiffness(1, 0) = 50.0;
  double sink = 0.0;
  auto tick = [&] {
    const NullSpaceProjector kinematic = kinematic_projector(j_p);
    const NullSpaceProjector dynamic = dynamic_projector(j_p, data.mass_matrix);
    const NullSpaceProjector stiffness = stiffness_projector(j_p, stiffness_options);
    for (const NullSpaceProjector* p : {&kinematic, &dynamic, &stiffness}) {
      const NullSpaceQuality quality = null_space_quality(*p, j_s);
      const SingularityReport report = classify_singularity(*p, quality, j_s);
      const ProjectedForce force = projected_force(quality, Eigen::Vector3d(0.3, -1.0, 0.2));
      const JointVector basis_torque = project_onto_basis(*p, 0, tau);
      sink += quality.quality + report.null_sigma + force.force.sum() + basis_torque.sum();
    }
    const DynamicallyConsistentInverse j_bar =
        dynamically_consistent_inverse(j_p, data.mass_matrix);
    const WeightedInverse j_k = weighted_inverse(j_p, stiffness_options.stiffness);
    sink += j_k.matrix.sum();
    const PseudoInverse pinv = pseudo_inverse(j_p);
    const JointMatrix damped = damped_pseudo_inverse(j_p, 0.01);
    const NullAxis axis = null_axis(Eigen::Vector3d(0.1, 0.2, 0.9));
    sink +=
        j_bar.matrix.sum() + pinv.matrix.sum() + damped.sum() + axis.theta + manipulability(j_s);
  };
  random_state();
  tick();  // warm-up: anything done once per process is not steady state
  for (int trial = 0; trial < 100; ++trial) {
    random_state();
    ASSERT_EQ(allocations_during(tick), 0) << "trial " << trial;
  }
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(NoAllocation, PoseSecondaryTaskAndPlanarPrimaryDoNotAllocate) {
  TaskJacobian pose(6, 7);
  random_state();
  link_jacobian(model, data, model.link_index("panda_link5"), pose);
  // A plain vector: an expression such as TaskVector::Ones(6) bound to Ref<const VectorXd>
  // would be evaluated into a heap temporary by Eigen (see bounded_matrix.hpp).
  const TaskVector wrench = TaskVector::Ones(6);
  double sink = 0.0;
  auto tick = [&] {
    const NullSpaceProjector p = kinematic_projector(j_p.topRows(3));  // a 3-D primary task
    const NullSpaceQuality quality = null_space_quality(p, pose);
    const SingularityReport report = classify_singularity(p, quality, pose);
    const ProjectedForce force = projected_force(quality, wrench);
    sink += quality.quality + report.secondary_sigma + force.force.sum();
  };
  tick();
  EXPECT_EQ(allocations_during(tick), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(NoAllocation, WholeTickChainFromKinematicsDoesNotAllocate) {
  // Kinematics and dynamics (foundation code) followed by the null-space algorithms, as the
  // controller runs them each tick.
  random_state();
  double sink = 0.0;
  auto tick = [&] {
    forward_kinematics(model, data, q);
    link_jacobian(model, data, model.link_index("panda_link8"), j_p);
    point_jacobian(model, data, model.link_index("panda_link4"), Eigen::Vector3d(0, 0.05, 0), j_s);
    compute_mass_matrix(model, data);
    const NullSpaceProjector p = dynamic_projector(j_p, data.mass_matrix);
    const NullSpaceQuality quality = null_space_quality(p, j_s);
    sink += projected_force(quality, Eigen::Vector3d(0, 1, 0)).force.sum();
  };
  tick();
  EXPECT_EQ(allocations_during(tick), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST_F(NoAllocation, ControllerTickWithThePostureTaskDoesNotAllocate) {
  // compute_control with the posture task (both forms) added to the null-space torque, one
  // obstacle pair within ρ_0, the joint limits and the torque rate on.
  const int ee = model.link_index("panda_link8");
  ControllerOptions options;
  options.torque_limits = model.effort_limits();
  options.limits.velocity = model.velocity_limits();
  options.limits.lower = model.lower_limits();
  options.limits.upper = model.upper_limits();
  q = test::panda_ready();
  ControllerData control(model);
  hold_current_pose(model, ee, control, q);
  reset_torque_history(model, options, control);
  options.posture.target = q;
  options.posture.target[0] += 0.2;
  LinkProximity pair;
  pair.link = model.link_index("panda_link4");
  pair.obstacle = 0;
  pair.distance = 0.08;
  forward_kinematics(model, data, q);
  pair.p_link = link_pose(model, data, pair.link).translation();
  pair.p_obstacle = pair.p_link - Eigen::Vector3d(0, 0.08, 0);
  pair.normal = Eigen::Vector3d::UnitY();
  const std::vector<LinkProximity> proximities{pair};
  const Eigen::VectorXd v = Eigen::VectorXd::Constant(7, 0.1);
  for (const PostureForm form : {PostureForm::kPaper, PostureForm::kProjectedPd}) {
    options.posture.form = form;
    auto tick = [&] { compute_control(model, ee, options, control, q, v, proximities, 1e-3); };
    tick();
    EXPECT_EQ(allocations_during(tick), 0) << posture_form_name(form);
    EXPECT_GT(control.tau_posture.norm(), 0.0);
  }
}

}  // namespace
}  // namespace nsq::core
