#pragma once
// The avoidance controller: the primary task holds the end effector's 6-D pose, links near
// obstacles are pushed away by Khatib's field through the primary task's null space, either as
// the field is ("unprojected") or re-directed onto the null-space-quality ellipsoid's
// controllable directions ("projected", eq. 14).
//
//   τ = J_Pᵀ Λ_P a_P + h + g + N_Pᵀ (−D q̇ + Σ_i J_S,iᵀ F_S,i) [+ Σ_i J_S,iᵀ F_obs,i in `full`]
//
// An optional tracking task (tracking_task.hpp, the paper's Fig. 3 and 4) adds J_Tᵀ F_T inside
// the bracket: its force at a point fixed to a link, as is or re-directed by eq. 14 by the same
// mode (and, like the field, past the projector in `full`).
//
// The primary task is operational-space control (Khatib 1987): a_P = K_p e − K_d ẋ, with
// Λ_P = (J_P A⁻¹ J_Pᵀ)⁻¹, Coriolis and gravity compensated in joint space. It is chosen over a
// Cartesian impedance because with the dynamically consistent projector (the default) it
// decouples exactly: null-space torques cause no end-effector acceleration (J_P A⁻¹ N̄_Pᵀ = 0),
// so any end-effector drift measures the method, not the gains; the J̇_P q̇ term is neglected
// (the end effector is held still, so it is second order in the small self-motion speed).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string_view>
#include <vector>

#include "core/data.hpp"
#include "core/model.hpp"
#include "core/nullspace_projector.hpp"
#include "core/projected_force.hpp"
#include "core/repulsive_field.hpp"
#include "core/tracking_task.hpp"

namespace nsq::core {

enum class AvoidanceMode {
  kNone,         ///< no avoidance force (baseline)
  kUnprojected,  ///< F_S = F_obs through the null space
  kProjected,    ///< F_S = F_obs re-directed onto the controllable directions (eq. 14)
  kFull,         ///< classic Khatib: J_Sᵀ F_obs added without the projector (disturbs the task)
};

/// "none", "unprojected", "projected", "full".
const char* mode_name(AvoidanceMode mode);
/// The mode with that name; nullopt for anything else.
std::optional<AvoidanceMode> parse_avoidance_mode(std::string_view name);

struct ControllerOptions {
  double kp_position = 400.0;     ///< 1/s², end-effector position stiffness (per unit mass)
  double kd_position = 40.0;      ///< 1/s
  double kp_orientation = 400.0;  ///< 1/s²
  double kd_orientation = 40.0;   ///< 1/s
  ProjectorKind projector = ProjectorKind::kDynamic;
  double null_damping = 1.0;      ///< D, N·m·s/rad, joint damping applied through the projector
  Eigen::VectorXd torque_limits;  ///< N·m, per joint; commanded torques are clamped here
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< m/s², for gravity compensation
  AvoidanceMode mode = AvoidanceMode::kProjected;
  RepulsiveFieldOptions field;
  ProjectedForceOptions projection;
  ProjectorOptions projector_options;
  /// Optional secondary tracking task (Fig. 3, 4): its force goes through the null space as
  /// is (unprojected, full) or re-directed by eq. 14 (projected); none applies no force.
  TrackingTaskOptions tracking;
  /// Eigenvalues of Λ_P⁻¹ below this (relative to the largest) are treated as singular
  /// directions of the primary task and get no task force (dimensionless).
  double task_inertia_tolerance = 1e-8;
};

/// A link near an obstacle, as the distance query reports it (world frame).
struct LinkProximity {
  int link = -1;          ///< model link index
  int obstacle = -1;      ///< obstacle index
  double distance = 0.0;  ///< signed distance ρ, m (< 0 when interpenetrating)
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();      ///< witness point on the link, m
  Eigen::Vector3d p_obstacle = Eigen::Vector3d::Zero();  ///< witness point on the obstacle, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     ///< unit, from obstacle to link
};

/// What the controller did for one link–obstacle pair within ρ_0 in the last tick.
struct LinkAvoidance {
  int link = -1;
  int obstacle = -1;
  double distance = 0.0;                                    ///< m
  Eigen::Vector3d point = Eigen::Vector3d::Zero();          ///< control point (link witness), m
  Eigen::Vector3d raw_force = Eigen::Vector3d::Zero();      ///< F_obs (eq. 16), N
  Eigen::Vector3d applied_force = Eigen::Vector3d::Zero();  ///< F_S for the mode, N
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  ///< V_1X, the first controllable direction
  double quality = 0.0;                                 ///< Q at the control point (eq. 12)
  double manipulability = 0.0;                          ///< w of J_S at the control point
  int rank = 0;                                         ///< k (eq. 9)
  /// rad: angle between F_obs and the span of the controllable directions (0: they agree).
  double angle = 0.0;
};

/// Per-run state and scratch of the controller (sized once from the model).
struct ControllerData {
  explicit ControllerData(const Model& model);

