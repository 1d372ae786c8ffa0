#pragma once
// The avoidance controller: the primary task holds the end effector's 6-D pose, links near
// obstacles are pushed away by Khatib's field through the primary task's null space, either as
// the field is ("unprojected") or re-directed onto the null-space-quality ellipsoid's
// controllable directions ("projected", eq. 14).
//
//   τ = J_Pᵀ Λ_P (a_P − J̇_P q̇) + h + g + N_Pᵀ (−D q̇ − A K_N q̇) + s · N_Pᵀ Σ_i J_S,iᵀ F_S,i
//       [+ Σ_i J_S,iᵀ F_obs,i in `full`] [+ s · N_Pᵀ Γ_S, the posture task of eq. 5]
//
// An optional tracking task (tracking_task.hpp, the paper's Fig. 3 and 4) adds J_Tᵀ F_T inside
// the avoidance sum: its force at a point fixed to a link, as is or re-directed by eq. 14 by the
// same mode (and, like the field, past the projector in `full`).
//
// The primary task is operational-space control (Khatib 1987): a_P = K_p e − K_d ẋ, with
// Λ_P = (J_P A⁻¹ J_Pᵀ)⁻¹, Coriolis and gravity compensated in joint space and the drift term
// J̇_P q̇ cancelled, so that with the dynamically consistent projector (the default) the end
// effector's acceleration is a_P at any joint speed whatever the null-space torque
// (J_P A⁻¹ N̄_Pᵀ = 0): any end-effector drift measures the method and the plant, not the gains.
//
// The null space keeps the robot's joint limits (JointLimitOptions, DESIGN.md §10), the same in
// every mode: an inertia-shaped damping A K_N q̇ (the self-motion decays at the rate K_N
// whatever the arm's inertia); a scale s ∈ [0, 1] on the avoidance torque, the largest that
// keeps every joint's acceleration, velocity and position bounds one horizon ahead; and a share
// r ∈ [0, 1] of the way from the last tick's avoidance torque to the scaled one, the largest
// that keeps the commanded torque within its limits and rate (what is left over, the final
// clamp takes, as the FCI's rate limiter would). Last tick's torque is taken as this tick's
// projector maps it: its null-space share re-projected, the safety yield's share (J_nᵀ f, not a
// null-space torque) as it was (re-projected, the carried-over yield was bent into other joints:
// held/crook_carry_over.yaml). The bounds are those of Flacco, De Luca & Khatib,
// "Control of redundant robots under hard joint constraints: saturation in the null space", IEEE
// T-RO 31(3), 2015, §III (position, velocity and acceleration limits turned into acceleration
// bounds); where they saturate the critical joints one at a time, this controller scales the
// null-space term as a whole, which keeps the primary task exact and treats every joint alike.
// The bounds predict the plant with τ̂_ext, the torque it received beyond the last command
// (external_torque_filter), so they brake against a push or a model error; where even so a
// joint would pass override_fraction of its velocity limit, or come within half the position
// margin of its limit (a push holding it there is pushed back), the joint limits override the
// task in the joint space, through the braked joints' own motors (the only term that moves the
// end effector, and only then). The null-space brake is scaled back so that it takes no other
// joint past its acceleration bounds, and each joint's position bound is planned on the braking
// time of the slowest other joint (a self-motion stops as a whole). A task recovering from a
// push, or returning after a yield, with no pair activated (its error beyond the clamp below) is
// scaled down to the joint acceleration bounds, to no less than limits.recovery_share, so that
// its return does not whip a joint past its velocity limit.
//
// `safety` priority (Priority): a pair's activation λ rises smoothly (C¹) from 0 to 1 over the
// transition width below avoidance.critical_distance, measured on the distance the link would
// keep if it braked the approach from now at the yield acceleration (ρ − ρ̇²/2a_max while
// closing), so that a fast obstacle is answered earlier. Over its λ share the pair is a
// unilateral acceleration task above the end-effector task: the link point accelerates away
// along the normal at least at ρ̈_d = clamp(2ω(min(ω(ρ_c − ρ)/2, v_s) − ρ̇), 0, a_max) (a
// critically damped return to the critical distance, separating at most at v_s, never faster
// than a_max), by forces f ≥ 0 along the normals applied past the projector, solved for all
// activated pairs together (a projected Gauss–Seidel on their coupled normal accelerations, as a
// contact solver does) against the normal acceleration the rest of the command, J̇ q̇ and τ̂_ext
// give; the task torque's share that pushes the most activated link towards its obstacle is
// removed (a 1-D priority inversion), the rest of the task's torque is scaled towards the joint
// acceleration bounds (to no less than priority.task_share, blended in by λ) so that the bounds
// leave the yield room, and the task is handed back as λ falls. The yield then takes the joint
// acceleration bounds before the task: the task keeps the largest share of that torque which
// leaves the yield the most of its acceleration, to no less than priority.yield_task_floor, and
// the yield is solved again against it (with the task first, a task whose damping of the
// yielding end effector filled a joint's bounds left no scale of the yield within them, and the
// yield was switched off as the obstacle closed in: held/forearm_yield_first.yaml). With
// PriorityOptions::yield_joint_bounds (the default) the yield keeps the joint acceleration
// bounds itself, a box constraint per joint solved with the normals and held by that joint's own
// motor within its torque limit and rate, so that the limit scale no longer scales it: one joint
// at a bound (joint 1 at its velocity bound, joint 6 at its position limit) leaves the other
// joints to the yield instead of taking all of it (saturation in the null space, Flacco et al.
// 2015, with the yield as the task the saturated joints are taken from). With
// PriorityOptions::per_element the yield has a constraint per collision element of a link (the
// caller's proximities marked yield_only for all but the nearest, which alone gets the field).
// The activation-weighted blend of a task hierarchy follows Dietrich, Wimböck, Albu-Schäffer &
// Hirzinger, "Integration of reactive, torque-based self-collision avoidance into a task
// hierarchy", IEEE T-RO 28(6), 2012; the acceleration-level unilateral constraint, Mansard, Khatib
// & Kheddar, "A unified approach to integrate unilateral constraints in the stack of tasks", IEEE
// T-RO 25(3), 2009. Bounded in acceleration, the yield needs no field of kN near contact and its
// torque moves at a rate the limits allow.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string_view>
#include <vector>

