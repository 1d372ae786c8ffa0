#include "core/avoidance_controller.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"
#include "core/singularity.hpp"

namespace nsq::core {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// The force a mode applies at a control point: none, the force as it is (unprojected, full),
// or its re-directed version (projected, eq. 14).
Eigen::Vector3d mode_force(AvoidanceMode mode, const Eigen::Vector3d& raw,
                           const Eigen::Vector3d& redirected) {
  switch (mode) {
    case AvoidanceMode::kNone:
      return Eigen::Vector3d::Zero();
    case AvoidanceMode::kProjected:
      return redirected;
    case AvoidanceMode::kUnprojected:
    case AvoidanceMode::kFull:
      break;
  }
  return raw;
}

// Λ = (J A⁻¹ Jᵀ)⁻¹; directions whose eigenvalue of Λ⁻¹ is negligible (below `tolerance`
// times the largest: a singular primary task) get no inertia rather than an unbounded one.
Matrix6 task_inertia(const Matrix6& inverse, double tolerance) {
  // Cholesky first: with Λ⁻¹ = L Lᵀ, λ_max(Λ⁻¹) ≤ trace(Λ⁻¹) and λ_min(Λ⁻¹) ≥ 1/trace(Λ)
  // = 1/‖L⁻¹‖²_F, so when 1/‖L⁻¹‖²_F > tolerance · trace(Λ⁻¹) no eigenvalue is negligible and
  // Λ is the plain inverse (a tenth of the cost of the eigen-decomposition).
  const Eigen::LLT<Matrix6> llt(inverse);
  if (llt.info() == Eigen::Success) {
    Matrix6 l_inverse = Matrix6::Identity();
    llt.matrixL().solveInPlace(l_inverse);
    if (1.0 / l_inverse.squaredNorm() > tolerance * inverse.trace()) {
      Matrix6 lambda;
      lambda.noalias() = l_inverse.transpose() * l_inverse;
      return lambda;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(inverse);
  const Vector6& values = eigen.eigenvalues();
  const double floor = tolerance * std::max(values.maxCoeff(), 0.0);
  Vector6 inverted;
  for (int i = 0; i < 6; ++i)
    inverted[i] = values[i] > floor ? 1.0 / values[i] : 0.0;
  return eigen.eigenvectors() * inverted.asDiagonal() * eigen.eigenvectors().transpose();
}

// The tracking task's force at its point (eq. 14 in projected mode), added to
// data.tau_secondary so that it goes through the projector with the avoidance terms.
void track_target(const Model& model, const ControllerOptions& options, ControllerData& data,
                  const Eigen::Ref<const Eigen::VectorXd>& v) {
  const TrackingTaskOptions& task = options.tracking;
  TrackingState& out = data.tracking;
  const Eigen::Vector3d& axis = task.axis;
  out.position = link_pose(model, data.dynamics, task.link) * task.point;
  point_jacobian(model, data.dynamics, task.link, task.point, data.j_s);
  out.velocity.noalias() = data.j_s * v;
  out.offset = (out.position - out.origin).dot(axis);
  out.error = out.target_offset - out.offset;
  const Eigen::Vector3d stiffness = task.kp * out.error * axis;
  const Eigen::Vector3d damping = -task.kv * out.velocity;
  out.raw_force = stiffness + damping;

  const NullSpaceQuality quality = null_space_quality(data.projector, data.j_s);
  out.quality = quality.quality;
  out.manipulability = quality.manipulability;
  out.direction =
      quality.rank > 0 ? Eigen::Vector3d(quality.directions.col(0)) : Eigen::Vector3d::Zero();
  const ProjectedForce projected = projected_force(quality, stiffness, options.projection);
  // The angle to the axis itself: that of K_p (x_d − x) whenever the error is not zero.
  const double axis_alignment = projected_force(quality, axis, options.projection).alignment;
  out.angle = std::acos(std::clamp(axis_alignment, 0.0, 1.0));
  const BasisAlignment alignment = basis_alignment(data.projector, data.j_s);
  out.basis_dots.setConstant(NAN);
  if (alignment.dot_products.rows() > 0) {
    for (int j = 0; j < std::min<int>(3, static_cast<int>(alignment.dot_products.cols())); ++j)
      out.basis_dots[j] = alignment.dot_products(0, j);
  }
  out.principal_cosine =
      alignment.principal_cosines.size() > 0 ? alignment.principal_cosines[0] : 0.0;

  out.applied_force = mode_force(options.mode, out.raw_force, projected.force.head<3>() + damping);
  data.tau_secondary.noalias() += data.j_s.transpose() * out.applied_force;
}

}  // namespace

const char* mode_name(AvoidanceMode mode) {
  switch (mode) {
    case AvoidanceMode::kNone:
      return "none";
    case AvoidanceMode::kUnprojected:
      return "unprojected";
    case AvoidanceMode::kProjected:
      return "projected";
    case AvoidanceMode::kFull:
      return "full";
  }
  return "?";
}

std::optional<AvoidanceMode> parse_avoidance_mode(std::string_view name) {
  for (AvoidanceMode mode : {AvoidanceMode::kNone, AvoidanceMode::kUnprojected,
                             AvoidanceMode::kProjected, AvoidanceMode::kFull}) {
    if (name == mode_name(mode)) return mode;
  }
  return std::nullopt;
}

ControllerData::ControllerData(const Model& model)
    : dynamics(model),
      tau(Eigen::VectorXd::Zero(model.nq())),
      tau_avoidance(Eigen::VectorXd::Zero(model.nq())),
      j_p(6, model.nq()),
      j_s(3, model.nq()),
      weighted_jt(model.nq(), 6),
      tau_null(model.nq()),
      tau_secondary(model.nq()),
      v_task(6),
      llt(model.nq()) {
  active.reserve(8 * model.links.size());
}

void hold_current_pose(const Model& model, int ee, ControllerData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data.dynamics, q);
  data.target = link_pose(model, data.dynamics, ee);
}

void hold_tracking_origin(const Model& model, const TrackingTaskOptions& tracking,
                          ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (!tracking.enabled()) return;
  forward_kinematics(model, data.dynamics, q);
  data.tracking.origin = link_pose(model, data.dynamics, tracking.link) * tracking.point;
}

void compute_control(const Model& model, int ee, const ControllerOptions& options,
                     ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v,
                     const std::vector<LinkProximity>& proximities) {
  forward_kinematics(model, data.dynamics, q);
  compute_control_at_kinematics(model, ee, options, data, v, proximities);
}

void compute_control_at_kinematics(const Model& model, int ee, const ControllerOptions& options,
                                   ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const std::vector<LinkProximity>& proximities) {
  Data& d = data.dynamics;
  const Eigen::MatrixXd& a = compute_mass_matrix(model, d);
  const Eigen::VectorXd& h_plus_g = compute_nonlinear_effects(model, d, v, options.gravity);
  link_jacobian(model, d, ee, data.j_p);

  // Primary task: operational-space PD on the 6-D pose error.
  const Eigen::Isometry3d pose = link_pose(model, d, ee);
  data.position_error = data.target.translation() - pose.translation();
  const Eigen::AngleAxisd rotation(data.target.linear() * pose.linear().transpose());
  data.rotation_error = rotation.angle();
  data.v_task.noalias() = data.j_p * v;
  Vector6 command;
  command.head<3>() =
      options.kp_position * data.position_error - options.kd_position * data.v_task.head<3>();
  command.tail<3>() = options.kp_orientation * rotation.angle() * rotation.axis() -
                      options.kd_orientation * data.v_task.tail<3>();
  data.llt.compute(a);
  data.weighted_jt = data.j_p.transpose();
  for (int c = 0; c < 6; ++c)  // column by column: Eigen's blocked solve costs more at 7×6
    data.llt.matrixL().solveInPlace(data.weighted_jt.col(c));
  Matrix6 lambda_inverse;
  lambda_inverse.noalias() = data.weighted_jt.transpose() * data.weighted_jt;
  const Vector6 task_force = task_inertia(lambda_inverse, options.task_inertia_tolerance) * command;
  data.tau.noalias() = data.j_p.transpose() * task_force;
  data.tau += h_plus_g;

  // Null space: joint damping plus one term per link-obstacle pair within ρ_0.
  ProjectorOptions projector_options = options.projector_options;
  projector_options.task_singular_values = false;  // nothing below reads J_P's σ
  data.projector = nullspace_projector(options.projector, data.j_p, a, projector_options);
  data.tau_null = -options.null_damping * v;
  data.tau_secondary.setZero();
  data.active.clear();
  for (const LinkProximity& p : proximities) {
    if (!std::isfinite(p.distance) || !p.normal.allFinite() || !p.p_link.allFinite()) {
      ++data.skipped_pairs;
      continue;
    }
    if (!(p.distance < options.field.rho0)) continue;
    LinkAvoidance out;
    out.link = p.link;
    out.obstacle = p.obstacle;
    out.distance = p.distance;
    out.point = p.p_link;
    out.raw_force = repulsive_force(p.distance, p.normal, options.field);
    world_point_jacobian(model, d, p.link, p.p_link, data.j_s);
    const NullSpaceQuality quality = null_space_quality(data.projector, data.j_s);
    out.quality = quality.quality;
    out.manipulability = quality.manipulability;
    out.rank = quality.rank;
    if (quality.rank > 0) out.direction = quality.directions.col(0);
    const ProjectedForce projected = projected_force(quality, out.raw_force, options.projection);
    out.angle = std::acos(std::clamp(projected.alignment, 0.0, 1.0));
    out.applied_force = mode_force(options.mode, out.raw_force, projected.force.head<3>());
    data.tau_secondary.noalias() += data.j_s.transpose() * out.applied_force;
    data.active.push_back(out);
  }
  if (options.tracking.enabled()) track_target(model, options, data, v);
  if (options.mode == AvoidanceMode::kFull) {
    // Classic Khatib: the avoidance torque bypasses the projector.
    data.tau_avoidance = data.tau_secondary;
    data.tau += data.tau_secondary;
  } else {
    data.tau_avoidance.noalias() = data.projector.transpose * data.tau_secondary;
    data.tau_null += data.tau_secondary;
  }
  data.tau.noalias() += data.projector.transpose * data.tau_null;

  // Torque limits.
  data.saturated = false;
  bool non_finite = false;
  for (int i = 0; i < model.nq(); ++i) {
    const double limit = options.torque_limits[i];
    if (!std::isfinite(data.tau[i])) {
      data.tau[i] = 0.0;
      non_finite = true;
    } else if (std::abs(data.tau[i]) > limit) {
      data.tau[i] = std::copysign(limit, data.tau[i]);
      data.saturated = true;
    }
  }
  if (non_finite) ++data.non_finite_ticks;
}

}  // namespace nsq::core