  Data dynamics;  ///< kinematics and dynamics of the controller's model
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  ///< end-effector pose to hold
  // Per-tick results.
  Eigen::VectorXd tau;            ///< commanded torque after clamping, N·m
  Eigen::VectorXd tau_avoidance;  ///< the avoidance part of τ (null-projected, or direct in full)
  Eigen::Vector3d position_error = Eigen::Vector3d::Zero();  ///< target − actual, m
  double rotation_error = 0.0;  ///< angle between target and actual orientation, rad
  bool saturated = false;       ///< a torque was clamped in the last tick
  /// Numerical warnings, counted over the run (MuJoCo-style), not printed per tick.
  long skipped_pairs = 0;     ///< proximities with a non-finite distance, point or normal: ignored
  long non_finite_ticks = 0;  ///< ticks whose torque had a NaN or Inf entry (set to 0 there)
  std::vector<LinkAvoidance> active;  ///< pairs within ρ_0 (capacity reserved)
  NullSpaceProjector projector;       ///< the last tick's projector
  /// The tracking task: the caller sets tracking.origin (hold_tracking_origin) and, before each
  /// tick, tracking.target_offset; the tick fills the rest.
  TrackingState tracking;
  // Scratch.
  Eigen::MatrixXd j_p, j_s;
  Eigen::MatrixXd weighted_jt;  ///< L⁻¹ J_Pᵀ with A = L Lᵀ, so that Λ_P⁻¹ = (L⁻¹J_Pᵀ)ᵀ(L⁻¹J_Pᵀ)
  Eigen::VectorXd tau_null, tau_secondary, v_task;
  Eigen::LLT<Eigen::MatrixXd> llt;
};

/// Sets the pose the primary task holds to the end effector's pose at q.
void hold_current_pose(const Model& model, int ee, ControllerData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Sets the tracking task's origin x_0 to its point's world position at q (no-op without one).
void hold_tracking_origin(const Model& model, const TrackingTaskOptions& tracking,
                          ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// One control tick at state (q, q̇) with the link–obstacle pairs the scene query found: fills
/// data.tau and the per-tick results. Pairs beyond ρ_0 are ignored; so are pairs with a
/// non-finite distance, witness point or normal (counted in data.skipped_pairs). Under
/// penetration (ρ < 0) the field's magnitude is its bounded maximum at ρ_min and its direction
/// the signed-distance normal. Every entry of data.tau is finite and within the torque limits:
/// a non-finite entry (which only a broken model or state could give) is replaced by 0 and
/// counted in data.non_finite_ticks. Allocation-free once
/// `data.active` has capacity for the pairs. Preconditions: options.torque_limits has n
/// entries; `ee` is a link index.
void compute_control(const Model& model, int ee, const ControllerOptions& options,
                     ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v,
                     const std::vector<LinkProximity>& proximities);

/// compute_control for a caller that has already run forward_kinematics(model, data.dynamics,
/// q) at the measured q (the run loop does, to place the links for the scene query): the same
/// tick without computing the kinematics twice.
void compute_control_at_kinematics(const Model& model, int ee, const ControllerOptions& options,
                                   ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const std::vector<LinkProximity>& proximities);

}  // namespace nsq::core
