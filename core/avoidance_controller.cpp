#include "core/avoidance_controller.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/bounded_matrix.hpp"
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

// The pairs' null-space quality without w, which no term reads (the time series computes it at
// its samples).
NullSpaceQualityOptions tick_quality_options() {
  NullSpaceQualityOptions options;
  options.manipulability = false;
  return options;
}
const NullSpaceQualityOptions kTickQuality = tick_quality_options();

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

const char* priority_name(Priority priority) {
  return priority == Priority::kSafety ? "safety" : "strict";
}

std::optional<Priority> parse_priority(std::string_view name) {
  for (Priority priority : {Priority::kStrict, Priority::kSafety}) {
    if (name == priority_name(priority)) return priority;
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
      llt(model.nq()),
      inverse_inertia(Eigen::MatrixXd::Zero(model.nq(), model.nq())) {
  const int n = model.nq();
  tau_previous = Eigen::VectorXd::Zero(n);
  tau_avoidance_previous = Eigen::VectorXd::Zero(n);
  tau_direct_previous = Eigen::VectorXd::Zero(n);
  tau_posture = Eigen::VectorXd::Zero(n);
  tau_external = Eigen::VectorXd::Zero(n);
  tau_override = Eigen::VectorXd::Zero(n);
  v_previous = Eigen::VectorXd::Zero(n);
  bias_previous = Eigen::VectorXd::Zero(n);
  mass_previous = Eigen::MatrixXd::Zero(n, n);
  j_n = Eigen::RowVectorXd::Zero(n);
  j_critical = Eigen::RowVectorXd::Zero(n);
  for (Eigen::VectorXd* v :
       {&tau_task, &tau_task_bias, &tau_damping, &tau_direct, &tau_base, &tau_step, &tau_brake,
        &accel_base, &accel_step, &accel_bound_lo, &accel_bound_hi, &tau_field, &tau_others})
    *v = Eigen::VectorXd::Zero(n);
  active.reserve(8 * model.links.size());
  active_previous.reserve(active.capacity());
}

void hold_current_pose(const Model& model, int ee, ControllerData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  forward_kinematics(model, data.dynamics, q);
  data.target = link_pose(model, data.dynamics, ee);
}

void reset_torque_history(const Model& model, const ControllerOptions& options,
                          ControllerData& data) {
  data.tau_previous = compute_gravity(model, data.dynamics, options.gravity);
  data.tau_avoidance_previous.setZero();
  data.tau_direct_previous.setZero();
  data.tau_external.setZero();
  data.has_previous = false;
  data.active.clear();  // no distance rate carries over from before the start
  data.active_previous.clear();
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
                     const std::vector<LinkProximity>& proximities, double dt) {
  forward_kinematics(model, data.dynamics, q);
  compute_control_at_kinematics(model, ee, options, data, v, proximities, dt);
}

namespace {

// λ of `safety` priority at distance ρ closing at ρ̇: a C¹ smoothstep from 0 at the critical
// distance to 1 a transition below it, of the distance the link keeps if it brakes the approach
// from now at the yield acceleration (ρ − ρ̇²/2a_max when ρ̇ < 0); always 0 under `strict`.
double activation(const PriorityOptions& priority, double distance, double rate) {
  if (priority.priority != Priority::kSafety) return 0.0;
  const double stopping = rate < 0.0 ? rate * rate / (2.0 * priority.yield_acceleration) : 0.0;
  const double x = (priority.critical_distance - (distance - stopping)) / priority.transition;
  if (!(x > 0.0)) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

// ρ̇ of a pair: the change of its distance since the last tick's (the same link and obstacle),
// first-order filtered over kRateFilter; without one, the link point's own speed along the
// normal (an obstacle taken as still).
constexpr double kRateFilter = 0.005;  // s
double distance_rate(const ControllerData& data, const LinkProximity& p, double dt,
                     double own_rate) {
  if (!(dt > 0.0)) return own_rate;
  for (const LinkAvoidance& last : data.active_previous) {
    if (last.link != p.link || last.obstacle != p.obstacle) continue;
    // A link's nearest element follows its own last tick's (whichever element that was: the
    // link's distance); another element (yield_per_element) follows that element's.
    if ((p.yield_only || last.yield_only) && last.element != p.element) continue;
    const double raw = (p.distance - last.distance) / dt;
    return last.distance_rate + dt / (kRateFilter + dt) * (raw - last.distance_rate);
  }
  return own_rate;
}

// Primary task (operational-space PD with J̇_P q̇ cancelled) plus h + g, into data.tau_task.
void primary_task(const Model& model, int ee, const ControllerOptions& options,
                  ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                  const Eigen::MatrixXd& a, const Eigen::VectorXd& h_plus_g) {
  Data& d = data.dynamics;
  const Eigen::Isometry3d pose = link_pose(model, d, ee);
  data.position_error = data.target.translation() - pose.translation();
  const Eigen::AngleAxisd rotation(data.target.linear() * pose.linear().transpose());
  data.rotation_error = rotation.angle();
  data.v_task.noalias() = data.j_p * v;
  // Bounded errors: inactive while the task is held, a bounded return after yielding.
  const double position_scale =
      std::min(1.0, options.max_position_error / std::max(data.position_error.norm(), 1e-300));
  const double angle = std::min(rotation.angle(), options.max_orientation_error);
  Vector6 command;
  command.head<3>() = options.kp_position * position_scale * data.position_error -
                      options.kd_position * data.v_task.head<3>();
  command.tail<3>() = options.kp_orientation * angle * rotation.axis() -
                      options.kd_orientation * data.v_task.tail<3>();
  data.task_acceleration = command;
  Vector6 bias = Vector6::Zero();
  if (options.cancel_bias) bias = link_bias_acceleration(model, d, ee, v);
  command -= bias;
  data.llt.compute(a);
  data.inverse_inertia_ready = false;
  data.weighted_jt = data.j_p.transpose();
  for (int c = 0; c < 6; ++c)  // column by column: Eigen's blocked solve costs more at 7×6
    data.llt.matrixL().solveInPlace(data.weighted_jt.col(c));
  Matrix6 lambda_inverse;
  lambda_inverse.noalias() = data.weighted_jt.transpose() * data.weighted_jt;
  const Matrix6 inertia = task_inertia(lambda_inverse, options.task_inertia_tolerance);
  const Vector6 task_force = inertia * command;
  data.tau_task.noalias() = data.j_p.transpose() * task_force;
  data.tau_task += h_plus_g;
  const Vector6 bias_force = -(inertia * bias);
  data.tau_task_bias.noalias() = data.j_p.transpose() * bias_force;
}

// One term per link–obstacle pair within ρ_0: the mode's force through the projector, (1 − λ)
// of it under safety priority (summed into tau_secondary). Returns the index in data.active of
// the pair with the largest activation (−1: none).
int avoidance_terms(const Model& model, const ControllerOptions& options, ControllerData& data,
                    const std::vector<LinkProximity>& proximities,
                    const Eigen::Ref<const Eigen::VectorXd>& v, double dt) {
  Data& d = data.dynamics;
  data.tau_secondary.setZero();
  data.active_previous.swap(data.active);
  data.active.clear();
  data.activation = 0.0;
  int critical = -1;
  for (const LinkProximity& p : proximities) {
    if (!std::isfinite(p.distance) || !p.normal.allFinite() || !p.p_link.allFinite()) {
      ++data.skipped_pairs;
      continue;
    }
    if (!(p.distance < options.field.rho0)) continue;
    if (p.yield_only && options.priority.priority != Priority::kSafety) continue;  // no yield
    LinkAvoidance out;
    out.link = p.link;
    out.obstacle = p.obstacle;
    out.distance = p.distance;
    out.point = p.p_link;
    out.normal = p.normal;
    out.element = p.element;
    out.yield_only = p.yield_only;
    out.raw_force = p.yield_only ? Eigen::Vector3d::Zero()
                                 : repulsive_force(p.distance, p.normal, options.field);
    world_point_jacobian(model, d, p.link, p.p_link, data.j_s);
    const NullSpaceQuality quality = null_space_quality(data.projector, data.j_s, kTickQuality);
    out.quality = quality.quality;
    out.rank = quality.rank;
    if (quality.rank > 0) out.direction = quality.directions.col(0);
    const ProjectedForce projected = projected_force(quality, out.raw_force, options.projection);
    out.angle = std::acos(std::clamp(projected.alignment, 0.0, 1.0));
    out.applied_force = mode_force(options.mode, out.raw_force, projected.force.head<3>());
    if (options.priority.priority == Priority::kSafety) {
      Eigen::Vector3d point_velocity;
      point_velocity.noalias() = data.j_s * v;
      out.distance_rate = distance_rate(data, p, dt, p.normal.dot(point_velocity));
      data.j_n.noalias() = p.normal.transpose() * data.j_s;
      out.activation = activation(options.priority, p.distance, out.distance_rate);
    }
    data.tau_secondary.noalias() +=
        (1.0 - out.activation) * (data.j_s.transpose() * out.applied_force);
    if (out.activation > data.activation) {
      data.activation = out.activation;
      critical = static_cast<int>(data.active.size());
      data.j_critical = data.j_n;
    }
    data.active.push_back(out);
  }
  return critical;
}

// Safety priority: the task torque's share that accelerates the critical link towards its
// obstacle, λ-weighted, is removed (τ −= λ J_nᵀ min(0, J_n A⁻¹ τ) / (J_n A⁻¹ J_nᵀ)).
void yield_task(ControllerData& data, const Eigen::VectorXd& h_plus_g) {
  data.accel_step = data.j_critical.transpose();
  data.llt.solveInPlace(data.accel_step);  // A⁻¹ J_nᵀ
  const double inverse_mass = data.j_critical.dot(data.accel_step);
  if (!(inverse_mass > 0.0)) return;
  const double normal_accel = data.accel_step.dot(data.tau_task - h_plus_g);
  if (normal_accel >= 0.0) return;
  data.tau_task.noalias() -=
      (data.activation * normal_accel / inverse_mass) * data.j_critical.transpose();
}

// A⁻¹ of this tick (A = data.llt's), solved column by column on first use and kept until the
// next factorisation.
const Eigen::MatrixXd& inverse_inertia(ControllerData& data) {
  if (!data.inverse_inertia_ready) {
    for (int c = 0; c < data.inverse_inertia.cols(); ++c) {
      data.tau_step.setZero();
      data.tau_step[c] = 1.0;
      data.llt.solveInPlace(data.tau_step);
      data.inverse_inertia.col(c) = data.tau_step;
    }
    data.inverse_inertia_ready = true;
  }
  return data.inverse_inertia;
}

// [lo, hi]: what the final clamp (clamp_torque: the torque limit, then the rate from the last
// tick's torque; a rate of 0 is none) can leave of a joint's torque, whatever was commanded.
void torque_box(double limit, double previous, double rate, double& lo, double& hi) {
  lo = -limit;
  hi = limit;
  if (!(rate > 0.0)) return;
  if (previous - rate > limit) {
    lo = hi = previous - rate;
  } else if (previous + rate < -limit) {
    lo = hi = previous + rate;
  } else {
    lo = std::max(lo, previous - rate);
    hi = std::min(hi, previous + rate);
  }
}

// Safety priority: each activated pair is a unilateral constraint on its link point's normal
// acceleration, ρ̈_i ≥ ρ̈_d,i − (1 − λ_i) M with ρ̈_d = clamp(2ω(min(ω(ρ_c − ρ)/2, v_s) − ρ̇), 0,
// a_max) (a critically damped return to the critical distance at most at the separation speed
// v_s) and M = 2 a_max (at λ = 1 the constraint is ρ̈_d itself; as λ falls it relaxes continuously,
// so that the force grows from 0), held by forces f_i ≥ 0 along the normals at the points, τ_direct
// = Σ J_n,iᵀ f_i. The f_i are solved together (projected Gauss–Seidel on ρ̈ = ρ̈_rest + G f, G = J_n
// A⁻¹ J_nᵀ, as a contact solver does), so that one link's yield does not push another into its
// obstacle; ρ̈_rest = J_n A⁻¹ (τ_task − h − g + τ̂_ext) + n·J̇ q̇ is the normal acceleration without
// them. With PriorityOptions::yield_joint_bounds every joint is a row too, a box constraint on its
// acceleration (the joint bounds, against the acceleration of everything else in the command:
// the task, τ̂_ext and `others`, the damping, field and posture torque) held by a torque μ_j of
// its own motor, itself boxed so that the joint's whole torque stays within its limit and the
// torque rate from the last tick's; the joint rows are swept last, alone, so that where the
// normals and the bounds cannot all hold, the bounds do. τ_direct then adds Σ μ_j e_j, and the
// yield needs no limit scale: a joint at a bound no longer scales the whole yield down (the
// velocity-limited joint 1 of an upper arm near vertical took the yield of joint 2 with it).
// This is saturation in the null space (Flacco, De Luca & Khatib 2015) with the yield as the
// task the saturated joints are taken from. At most kMaxDof pairs, or kMaxDof − n with the
// joint rows (those first in data.active), take part. Adds to data.tau_direct (zeroed by the
// caller), fills each pair's yield_acceleration, and returns whether the joint rows took part.
bool yield_avoidance(const Model& model, const ControllerOptions& options, ControllerData& data,
                     const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd& h_plus_g,
                     const Eigen::VectorXd& others, double dt) {
  const PriorityOptions& priority = options.priority;
  const double omega = priority.yield_bandwidth;
  const double relax = 2.0 * priority.yield_acceleration;
  const int n = model.nq();
  const bool joint_rows = priority.yield_joint_bounds;
  const int most_pairs = joint_rows ? kMaxDof - n : kMaxDof;
  // Per row (the pairs first, then the joints): its torque direction (J_n,iᵀ or e_j), A⁻¹ of it,
  // and its bounds on the row's added acceleration: [target, inf) for a pair, [lo, hi] and the
  // torque box [lo_tau, hi_tau] for a joint.
  JointMatrix rows(n, kMaxDof), weighted(n, kMaxDof);
  JointVector lo(kMaxDof), hi(kMaxDof), lo_tau(kMaxDof), hi_tau(kMaxDof), force(kMaxDof);
  std::array<LinkAvoidance*, kMaxDof> pairs{};
  data.tau_base = data.tau_task - h_plus_g + data.tau_external;  // scratch: the rest's torque
  bias_accelerations(model, data.dynamics, v);  // one pass for every pair's J̇ q̇
  int m = 0;
  for (LinkAvoidance& pair : data.active) {
    if (!(pair.activation > 0.0) || m == most_pairs) continue;
    world_point_jacobian(model, data.dynamics, pair.link, pair.point, data.j_s);
    rows.col(m).noalias() = data.j_s.transpose() * pair.normal;
    data.accel_step = rows.col(m);
    data.llt.solveInPlace(data.accel_step);  // A⁻¹ J_nᵀ
    if (!(rows.col(m).dot(data.accel_step) > 0.0)) continue;
    weighted.col(m) = data.accel_step;
    const double rest =
        data.accel_step.dot(data.tau_base) +
        pair.normal.dot(world_point_bias_acceleration(model, data.dynamics, pair.link, pair.point));
    const double separation =
        std::min(0.5 * omega * (priority.critical_distance - pair.distance), priority.yield_speed);
    const double desired = std::clamp(2.0 * omega * (separation - pair.distance_rate), 0.0,
                                      priority.yield_acceleration);
    lo[m] = desired - (1.0 - pair.activation) * relax - rest;  // what the forces must add
    force[m] = 0.0;
    pairs[m] = &pair;
    ++m;
  }
  const int pair_count = m;
  if (pair_count == 0) return false;
  if (joint_rows) {
    const Eigen::MatrixXd& inverse = inverse_inertia(data);
    data.accel_base = data.tau_base + others;
    data.llt.solveInPlace(data.accel_base);  // everything else's joint acceleration
    data.accel_step = data.tau_external + data.tau_task_bias;
    data.llt.solveInPlace(data.accel_step);  // what no scaling touches: it may stay where it is
    const double rate = options.limits.torque_rate * dt;
    for (int j = 0; j < n; ++j, ++m) {
      rows.col(m).setZero();
      rows(j, m) = 1.0;
      weighted.col(m) = inverse.col(j);
      lo[m] = std::min(data.accel_bound_lo[j], data.accel_step[j]) - data.accel_base[j];
      hi[m] = std::max(data.accel_bound_hi[j], data.accel_step[j]) - data.accel_base[j];
      double t_lo, t_hi;
      torque_box(options.torque_limits[j], data.tau_previous[j], rate, t_lo, t_hi);
      const double rest = data.tau_task[j] + others[j];
      lo_tau[m] = t_lo - rest;
      hi_tau[m] = t_hi - rest;
      force[m] = 0.0;
    }
  }
  JointMatrix coupling(m, m);  // G
  coupling.noalias() = rows.leftCols(m).transpose() * weighted.leftCols(m);
  // One Gauss–Seidel step of row i: its force moved to where its own bounds hold.
  const auto relaxed = [&](int i) {
    const double added = coupling.row(i).dot(force.head(m));
    if (i < pair_count) return std::max(0.0, force[i] + (lo[i] - added) / coupling(i, i));
    const double next = std::min(std::max(0.0, force[i] + (lo[i] - added) / coupling(i, i)),
                                 force[i] + (hi[i] - added) / coupling(i, i));
    const int j = i - pair_count;
    const double pushed = rows.row(j).head(pair_count).dot(force.head(pair_count));
    return std::clamp(next, lo_tau[i] - pushed, hi_tau[i] - pushed);
  };
  const auto sweep_rows = [&](int first, int sweeps) {
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      double change = 0.0;
      for (int i = first; i < m; ++i) {
        const double next = relaxed(i);
        change = std::max(change, std::abs(next - force[i]));
        force[i] = next;
      }
      if (change < 1e-9) break;
    }
  };
  sweep_rows(0, 32);
  sweep_rows(pair_count, 64);  // the joint bounds last: where not all rows hold, these do
  data.accel_step.setZero();   // the yield's joint acceleration
  for (int i = 0; i < m; ++i) {
    data.tau_direct.noalias() += force[i] * rows.col(i);
    data.accel_step.noalias() += force[i] * weighted.col(i);
  }
  for (int i = 0; i < pair_count; ++i)
    pairs[i]->yield_acceleration = rows.col(i).dot(data.accel_step);
  return joint_rows;
}

// The speeds [v_lo, v_hi] joint i may have at q: `fraction` of its velocity limit, and the speed
// from which it can still brake before `margin` from its position limits (±inf where it has
// neither). With `restore`, a joint already past the margin gets a bound that returns it.
// `others_time` (s, 0: none) is how long the other joints take to brake: a joint that must stop
// with them (a self-motion in a one-dimensional null space stops as a whole, every joint
// decelerating in proportion) covers v·T/2 braking over T, so its speed is held to 2 room / T too.
// rad/s², the deceleration joint i's position bound plans its braking with: half the one the
// bounds allow (the rest is margin for a controller model that is not the plant's), or
// limits.braking where the joint has no acceleration limit.
double position_braking(const JointLimitOptions& limits, int i) {
  return limits.acceleration.size() > i
             ? 0.5 * limits.acceleration_fraction * limits.acceleration[i]
             : limits.braking;
}

void speed_bounds(const JointLimitOptions& limits, int i, double q, double fraction, double margin,
                  double& v_lo, double& v_hi, bool restore = false, double others_time = 0.0) {
  v_hi = std::numeric_limits<double>::infinity();
  v_lo = -v_hi;
  if (limits.velocity.size() > i && limits.velocity[i] > 0) {
    v_hi = fraction * limits.velocity[i];
    v_lo = -v_hi;
  }
  const double fastest_return = v_hi;
  if (limits.upper.size() > i && std::isfinite(limits.upper[i])) {
    const double braking = position_braking(limits, i);
    const double room_up = limits.upper[i] - margin - q;
    const double room_down = q - limits.lower[i] - margin;
    v_hi = std::min(v_hi, std::sqrt(2.0 * braking * std::max(0.0, room_up)));
    v_lo = std::max(v_lo, -std::sqrt(2.0 * braking * std::max(0.0, room_down)));
    if (others_time > 0.0) {
      v_hi = std::min(v_hi, 2.0 * std::max(0.0, room_up) / others_time);
      v_lo = std::max(v_lo, -2.0 * std::max(0.0, room_down) / others_time);
    }
    // Past the margin (a push got it there), a return that would cover the excess in one
    // horizon (Flacco et al. 2015's (Q_max − q)/T), at most at the velocity bound.
    if (restore && room_up < 0.0) v_hi = std::max(room_up / limits.horizon, -fastest_return);
    if (restore && room_down < 0.0) v_lo = std::min(-room_down / limits.horizon, fastest_return);
  }
}

// The per-joint acceleration bounds [lo, hi] of the limits one horizon ahead (Flacco et al.
// 2015, §III), the other joints braking over `others_time` (speed_bounds); a joint without limits
// gets ±inf.
void acceleration_bounds(const JointLimitOptions& limits, int i, double q, double v,
                         double others_time, double& lo, double& hi) {
  double v_lo, v_hi;
  speed_bounds(limits, i, q, limits.velocity_fraction, limits.position_margin, v_lo, v_hi, false,
               others_time);
  const double t = limits.horizon;
  lo = std::isfinite(v_lo) ? (v_lo - v) / t : -std::numeric_limits<double>::infinity();
  hi = std::isfinite(v_hi) ? (v_hi - v) / t : std::numeric_limits<double>::infinity();
  if (limits.acceleration.size() > i) {
    hi = std::min(hi, limits.acceleration_fraction * limits.acceleration[i]);
    lo = std::max(lo, -limits.acceleration_fraction * limits.acceleration[i]);
  }
}

// Every joint's acceleration bounds at (q, q̇) into data.accel_bound_lo/hi, once per tick: the
// task scaling, the null-space braking and the limit scale all keep them. Each joint's position
// bound is planned on the braking time of the slowest other joint at the position bound's
// deceleration (|q̇_j| / (a_j/2), speed_bounds): on its own braking time alone, a joint near its
// limit in a self-motion the others brake more slowly kept a speed the null space could not take
// from it within their acceleration bounds (held/self_motion_limit.yaml: the override pushed
// joint 1 back, 1.75 mm of drift).
void joint_acceleration_bounds(const Model& model, const JointLimitOptions& limits,
                               ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& v) {
  double first = 0.0, second = 0.0;  // the two longest braking times
  int slowest = -1;
  const bool coupled = limits.acceleration.size() == model.nq();
  for (int i = 0; coupled && i < model.nq(); ++i) {
    const double time = std::abs(v[i]) / position_braking(limits, i);
    if (time > first) {
      second = first;
      first = time;
      slowest = i;
    } else if (time > second) {
      second = time;
    }
  }
  for (int i = 0; i < model.nq(); ++i) {
    acceleration_bounds(limits, i, data.dynamics.q[i], v[i], i == slowest ? second : first,
                        data.accel_bound_lo[i], data.accel_bound_hi[i]);
  }
}

// τ̂_ext = A q̈ + h + g − τ_last with q̈ the change of the measured q̇ over the last period and
// A, h + g those of the state the period started from:
// what the plant received beyond the command (a contact, a payload, a model error), filtered
// to first order with the time constant `external_torque_filter` (the estimate a momentum
// observer gives; Haddadin, De Luca & Albu-Schäffer, "Robot collisions: a survey on detection,
// isolation, and identification", IEEE T-RO 33(6), 2017, §IV). The limit bounds predict the
// plant's acceleration with it, so they brake against a push the model does not know.
void estimate_external_torque(const JointLimitOptions& limits, ControllerData& data,
                              const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::MatrixXd& a,
                              const Eigen::VectorXd& h_plus_g, double dt) {
  if (!(limits.external_torque_filter > 0.0) || !(dt > 0.0)) return;
  if (data.has_previous) {
    // The step the plant took from the last tick's state: its A and h + g, not this tick's.
    data.accel_step = (v - data.v_previous) / dt;
    data.tau_step.noalias() = data.mass_previous * data.accel_step;
    data.tau_step += data.bias_previous - data.tau_previous;
    const double alpha = dt / (limits.external_torque_filter + dt);
    if (data.tau_step.allFinite()) data.tau_external += alpha * (data.tau_step - data.tau_external);
  }
  data.v_previous = v;
  data.mass_previous = a;
  data.bias_previous = h_plus_g;
  data.has_previous = true;
}

// Narrows [s_lo, s_hi] to the s with lo ≤ base + s·step ≤ hi.
void narrow(double base, double step, double lo, double hi, double& s_lo, double& s_hi) {
  if (step > 0.0) {
    s_lo = std::max(s_lo, (lo - base) / step);
    s_hi = std::min(s_hi, (hi - base) / step);
  } else if (step < 0.0) {
    s_lo = std::max(s_lo, (hi - base) / step);
    s_hi = std::min(s_hi, (lo - base) / step);
  } else if (base < lo || base > hi) {
    s_lo = 1.0;  // no s helps: mark infeasible
    s_hi = 0.0;
  }
}

// narrow, where a base already outside [lo, hi] may stay where it is but go no farther.
void narrow_no_worse(double base, double step, double lo, double hi, double& s_lo, double& s_hi) {
  narrow(base, step, std::min(lo, base), std::max(hi, base), s_lo, s_hi);
}

// The override's torque from every motor: Δτ minimising
//   ½ Σ_j dist(q̈_j + (A⁻¹Δτ)_j, [lo_j, hi_j])² + ½ ε Δτᵀ A⁻¹ Δτ
// within each joint's torque limit and the torque rate from the last tick's torque (as the final
// clamp keeps them), [lo_j, hi_j] the override's acceleration bounds of every joint, capped at ±
// its acceleration limit. A braked joint driven by its neighbours' torques through the
// inertia coupling (joint 1 of an arm whose wrist spins at its velocity bound, its own torque
// near 0) is then braked by the motors that drive it, each within its rate, instead of by its own
// motor alone, whose 1 N·m per millisecond could not catch up (poses_and_links_holdout_safety,
// seed 777, variant 133: joint 1 to 1.003 of its velocity limit). Every joint's band is kept as
// well, so braking one joint does not push another past its limits. A box-constrained
// piecewise-quadratic problem of n variables, solved by projected Newton (Bertsekas, "Projected
// Newton methods for optimization problems with simple constraints", SIAM J. Control Optim.
// 20(2), 1982) with an Armijo search along the projection arc. ε is a small regulariser (the
// kinetic energy of the torque), which picks among torques that meet every band the least.
void override_with_every_motor(const Model& model, const ControllerOptions& options,
                               ControllerData& data, const JointVector& lo, const JointVector& hi,
                               double dt) {
  constexpr double kEnergyWeight = 1e-9;  // ε: small beside a band's excess of 1 rad/s²
  constexpr int kMaxIterations = 100;
  const int n = model.nq();
  const Eigen::MatrixXd& inverse = inverse_inertia(data);
  // Δτ's box: what the final clamp leaves of τ + Δτ, so that the torque predicted is the one
  // commanded; where τ is already outside, Δτ brings it in as the clamp would.
  JointVector box_lo(n), box_hi(n);
  const double rate = options.limits.torque_rate * dt;
  for (int i = 0; i < n; ++i) {
    double below, above;
    torque_box(options.torque_limits[i], data.tau_previous[i], rate, below, above);
    box_lo[i] = below - data.tau[i];
    box_hi[i] = above - data.tau[i];
  }
  const auto cost = [&](const JointVector& torque, JointVector* gradient, JointMatrix* hessian) {
    const JointVector accel = inverse * torque;
    double f = 0.5 * kEnergyWeight * torque.dot(accel);
    if (gradient != nullptr) *gradient = kEnergyWeight * accel;
    if (hessian != nullptr) *hessian = kEnergyWeight * inverse;
    for (int j = 0; j < n; ++j) {
      const double a = data.accel_step[j] + accel[j];
      const double excess = a > hi[j] ? a - hi[j] : (a < lo[j] ? a - lo[j] : 0.0);
      if (excess == 0.0) continue;
      f += 0.5 * excess * excess;
      if (gradient != nullptr) *gradient += excess * inverse.col(j);
      if (hessian != nullptr) hessian->noalias() += inverse.col(j) * inverse.col(j).transpose();
    }
    return f;
  };
  // From what the final clamp alone would make of τ: the override's own torque is the rest.
  const JointVector clamped = JointVector::Zero(n).cwiseMax(box_lo).cwiseMin(box_hi);
  JointVector torque = clamped;
  JointVector gradient(n), rhs(n), trial(n);
  JointMatrix hessian(n, n);
  // One projected step from `torque` along `step`, halved until the cost falls by the Armijo
  // share of what the gradient predicts for the projected move; false where none does.
  const auto search = [&](const JointVector& step, double f) {
    for (double t = 1.0; t > 1e-12; t *= 0.5) {
      trial = (torque + t * step).cwiseMax(box_lo).cwiseMin(box_hi);
      const double predicted = gradient.dot(trial - torque);
      if (predicted < 0.0 && cost(trial, nullptr, nullptr) <= f + 1e-4 * predicted) return true;
    }
    return false;
  };
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double f = cost(torque, &gradient, &hessian);
    // Newton on the joints not held at their box by the gradient, within ε of a bound
    // (Bertsekas' ε-active set: ε the size of a projected gradient step, so that a joint about
    // to reach its bound is held and the step stays a descent direction).
    const double epsilon =
        std::min(1e-3, ((torque - gradient).cwiseMax(box_lo).cwiseMin(box_hi) - torque).norm());
    const double curvature = hessian.diagonal().maxCoeff();
    for (int j = 0; j < n; ++j) {
      const bool held = (torque[j] <= box_lo[j] + epsilon && gradient[j] > 0.0) ||
                        (torque[j] >= box_hi[j] - epsilon && gradient[j] < 0.0);
      if (!held) continue;
      hessian.row(j).setZero();
      hessian.col(j).setZero();
      hessian(j, j) = curvature;  // a held joint steps along its gradient, onto its bound
    }
    rhs = -gradient;
    const JointVector step = hessian.ldlt().solve(rhs);
    // Where the Newton step does not descend, the projected gradient's does (scaled by the
    // inverse of the largest curvature, a step of the right size).
    if (!search(step, f) && !search(-gradient / curvature, f)) break;
    const double change = (trial - torque).cwiseAbs().maxCoeff();
    torque = trial;
    if (change < 1e-10) break;
  }
  data.tau_override = torque - clamped;
  data.tau += torque;
}

// The joint limits over the task, the last resort (the hard constraints of Flacco et al. 2015
// rank above every task): where the plant's acceleration under τ, predicted with τ̂_ext, would
// take a joint past `override_fraction` of its velocity limit one horizon ahead (or within half
// the position margin of its limit faster than it can brake, or leaves it there where a push
// got it), that joint's acceleration is set to the bound (at most the acceleration limit of
// deceleration), which moves the end effector. With JointLimitOptions::override_all_motors (the
// default) the torque is every motor's, override_with_every_motor below. Otherwise it is the
// braked joints' own: Δτ_K = [(A⁻¹)_KK]⁻¹ Δq̈_K with every other joint's torque unchanged, scaled
// as a whole to the torque limits and rate of those motors. (As A Δq̈ it would ask every motor
// for a share at once, and where the torque-rate clamp cut some shares and not others, the rest
// accelerated the braked joint the wrong way: held/elbow_crush.yaml.) The null-space bounds keep
// every joint below velocity_fraction unless a push or a model error overwhelms them, so this
// acts only then. Fills data.tau_override.
void override_task(const Model& model, const ControllerOptions& options, ControllerData& data,
                   const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd& h_plus_g,
                   double dt) {
  const JointLimitOptions& limits = options.limits;
  data.tau_override.setZero();
  if (!(limits.override_fraction > 0.0)) return;
  data.accel_step = data.tau - h_plus_g + data.tau_external;
  data.llt.solveInPlace(data.accel_step);                // the plant's acceleration, as predicted
  data.accel_base.setZero();                             // Δq̈
  JointVector band_lo(model.nq()), band_hi(model.nq());  // every joint's bounds, for all motors
  bool any = false;
  for (int i = 0; i < model.nq(); ++i) {
    double v_lo, v_hi;
    speed_bounds(limits, i, data.dynamics.q[i], limits.override_fraction,
                 0.5 * limits.position_margin, v_lo, v_hi, true);
    const double deceleration = limits.acceleration.size() > i
                                    ? limits.acceleration[i]
                                    : std::numeric_limits<double>::infinity();
    const double hi = std::max((v_hi - v[i]) / limits.horizon, -deceleration);
    const double lo = std::min((v_lo - v[i]) / limits.horizon, deceleration);
    band_lo[i] = std::max(lo, -deceleration);
    band_hi[i] = std::min(hi, deceleration);
    const double accel = data.accel_step[i];
    if (accel > hi) {
      data.accel_base[i] = hi - accel;
      any = true;
    } else if (accel < lo) {
      data.accel_base[i] = lo - accel;
      any = true;
    }
  }
  if (!any) return;
  if (limits.override_all_motors) {
    override_with_every_motor(model, options, data, band_lo, band_hi, dt);
    return;
  }
  std::array<int, kMaxDof> braked{};
  int k = 0;
  for (int i = 0; i < model.nq(); ++i) {
    if (data.accel_base[i] != 0.0) braked[k++] = i;
  }
  JointMatrix inverse(k, k);  // (A⁻¹)_KK
  JointVector target(k);
  const Eigen::MatrixXd& full_inverse = inverse_inertia(data);
  for (int c = 0; c < k; ++c) {
    for (int r = 0; r < k; ++r)
      inverse(r, c) = full_inverse(braked[r], braked[c]);
    target[c] = data.accel_base[braked[c]];
  }
  JointVector torques = inverse.ldlt().solve(target);
  // Scaled as a whole to what these motors' torque limits and rate allow, so that the final clamp
  // leaves it as it is: every braked joint then gets the same share of its Δq̈.
  double lo = 0.0, hi = 1.0;
  const double rate = options.limits.torque_rate * dt;
  for (int c = 0; c < k; ++c) {
    const int i = braked[c];
    const double tau = data.tau[i], limit = options.torque_limits[i];
    narrow_no_worse(tau, torques[c], -limit, limit, lo, hi);
    if (rate > 0.0) {
      narrow_no_worse(tau, torques[c], data.tau_previous[i] - rate, data.tau_previous[i] + rate, lo,
                      hi);
    }
  }
  if (lo <= hi) torques *= hi;
  data.tau_override.setZero();
  for (int c = 0; c < k; ++c)
    data.tau_override[braked[c]] = torques[c];
  data.tau += data.tau_override;
}

// The largest s ∈ [0, 1] for q̈ = accel_base + s·accel_step that keeps every joint within its
// acceleration bounds, or, where accel_base is already outside them, no farther out.
double share_within_bounds(const Model& model, const ControllerData& data) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < model.nq(); ++i) {
    narrow_no_worse(data.accel_base[i], data.accel_step[i], data.accel_bound_lo[i],
                    data.accel_bound_hi[i], lo, hi);
  }
  return lo <= hi ? hi : 0.0;
}