#include "core/data.hpp"
#include "core/model.hpp"
#include "core/nullspace_projector.hpp"
#include "core/posture_task.hpp"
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

/// The joint limits the controller keeps through the null space. A vector left empty (or a
/// rate of 0) switches its limit off.
struct JointLimitOptions {
  Eigen::VectorXd lower, upper;        ///< rad, position limits (the URDF's)
  Eigen::VectorXd velocity;            ///< rad/s (the URDF's)
  Eigen::VectorXd acceleration;        ///< rad/s² (PANDA.md §1.3 for the Panda)
  double velocity_fraction = 0.9;      ///< |q̇_i| kept below this fraction of the limit
  double acceleration_fraction = 0.9;  ///< |q̈_i| kept below this fraction of the limit
  double position_margin = 0.05;       ///< rad kept from each position limit
  /// N·m/s per joint, the commanded torque's rate; 0: off. 1 % inside the FCI's 1000 N·m/s.
  double torque_rate = 990.0;
  double horizon = 0.01;  ///< s, look-ahead of the velocity and position bounds
  /// rad/s², braking deceleration assumed by the position bound where no acceleration limit
  /// is given.
  double braking = 5.0;
  /// s, time constant of the external-torque estimate the bounds predict the plant with (the
  /// FCI's tau_ext_hat_filtered); 0: the bounds trust the controller's model alone.
  double external_torque_filter = 0.005;
  /// Fraction of the velocity limit beyond which the joint limits override the task (in the
  /// joint space, through the braked joints' own motors, moving the end effector); 0: off.
  /// Above velocity_fraction, so that it acts only where a push or a model error overwhelms the
  /// null-space bounds.
  double override_fraction = 0.97;
  /// The override's torque is every motor's, the one within each joint's torque limit and rate
  /// that brings every joint's predicted acceleration nearest its bounds (the braked joints' and
  /// every other's, each at most at its acceleration limit); false: the braked joints' own
  /// motors alone, [(A⁻¹)_KK]⁻¹ Δq̈_K scaled to their torque limits and rate.
  bool override_all_motors = true;
  /// While the task recovers from a push or returns after a yield (its error beyond
  /// max_position_error or max_orientation_error) and no pair is activated: its torque beyond
  /// h + g is scaled down as far as the joint acceleration bounds need, to no less than this
  /// share; 1: never scaled. (While a pair is activated, PriorityOptions::task_share and
  /// yield_task_floor act instead.)
  double recovery_share = 0.5;
};

