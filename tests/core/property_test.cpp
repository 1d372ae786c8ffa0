// Property test: 10 000 seeded Panda configurations — uniform within the joint limits, and
// near-singular ones built by construction (stretched elbow q4 ≈ 0, aligned shoulder and wrist
// q2 ≈ q6 ≈ 0, control points on the shoulder axis or at the flange) — through the functions
// `nsq inspect` reports (projector, Q and its ellipsoid, singularity type, projected force) and
// one controller tick each, with a proximity at a random distance (penetrating included): every
// output is finite and every torque within the model's effort limits.

#include <gtest/gtest.h>

#include <random>

#include "core/avoidance_controller.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"
#include "core/nullspace_projector.hpp"
#include "core/projected_force.hpp"
#include "core/singularity.hpp"
#include "core/urdf_loader.hpp"
#include "test_support.hpp"

namespace nsq::core {
namespace {

enum class Kind { kRandom, kStretchedElbow, kAlignedAxes, kShoulderAxisPoint, kFlangePoint };

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::kRandom:
      return "random";
    case Kind::kStretchedElbow:
      return "stretched elbow";
    case Kind::kAlignedAxes:
      return "aligned axes";
    case Kind::kShoulderAxisPoint:
      return "shoulder-axis point";
    case Kind::kFlangePoint:
      return "flange point";
  }
  return "?";
}

TEST(Property, TenThousandConfigurationsGiveFiniteOutputsAndTorquesWithinLimits) {
  const Model model = load_urdf(test::panda_urdf());
  const int n = model.nq();
  const int ee = model.link_index("panda_link8");
  const Eigen::VectorXd lower = model.lower_limits(), upper = model.upper_limits();
  const Eigen::VectorXd effort = model.effort_limits();
  Eigen::VectorXd speed(n);
  for (int i = 0; i < n; ++i)
    speed[i] = model.joints[i].velocity_limit;

  std::mt19937 rng{42};
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> tiny(-1e-6, 1e-6);
  std::uniform_int_distribution<int> link_pick(1, static_cast<int>(model.links.size()) - 1);
  std::normal_distribution<double> gaussian;

  Data data(model);
  ControllerData control(model);
  ControllerOptions options;
  options.torque_limits = effort;
  Eigen::MatrixXd j_p(6, n), j_s(3, n);

  constexpr int kConfigurations = 10000;
  int failures = 0;
  int near_singular = 0;
  for (int c = 0; c < kConfigurations; ++c) {
    // Seven in ten uniform; the rest near-singular by construction.
    const Kind kind = c % 10 < 7 ? Kind::kRandom : static_cast<Kind>(1 + c % 10 - 7 + (c / 10) % 2);
    Eigen::VectorXd q = test::random_configuration(rng, lower, upper);
    int link = link_pick(rng);
    Eigen::Vector3d offset(0.1 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng));
    switch (kind) {
      case Kind::kRandom:
        break;
      case Kind::kStretchedElbow:
        q[3] = tiny(rng);  // q4 ≈ 0 (beyond the Panda's q4 range, kinematically valid)
        break;
      case Kind::kAlignedAxes:
        q[1] = tiny(rng);  // q2 ≈ 0: axes 1 and 3 aligned
        q[5] = tiny(rng);  // q6 ≈ 0: axes 5 and 7 aligned
        break;
      case Kind::kShoulderAxisPoint:
        link = model.link_index("panda_link1");
        offset = Eigen::Vector3d(0, 0, 0.1 * unit(rng));  // on joint 1's axis
        break;
      case Kind::kFlangePoint:
        link = model.link_index("panda_link7");
        offset.setZero();
        break;
    }
    if (kind != Kind::kRandom) ++near_singular;

    forward_kinematics(model, data, q);
    link_jacobian(model, data, ee, j_p);
    const Eigen::MatrixXd& a = compute_mass_matrix(model, data);
    const Eigen::Vector3d point = kind == Kind::kFlangePoint
                                      ? link_pose(model, data, ee).translation()
                                      : Eigen::Vector3d(link_pose(model, data, link) * offset);
    world_point_jacobian(model, data, link, point, j_s);
    const ProjectorKind projector_kind =
        c % 2 ? ProjectorKind::kDynamic : ProjectorKind::kKinematic;
    const NullSpaceProjector projector = nullspace_projector(projector_kind, j_p, a);
    const NullSpaceQuality quality = null_space_quality(projector, j_s);
    const SingularityReport singularity = classify_singularity(projector, quality, j_s);
    const Eigen::Vector3d desired =
        20.0 * Eigen::Vector3d(gaussian(rng), gaussian(rng), gaussian(rng));
    const ProjectedForce projected = projected_force(quality, desired);

    // One controller tick with a link–obstacle pair at the point.
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
      v[i] = speed[i] * unit(rng);
    LinkProximity pair;
    pair.link = link;
    pair.obstacle = 0;
    pair.distance = 0.2 * unit(rng);  // penetrating for half of them
    pair.normal = Eigen::Vector3d(gaussian(rng), gaussian(rng), gaussian(rng)).normalized();
    pair.p_link = point;
    pair.p_obstacle = point - pair.distance * pair.normal;
    options.projector = projector_kind;
    options.mode = static_cast<AvoidanceMode>(c % 4);
    forward_kinematics(model, control.dynamics, q);
    control.target = link_pose(model, control.dynamics, ee);
    control.target.translation() += Eigen::Vector3d(0.01 * unit(rng), 0.01 * unit(rng), 0);
    compute_control(model, ee, options, control, q, v, {pair});

    const bool finite =
        projector.transpose.allFinite() && projector.joint_basis.allFinite() &&
        quality.sigma.allFinite() && quality.axes.allFinite() && quality.directions.allFinite() &&
        std::isfinite(quality.quality) && std::isfinite(quality.manipulability) &&
        std::isfinite(singularity.null_sigma) && std::isfinite(singularity.secondary_sigma) &&
        singularity.alignment.dot_products.allFinite() && projected.force.allFinite() &&
        control.tau.allFinite() && control.tau_avoidance.allFinite() &&
        control.position_error.allFinite() && std::isfinite(control.rotation_error);
    const bool within = (control.tau.cwiseAbs().array() <= effort.array()).all();
    const bool bounded = projected.force.norm() <= desired.norm() * (1 + 1e-12);
    if (!finite || !within || !bounded || control.non_finite_ticks != 0) {
      if (++failures <= 5) {
        ADD_FAILURE() << "configuration " << c << " (" << kind_name(kind) << ", "
                      << mode_name(options.mode) << ", " << projector_name(projector_kind)
                      << "): finite " << finite << ", within limits " << within << ", bounded "
                      << bounded << "\nq = " << q.transpose()
                      << "\ntau = " << control.tau.transpose();
      }
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_EQ(near_singular, 3000);
}

}  // namespace
}  // namespace nsq::core