// The task's torque beyond h + g and beyond its cancellation of J̇_P q̇ into data.tau_step, the
// joint acceleration it gives into data.accel_step, and that of τ̂_ext with the cancellation (the
// part no task scaling touches) into data.accel_base: what the task scalings below scale.
void split_task(ControllerData& data, const Eigen::VectorXd& h_plus_g) {
  data.tau_step = data.tau_task - h_plus_g - data.tau_task_bias;
  data.accel_step = data.tau_step;
  data.llt.solveInPlace(data.accel_step);
  data.accel_base = data.tau_external + data.tau_task_bias;
  data.llt.solveInPlace(data.accel_base);
}

// The task with the part split_task put into data.tau_step scaled by s.
void scale_task(ControllerData& data, const Eigen::VectorXd& h_plus_g, double s) {
  data.tau_task = h_plus_g + data.tau_task_bias + s * data.tau_step;
}

// The task's torque beyond h + g and beyond its cancellation of J̇_P q̇ scaled towards the
// largest s_T ∈ [0, 1] whose joint accelerations (with τ̂_ext) keep the joint bounds, to no less
// than `floor`, by `weight` (the cancellation is never scaled: scaled, it left (1 − s) J̇_P q̇,
// quadratic in the joint speed, to accelerate the end effector, and the return fed on it):
// s = 1 − weight (1 − max(s_T, floor)) (the task scaling of Flacco, De Luca & Khatib 2015, §IV,
// where the task may give way). Under safety priority while the task yields (weight λ, floor
// task_share): a task pulling the yielding end effector back would otherwise take a joint past
// its acceleration bound and leave the bounds no share for the yield. Under strict priority while
// the task recovers from a push (its error beyond the clamp; weight 1, floor recovery_share):
// the return would otherwise whip a joint past its velocity limit. The floor keeps the end
// effector from being left to the obstacle. A joint τ̂_ext alone takes outside its bounds may
// stay there, but the task must not take it farther.
void scale_task_to_bounds(const Model& model, ControllerData& data, const Eigen::VectorXd& h_plus_g,
                          double weight, double floor) {
  split_task(data, h_plus_g);
  const double share = std::max(floor, share_within_bounds(model, data));  // s = 0 keeps them
  scale_task(data, h_plus_g, 1.0 - weight * (1.0 - std::min(1.0, share)));
}