/// Whether the end-effector task may yield to avoidance.
enum class Priority {
  kStrict,  ///< the paper's law: avoidance acts in the null space only, the task never yields
  kSafety,  ///< below the critical distance avoidance takes precedence (smoothly)
};

/// "strict", "safety".
const char* priority_name(Priority priority);
std::optional<Priority> parse_priority(std::string_view name);

struct PriorityOptions {
  Priority priority = Priority::kStrict;
  double critical_distance = 0.04;  ///< m, activation starts below this clearance
  double transition = 0.02;         ///< m, activation reaches 1 this much below it
  /// m/s², a_max: the largest acceleration away from the obstacle the yield commands at the
  /// link point; also the braking the activation plans with.
  double yield_acceleration = 4.0;
  /// 1/s, ω: bandwidth of the yield's critically damped return to the critical distance.
  double yield_bandwidth = 30.0;
  /// m/s, v_s: the fastest the yield separates a link from its obstacle.
  double yield_speed = 0.05;
  /// The least share of the task's torque (beyond h + g) kept while yielding, where the joint
  /// bounds would leave it less (scaled in by λ); 1: the task is never scaled.
  double task_share = 0.5;
  /// The least share of the task's torque (as task_share left it) kept where the yield takes the
  /// joint acceleration bounds first; 1: the yield gets only the room the task leaves.
  double yield_task_floor = 0.15;
  /// One yield constraint per collision element of a link within ρ_0 of an obstacle (a
  /// proximity per element: LinkProximity::yield_only for all but the nearest), as a contact
  /// solver keeps a contact per feature; false: one per link and obstacle, on its nearest
  /// element. The caller's scene query provides them (app::ClosedLoop does when this is set).
  bool per_element = false;
  /// The yield keeps every joint's acceleration bounds itself (a torque of the joint's own motor
  /// per bound, solved with the normals), so that one joint at a bound does not scale the whole
  /// yield down; false: the limit scale scales it with the rest of the avoidance torque.
  bool yield_joint_bounds = true;
};

