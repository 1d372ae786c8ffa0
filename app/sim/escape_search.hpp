#pragma once
// Could any motion have avoided the obstacle? An offline search, independent of the controller,
// for a joint trajectory within the robot's limits that keeps a scenario's moving obstacles off
// the arm, the end-effector task let go: what a contact of a run under `safety` priority is to
// be measured against (README "Which contacts could be avoided").
//
// From the moment the arm, held still at q0, first comes within `start_clearance` of an
// obstacle (about where safety priority starts to yield, avoidance.critical_distance), the
// joints follow accelerations that are linear between `segments` + 1 knots, the first knot 0
// (the arm starts from rest; the jerk stays bounded), each within ±limit_fraction of the
// acceleration limit; velocities are held within that fraction of their limits and every joint
// brakes, at that acceleration, before the position limits. The search is the cross-entropy
// method (Rubinstein & Kroese, "The Cross-Entropy Method", Springer 2004): a Gaussian over the
// knots, sampled, refit to the best few by the least clearance over the obstacles' motion, the
// still arm always among the candidates (so the result is never worse than not moving). The
// joint torques the motion needs (A q̈ + h + g on the plant's model) and their rate are checked
// against the torque limits and the torque rate; a candidate that breaks them (or the
// acceleration limits, which braking before a position limit can ask more of) is ranked down by
// how far.
//
// What it shows, and what not: a found escape is a motion within the velocity, acceleration,
// position, torque and torque-rate limits that keeps the arm clear (so a contact there is the
// controller's); a search that finds none is evidence, not proof, that there is none (the
// search is local and sampled, and the still arm's own start time is assumed).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <vector>

#include "app/files/scenario.hpp"
#include "collision/scene.hpp"