// Safety priority, the yield before the task in the joint acceleration bounds: with q̈ = a_0 +
// s_t·a_T + s_y·a_Y (a_0 of τ̂_ext and the J̇_P q̇ cancellation, a_T of the task's torque beyond
// them, a_Y of the yield's), the largest s_y ∈ [0, 1] for which some s_t ∈ [floor, 1] keeps
// every joint within its bounds (a joint a_0 alone takes outside them may stay where a_0 has it),
// found by bisection (the feasible s_y form an interval: the (s_t, s_y) keeping them are convex),
// then the largest such s_t, which scales the task (the task hierarchy with the limits on top of
// Flacco, De Luca & Khatib 2015, §IV, with the yield ranked above the task). Returns whether the
// task was scaled: not where the whole yield fits beside the whole task, nor where even s_y = 0
// leaves no s_t.
bool yield_before_task(const Model& model, ControllerData& data, const Eigen::VectorXd& h_plus_g,
                       double floor) {
  split_task(data, h_plus_g);
  const Eigen::VectorXd& task = data.accel_step;
  const Eigen::VectorXd& rest = data.accel_base;
  JointVector yield = data.tau_direct;
  data.llt.solveInPlace(yield);
  double t_hi = 1.0;  // the largest s_t at the s_y last asked about
  const auto task_fits = [&](double s_y) {
    double t_lo = floor;
    t_hi = 1.0;
    for (int i = 0; i < model.nq(); ++i) {
      narrow(rest[i] + s_y * yield[i], task[i], std::min(data.accel_bound_lo[i], rest[i]),
             std::max(data.accel_bound_hi[i], rest[i]), t_lo, t_hi);
    }
    return t_lo <= t_hi;
  };
  const bool whole = task_fits(1.0);
  if (whole && t_hi >= 1.0) return false;
  if (!task_fits(0.0)) return false;
  double fits = whole ? 1.0 : 0.0, fails = 1.0;
  for (int k = 0; k < 40 && fails - fits > 1e-9; ++k) {
    const double mid = 0.5 * (fits + fails);
    (task_fits(mid) ? fits : fails) = mid;
  }
  task_fits(fits);
  scale_task(data, h_plus_g, t_hi);
  return true;
}