struct ControllerOptions {
  double kp_position = 400.0;     ///< 1/s², end-effector position stiffness (per unit mass)
  double kd_position = 40.0;      ///< 1/s
  double kp_orientation = 400.0;  ///< 1/s²
  double kd_orientation = 40.0;   ///< 1/s
  ProjectorKind projector = ProjectorKind::kDynamic;
  double null_damping = 1.0;  ///< D, N·m·s/rad, joint damping applied through the projector
  /// K_N, 1/s: inertia-shaped null-space damping −N_Pᵀ A K_N q̇ (self-motion decays at this rate)
  double null_inertia_damping = 0.0;
  JointLimitOptions limits;  ///< kept through the null space (see the header comment)
  /// Cancel J̇_P q̇ in the task (exact decoupling at speed); false: the law without it.
  bool cancel_bias = true;
  PriorityOptions priority;
  /// m and rad: the task's position and orientation errors are clamped to these in a_P, so a
  /// task handed back after yielding returns at a bounded acceleration (inactive while held).
  double max_position_error = 0.01;
  double max_orientation_error = 0.05;
  Eigen::VectorXd torque_limits;  ///< N·m, per joint; commanded torques are clamped here
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< m/s², for gravity compensation
  AvoidanceMode mode = AvoidanceMode::kProjected;
  RepulsiveFieldOptions field;
  ProjectedForceOptions projection;
  ProjectorOptions projector_options;
  /// Optional secondary tracking task (Fig. 3, 4): its force goes through the null space as
  /// is (unprojected, full) or re-directed by eq. 14 (projected); none applies no force.
  TrackingTaskOptions tracking;
  /// Optional null-space posture task (eq. 5, posture_task.hpp): its torque joins the
  /// avoidance torque past the projector, so the joint limits scale it and the torque rate
  /// shares it as they do avoidance. Off unless a target is given.
  PostureTaskOptions posture;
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
  int element = 0;  ///< the link's collision element the witness point is on
  /// Another element of a link already reported for this obstacle: a constraint of the safety
  /// yield only (the field acts once per link and obstacle, on its nearest element).
  bool yield_only = false;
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
  int rank = 0;                                         ///< k (eq. 9)
  /// rad: angle between F_obs and the span of the controllable directions (0: they agree).
  double angle = 0.0;
  double activation = 0.0;  ///< λ of `safety` priority (0: the task keeps precedence)
  int element = 0;          ///< as LinkProximity::element
  bool yield_only = false;  ///< as LinkProximity::yield_only (no field force)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, from obstacle to link
  /// ρ̇, m/s: the pair's distance rate (the distance's change since the last tick, filtered;
  /// the link's own speed along the normal for a pair seen first or without a period). Safety
  /// priority only (0 under strict, which does not need it).
  double distance_rate = 0.0;
  /// m/s²: the normal acceleration the yield adds at the point (safety priority; 0: none).
  double yield_acceleration = 0.0;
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
  /// a_P, the end-effector acceleration the task commands ([linear; angular], m/s², rad/s²).
  Eigen::Matrix<double, 6, 1> task_acceleration = Eigen::Matrix<double, 6, 1>::Zero();
  bool saturated = false;  ///< a torque was clamped in the last tick
  /// s of the last tick: the share of the avoidance torque's change the joint limits allowed
  /// (1: all of it).
  double limit_scale = 1.0;
  /// r of the last tick: the share of the way from the last avoidance torque to this one's the
  /// torque limits and rate allowed (1: all of it).
  double rate_scale = 1.0;
  double activation = 0.0;    ///< the largest λ over the active pairs (safety priority)
  bool rate_limited = false;  ///< the last tick's torque was clipped to the torque rate
  long infeasible_ticks = 0;  ///< ticks where no scale kept every joint bound (counted)
  /// Numerical warnings, counted over the run (MuJoCo-style), not printed per tick.
  long skipped_pairs = 0;     ///< proximities with a non-finite distance, point or normal: ignored
  long non_finite_ticks = 0;  ///< ticks whose torque had a NaN or Inf entry (set to 0 there)
  std::vector<LinkAvoidance> active;           ///< pairs within ρ_0 (capacity reserved)
  std::vector<LinkAvoidance> active_previous;  ///< the last tick's `active` (for ρ̇)
  NullSpaceProjector projector;                ///< the last tick's projector
  /// The tracking task: the caller sets tracking.origin (hold_tracking_origin) and, before each
  /// tick, tracking.target_offset; the tick fills the rest.
  TrackingState tracking;
  /// Torque commanded at the last tick, N·m: the torque rate's reference (reset by
  /// reset_torque_history to the torque holding the arm at rest).
  Eigen::VectorXd tau_previous;
  Eigen::VectorXd tau_avoidance_previous;  ///< avoidance torque applied at the last tick, N·m
  /// Its share from the safety yield, which the next tick does not re-project through N_Pᵀ.
  Eigen::VectorXd tau_direct_previous;
  Eigen::VectorXd tau_posture;  ///< the posture task's torque this tick asked for, N·m (0: off)
  /// τ̂_ext, N·m: the torque the plant received beyond the last command, as the model sees it
  /// (contacts, model error), low-pass filtered; 0 until two ticks are seen.
  Eigen::VectorXd tau_external;
  Eigen::VectorXd v_previous;     ///< q̇ at the last tick, rad/s (for τ̂_ext)
  Eigen::MatrixXd mass_previous;  ///< A at the last tick (for τ̂_ext)
  Eigen::VectorXd bias_previous;  ///< h + g at the last tick, N·m (for τ̂_ext)
  Eigen::VectorXd tau_override;   ///< the joint limits' torque over the task this tick, N·m
  bool has_previous = false;      ///< v_previous holds a tick
  // Scratch.
  Eigen::MatrixXd j_p, j_s;
  Eigen::RowVectorXd j_n;         ///< nᵀ J_S of a pair (safety priority)
  Eigen::RowVectorXd j_critical;  ///< nᵀ J_S of the pair with the largest λ
  Eigen::VectorXd tau_task, tau_damping, tau_direct, tau_base, tau_step, accel_base, accel_step;
  Eigen::VectorXd tau_task_bias;  ///< −J_Pᵀ Λ_P J̇_P q̇, the task's cancellation of the drift term
  Eigen::VectorXd tau_brake;  ///< the null-space braking torque of the last tick (saturation)
  Eigen::VectorXd accel_bound_lo, accel_bound_hi;  ///< the joint acceleration bounds, rad/s²
  Eigen::MatrixXd weighted_jt;  ///< L⁻¹ J_Pᵀ with A = L Lᵀ, so that Λ_P⁻¹ = (L⁻¹J_Pᵀ)ᵀ(L⁻¹J_Pᵀ)
  Eigen::VectorXd tau_null, tau_secondary, v_task;
  Eigen::VectorXd tau_field;   ///< the field's (and tracking's) torque as the mode applies it
  Eigen::VectorXd tau_others;  ///< damping, field and posture torque the yield's joint rows see
  Eigen::LLT<Eigen::MatrixXd> llt;
  /// A⁻¹ of this tick, column by column from `llt`, computed by the first that needs it
  /// (inverse_inertia() in the .cpp): the yield's joint rows and the override.
  Eigen::MatrixXd inverse_inertia;
  bool inverse_inertia_ready = false;  ///< inverse_inertia is this tick's
};

