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
#include <cstdint>

#include "app/files/scenario.hpp"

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
};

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
  /// The best motion keeps the arm clear within every limit.
  bool escapes() const {
    return clearance > 0.0 && speed_ratio <= 1.0 && accel_ratio <= 1.0 + 1e-9 &&
           torque_ratio <= 1.0 && torque_rate_ratio <= 1.0;
  }
};

/// The search on `scenario`'s plant model, obstacles and limits (robot.limits: velocity,
/// acceleration, torque rate; the URDF's positions and efforts). Requires acceleration limits
/// (the Panda's, or robot.limits.acceleration): throws std::invalid_argument without them.
/// Throws Interrupted (interrupt.hpp) when a signal asks the process to stop.
EscapeResult search_escape(const Scenario& scenario, const EscapeOptions& options = {});

}  // namespace nsq::app