// Saturation in the null space (Flacco et al. 2015): where the task and damping alone take a
// joint outside its acceleration bounds (a joint coasting towards a velocity or position
// limit), the null-space acceleration Z c (Z the basis of null(J_P)) that brings those joints
// to their bounds in the least-squares sense is added as the torque A Z c, which moves no end
// effector (J_P A⁻¹ A Z c = J_P Z c = 0), scaled back so that no other joint is taken past its
// acceleration bounds (below). Reads data.accel_bound_lo/hi; fills data.tau_brake.
void brake_in_null_space(const Model& model, ControllerData& data, const Eigen::MatrixXd& a) {
  const JointMatrix& z = data.projector.joint_basis;
  const int k = static_cast<int>(z.cols());
  JointMatrix normal = JointMatrix::Zero(k, k);
  JointVector rhs = JointVector::Zero(k);
  data.tau_brake.setZero();
  bool braking = false;
  for (int i = 0; i < model.nq(); ++i) {
    const double lo = data.accel_bound_lo[i], hi = data.accel_bound_hi[i];
    const double base = data.accel_base[i];
    if (base >= lo && base <= hi) continue;
    const double target = base < lo ? std::min(lo, hi) : std::max(hi, lo);
    normal.noalias() += z.row(i).transpose() * z.row(i);
    rhs.noalias() += z.row(i).transpose() * (target - base);
    braking = true;
  }
  if (!braking || k == 0) return;
  normal.diagonal().array() += 1e-12;  // a joint the null space cannot move asks for nothing
  const JointVector c = normal.ldlt().solve(rhs);
  data.accel_step.noalias() = z * c;  // the braking acceleration
  // Scaled back so that it takes no other joint past its acceleration bounds (a joint already
  // past them no farther): where the null space barely moves the braked joint, its least-squares
  // brake asks the others for many times their limits (held/wrist_crush.yaml: 50-70 rad/s²; near
  // q2 = 0, where joints 1 and 3 counter-rotate almost freely, 200 rad/s² and a velocity reflex
  // of joint 3). What the brake then leaves undone the override does.
  data.accel_step *= share_within_bounds(model, data);
  data.tau_brake.noalias() = a * data.accel_step;
  data.tau_base += data.tau_brake;
  data.accel_base += data.accel_step;
}