/// Sets the pose the primary task holds to the end effector's pose at q.
void hold_current_pose(const Model& model, int ee, ControllerData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Starts the torque history at g(q) (the torque the robot applies at rest before control
/// starts) and no avoidance torque. Requires forward kinematics at q in data.dynamics.
void reset_torque_history(const Model& model, const ControllerOptions& options,
                          ControllerData& data);

/// Sets the tracking task's origin x_0 to its point's world position at q (no-op without one).
void hold_tracking_origin(const Model& model, const TrackingTaskOptions& tracking,
                          ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// One control tick at state (q, q̇) with the link–obstacle pairs the scene query found: fills
/// data.tau and the per-tick results. `dt` (s) is the control period, for the torque-rate
/// limit (0: no rate limit, as for a one-off evaluation). Pairs beyond ρ_0 are ignored; so are
/// pairs with a non-finite distance, witness point or normal (counted in data.skipped_pairs).
/// Under penetration (ρ < 0) the field's magnitude is its bounded maximum at ρ_min and its
/// direction the signed-distance normal. Every entry of data.tau is finite and within the
/// torque limits: a non-finite entry (which only a broken model or state could give) is
/// replaced by 0 and counted in data.non_finite_ticks. Allocation-free once `data.active` has
/// capacity for the pairs. Preconditions: options.torque_limits has n entries; `ee` is a link
/// index; the limit vectors are empty or have n entries.
void compute_control(const Model& model, int ee, const ControllerOptions& options,
                     ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& v,
                     const std::vector<LinkProximity>& proximities, double dt = 0.0);

/// The final step of every tick: data.tau clamped to the torque limits and to the torque rate
/// from data.tau_previous (as the FCI's rate limiter does), non-finite entries replaced by 0
/// (counted in data.non_finite_ticks), the saturation flags set, and data.tau_previous = data.tau.
/// For a caller that commands a torque of its own in place of the tick's (app::ClosedLoop's
/// planned escape), with data.tau_previous the last tick's torque.
void clamp_torque(const Model& model, const ControllerOptions& options, ControllerData& data,
                  double dt);

/// compute_control for a caller that has already run forward_kinematics(model, data.dynamics,
/// q) at the measured q (the run loop does, to place the links for the scene query): the same
/// tick without computing the kinematics twice.
void compute_control_at_kinematics(const Model& model, int ee, const ControllerOptions& options,
                                   ControllerData& data, const Eigen::Ref<const Eigen::VectorXd>& v,
                                   const std::vector<LinkProximity>& proximities, double dt);

}  // namespace nsq::core