namespace nsq::app {

struct EscapeOptions {
  double start_clearance = 0.045;  ///< m: the search starts when the still arm comes this close
  double settle = 0.3;             ///< s searched past the last obstacle's stop
  int segments = 8;                ///< acceleration pieces (knots − 1)
  int population = 100;            ///< candidates per iteration
  int elites = 10;                 ///< the best candidates the distribution is refit to
  int iterations = 30;
  double step = 0.002;  ///< s, integration step
  /// Steps between the candidates' distance queries; the still arm's and the best motion's
  /// figures are computed with one at every step.
  int check_every = 5;
  std::uint64_t seed = 1;     ///< the candidates' random stream
  double good_enough = 0.03;  ///< m: the search stops once an escape keeps this clearance
  /// m; > 0: instead of the most clearance, the escape that keeps this clearance and moves the
  /// end effector least (clearance counted up to it, less kHoldWeight × the excursion).
  double hold_margin = 0.0;
  /// The motions keep this fraction of the velocity and acceleration limits (the controller keeps
  /// 0.9: controller.limits.velocity_fraction, acceleration_fraction); ratios are reported
  /// against the full limits.
  double limit_fraction = 1.0;
  /// Also keep the best motion at every step in EscapeResult::reference (what a controller
  /// follows: plan_escape from the arm's state).
  bool keep_reference = false;
  /// After the window, each motion brakes every joint to rest (within the share of the
  /// acceleration limits, the acceleration moving at a bounded rate; at most 0.6 s), its
  /// clearance checked on the way: a motion a controller can hand back at rest. end_time is then
  /// where the best motion comes to rest.
  bool stop_at_end = false;
};

/// s: the longest an EscapeOptions::stop_at_end motion brakes after its window.
inline constexpr double kEscapeLongestStop = 0.6;
/// rad/s: a joint slower than this is taken to be at rest (a braked motion's end; a prediction
/// of the escape supervisor that has come to rest).
inline constexpr double kEscapeAtRest = 1e-3;

/// Per metre of end-effector excursion, what a hold_margin search gives up in clearance.
inline constexpr double kHoldWeight = 0.05;

struct EscapeResult {
  bool approaches = false;       ///< the still arm comes within start_clearance at all
  double start_time = 0.0;       ///< s: where the search starts
  double end_time = 0.0;         ///< s: where it ends
  double still_clearance = 0.0;  ///< m: the least clearance of the arm held still from there
  double clearance = 0.0;        ///< m: the least clearance of the best motion found
  /// The model link that clearance is on (−1: no link came within 0.5 m).
  int closest_link = -1;
  double ee_drift = 0.0;           ///< m: how far that motion takes the end effector
  double speed_ratio = 0.0;        ///< its largest |q̇_i| / q̇_max,i
  double accel_ratio = 0.0;        ///< its largest |q̈_i| / q̈_max,i
  double torque_ratio = 0.0;       ///< its largest |τ_i| / τ_max,i (A q̈ + h + g)
  double torque_rate_ratio = 0.0;  ///< its largest |τ̇_i| / τ̇_max,i
  int evaluations = 0;             ///< candidate motions simulated
  Eigen::MatrixXd knots;           ///< (segments + 1) × n, rad/s², the best motion's knots
  /// The best motion every 10 ms (5 steps): rows of t (s), q (rad), q̇ (rad/s), clearance (m);
  /// empty when the arm never approaches.
  Eigen::MatrixXd trajectory;
  /// With EscapeOptions::keep_reference: the best motion at every step, rows of t (s), q (rad),
  /// q̇ (rad/s), q̈ (rad/s²), from the start state at `start_time`.
  Eigen::MatrixXd reference;
  /// The best motion keeps the arm clear within every limit.
  bool escapes() const {
    return clearance > 0.0 && speed_ratio <= 1.0 && accel_ratio <= 1.0 + 1e-9 &&
           torque_ratio <= 1.0 && torque_rate_ratio <= 1.0;
  }
};

/// A search from a given state: what search_escape does from rest at q0 with the obstacles'
/// scripted motions, and what the escape supervisor (escape_supervisor.hpp) does from the arm's
/// measured state with the obstacles' motions extrapolated. The pointers must outlive the call.
struct EscapeProblem {
  const core::Model* model = nullptr;     ///< the motions' dynamics, end effector and limits
  const core::Model* geometry = nullptr;  ///< places the scene's links (nullptr: `model`)
  const collision::Scene* scene = nullptr;
  int ee = -1;  ///< the end effector's link in `model` (its excursion is reported)
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);
  /// Limits (rad, rad/s, rad/s², N·m, N·m/s per joint); an empty torque or rate: unchecked.
  Eigen::VectorXd lower, upper, velocity, acceleration, effort, torque_rate;
  /// The state the motions start from; `a` is its acceleration, the motions' first knot
  /// (clamped to limit_fraction of the acceleration limits).
  Eigen::VectorXd q, v, a;
  /// The search's first candidate and first mean, (segments + 1) × n knots (rad/s²; row 0 is
  /// replaced by `a`); empty: `a` kept throughout.
  Eigen::MatrixXd initial_knots;
  double start = 0.0, end = 0.0;  ///< s: the window the motions run over
  /// The obstacles' poses at time t (s), into a vector sized to the scene's obstacles.
  std::function<void(double t, std::vector<Eigen::Isometry3d>& poses)> obstacle_poses;
};

/// The cross-entropy search of `problem` (start_clearance and settle unused; approaches is set
/// and start_time and end_time are the window). The first candidate (initial_knots, or the
/// start's acceleration kept throughout) is the search's first mean and its baseline: the
/// result is the best candidate found, never worse than it; still_clearance is its clearance.
/// Throws Interrupted when a signal asks the process to stop.
EscapeResult plan_escape(const EscapeProblem& problem, const EscapeOptions& options);

/// The search on `scenario`'s plant model, obstacles and limits (robot.limits: velocity,
/// acceleration, torque rate; the URDF's positions and efforts). Requires acceleration limits
/// (the Panda's, or robot.limits.acceleration): throws std::invalid_argument without them.
/// Throws Interrupted (interrupt.hpp) when a signal asks the process to stop.
EscapeResult search_escape(const Scenario& scenario, const EscapeOptions& options = {});

}  // namespace nsq::app