// The largest s ∈ [0, 1] for τ = tau_base + s·tau_step that keeps every joint's acceleration
// bounds (Flacco et al. 2015, §III), after braking where the base alone breaks them; 0 when
// even then s = 0 breaks one (counted).
double kinematic_scale(const Model& model, ControllerData& data, const Eigen::VectorXd& h_plus_g,
                       const Eigen::MatrixXd& a) {
  data.accel_base = data.tau_base - h_plus_g + data.tau_external;
  data.llt.solveInPlace(data.accel_base);
  brake_in_null_space(model, data, a);
  data.accel_step = data.tau_step;
  data.llt.solveInPlace(data.accel_step);
  double lo = 0.0, hi = 1.0;
  const double slack = 1e-9;  // rad/s², the braking's own rounding
  for (int i = 0; i < model.nq(); ++i) {
    narrow(data.accel_base[i], data.accel_step[i], data.accel_bound_lo[i] - slack,
           data.accel_bound_hi[i] + slack, lo, hi);
  }
  if (lo > hi) {
    ++data.infeasible_ticks;
    return 0.0;
  }
  return hi;
}

// The largest r ∈ [0, 1] for τ = tau_base + r·tau_step within the torque limits and the torque
// rate from the last tick's torque; 1 when none is (the final clamp then acts).
double rate_scale(const Model& model, const ControllerOptions& options, ControllerData& data,
                  double dt) {
  double lo = 0.0, hi = 1.0;
  const double rate = options.limits.torque_rate * dt;
  for (int i = 0; i < model.nq(); ++i) {
    const double limit = options.torque_limits[i];
    narrow(data.tau_base[i], data.tau_step[i], -limit, limit, lo, hi);
    if (rate > 0) {
      narrow(data.tau_base[i], data.tau_step[i], data.tau_previous[i] - rate,
             data.tau_previous[i] + rate, lo, hi);
    }
  }
  return lo <= hi ? hi : 1.0;
}

}  // namespace

void clamp_torque(const Model& model, const ControllerOptions& options, ControllerData& data,
                  double dt) {
  data.saturated = false;
  data.rate_limited = false;
  bool non_finite = false;
  const double rate = options.limits.torque_rate * dt;
  for (int i = 0; i < model.nq(); ++i) {
    const double limit = options.torque_limits[i];
    double& tau = data.tau[i];
    if (!std::isfinite(tau)) {
      tau = 0.0;
      non_finite = true;
    } else if (std::abs(tau) > limit) {
      tau = std::copysign(limit, tau);
      data.saturated = true;
    }
    if (rate > 0 && std::abs(tau - data.tau_previous[i]) > rate) {
      tau = data.tau_previous[i] + std::copysign(rate, tau - data.tau_previous[i]);
      data.rate_limited = true;
    }
  }
  if (non_finite) ++data.non_finite_ticks;
  data.tau_previous = data.tau;
}

void compute_control_at_kinematics(const Model& model, int ee, const ControllerOptions& options,
                                   ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const std::vector<LinkProximity>& proximities, double dt) {
  Data& d = data.dynamics;
  const Eigen::MatrixXd& a = compute_mass_matrix(model, d);
  const Eigen::VectorXd& h_plus_g = compute_nonlinear_effects(model, d, v, options.gravity);
  link_jacobian(model, d, ee, data.j_p);
  estimate_external_torque(options.limits, data, v, a, h_plus_g, dt);
  primary_task(model, ee, options, data, v, a, h_plus_g);

  ProjectorOptions projector_options = options.projector_options;
  projector_options.task_singular_values = false;  // nothing below reads J_P's σ
  data.projector = nullspace_projector(options.projector, data.j_p, a, projector_options);
  const int critical = avoidance_terms(model, options, data, proximities, v, dt);
  data.tau_direct.setZero();
  joint_acceleration_bounds(model, options.limits, data, v);
  if (options.tracking.enabled()) track_target(model, options, data, v);
  // Null-space damping, always whole: −N_Pᵀ (D q̇ + A K_N q̇).
  data.tau_null.noalias() = -options.null_inertia_damping * (a * v);
  data.tau_null -= options.null_damping * v;
  data.tau_damping.noalias() = data.projector.transpose * data.tau_null;
  if (options.posture.enabled()) {
    data.tau_posture = posture_torque(options.posture, data.projector, d.q, v);
  }
  // The field's (and the tracking task's) torque as the mode applies it: past the projector, or
  // as it is in full mode.
  if (options.mode == AvoidanceMode::kFull) {
    data.tau_field = data.tau_secondary;
  } else {
    data.tau_field.noalias() = data.projector.transpose * data.tau_secondary;
  }
  bool yield_kept_bounds = false;
  if (critical >= 0) {
    if (options.priority.yield_joint_bounds) {
      // What the yield's joint rows see of the rest of the command besides the task.
      data.tau_others = data.tau_field + data.tau_damping;
      if (options.posture.enabled()) data.tau_others += data.tau_posture;
    }
    yield_task(data, h_plus_g);
    if (options.priority.task_share < 1.0) {
      scale_task_to_bounds(model, data, h_plus_g, data.activation, options.priority.task_share);
    }
    yield_kept_bounds = yield_avoidance(model, options, data, v, h_plus_g, data.tau_others, dt);
    if (options.priority.yield_task_floor < 1.0 &&
        yield_before_task(model, data, h_plus_g, options.priority.yield_task_floor)) {
      data.tau_direct.setZero();  // solved again against the task it now has
      yield_kept_bounds = yield_avoidance(model, options, data, v, h_plus_g, data.tau_others, dt);
    }
  } else if (options.limits.recovery_share < 1.0 &&
             (data.position_error.norm() > options.max_position_error ||
              data.rotation_error > options.max_orientation_error)) {
    // The task recovering from a push (its error beyond the clamp): scaled to the bounds too.
    scale_task_to_bounds(model, data, h_plus_g, 1.0, options.limits.recovery_share);
  }

  // The avoidance torque this tick wants, scaled by the share s the joint bounds allow; the
  // torque then moves from the last tick's avoidance torque (re-projected) towards it by the
  // share r the torque limits and rate allow.
  data.tau_step = data.tau_field + data.tau_direct;
  // The posture task (eq. 5), already in the range of N_Pᵀ, is limited with the avoidance.
  if (options.posture.enabled()) data.tau_step += data.tau_posture;
  data.tau_base = data.tau_task + data.tau_damping;
  // A yield that kept the joint bounds itself (with everything else in the command) is not
  // scaled again.
  if (yield_kept_bounds) {
    data.tau_brake.setZero();
    data.limit_scale = 1.0;
  } else {
    data.limit_scale = kinematic_scale(model, data, h_plus_g, a);
  }
  data.tau_avoidance = data.limit_scale * data.tau_step;
  if (options.mode == AvoidanceMode::kFull) {
    data.tau_base += data.tau_avoidance_previous;
    data.tau_step = data.tau_avoidance - data.tau_avoidance_previous;
  } else {
    // Last tick's torque as this tick's projector maps it: its null-space share re-projected,
    // the yield's (J_nᵀ f, not a null-space torque) as it was.
    data.accel_step = data.tau_avoidance_previous - data.tau_direct_previous;  // scratch
    data.tau_step.noalias() = data.projector.transpose * data.accel_step;
    data.tau_step += data.tau_direct_previous;
    data.tau_base += data.tau_step;
    data.tau_step = data.tau_avoidance - data.tau_step;
  }
  data.rate_scale = rate_scale(model, options, data, dt);
  data.tau = data.tau_base + data.rate_scale * data.tau_step;
  data.tau_avoidance = data.tau - data.tau_task - data.tau_damping - data.tau_brake;
  data.tau_avoidance_previous = data.tau_avoidance;
  // The yield's share of it: moved from last tick's by the same share r as the whole.
  data.tau_direct_previous *= 1.0 - data.rate_scale;
  data.tau_direct_previous += (data.rate_scale * data.limit_scale) * data.tau_direct;
  override_task(model, options, data, v, h_plus_g, dt);
  clamp_torque(model, options, data, dt);
}

}  // namespace nsq::core
