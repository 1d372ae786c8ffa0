#include "app/sim/escape_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "app/sim/closed_loop.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

namespace nsq::app {
namespace {

// The motion's tracking gains (1/s², 1/s): critically damped at 20 rad/s, the end-effector
// task's own (kp_position, kd_position).
constexpr double kTrackingStiffness = 400.0;
constexpr double kTrackingDamping = 40.0;
// m: how much more clearance than the reactive law's prediction a motion must keep to be followed.
constexpr double kGain = 0.001;
// m/s: how fast a gap may close beyond the obstacles' speed and what a prediction showed of the
// arm's own motion (the model's error, the reactive law's response to what it did not foresee).
constexpr double kClosingSpeed = 0.5;
// A prediction ends early where nothing moves any more: every obstacle slower than kStill
// (m/s) and every joint slower than kEscapeAtRest and accelerating less than kSteady (rad/s²).
constexpr double kStill = 1e-4;
constexpr double kSteady = 1e-2;
constexpr int kPredictionTicks = 2;
// s: after a motion not followed, the least time before the next search (the predictions go on).
constexpr double kReplanWait = 0.1;

// The search online: fewer candidates than `nsq escape`'s offline search (a run waits for it),
// the motion's knots every 75 ms of the horizon, steps of 2 ms, distances every 20 ms (every step
// for the best).
EscapeOptions online_options(const Scenario& scenario, const core::JointLimitOptions& limits) {
  EscapeOptions options;
  options.segments =
      std::max(2, static_cast<int>(std::lround(scenario.avoidance.escape.horizon / 0.075)));
  options.population = 48;
  options.elites = 6;
  options.iterations = 10;
  options.step = scenario.simulation.dt * std::max(1.0, std::round(0.002 / scenario.simulation.dt));
  options.check_every = 10;
  options.good_enough = 0.5 * scenario.controller.priority.critical_distance;
  options.limit_fraction = std::min(limits.velocity_fraction, limits.acceleration_fraction);
  options.keep_reference = true;
  options.stop_at_end = true;
  return options;
}

}  // namespace

EscapeSupervisor::EscapeSupervisor(const Scenario& scenario, const core::ControllerOptions& options,
                                   const collision::Scene& scene,
                                   const collision::QueryOptions& query,
                                   const std::vector<bool>& field_acts_on)
    : scenario_(scenario),
      options_(options),
      scene_(scene),
      query_(query),
      field_acts_on_(field_acts_on),
      model_(scenario.controller_model),
      ee_(scenario.controller_model.link_index(scenario.robot.ee)),
      scene_data_(scene),
      dynamics_(scenario.controller_model),
      plant_kinematics_(scenario.model),
      link_poses_(scenario.model.links.size()),
      poses_(scenario.obstacles.size()),
      seen_(scenario.obstacles.size()),
      velocity_(scenario.obstacles.size(), Eigen::Vector3d::Zero()) {}

void EscapeSupervisor::restart() {
  seen_once_ = false;
  next_check_ = next_plan_ = 0.0;
  has_motion_ = false;
  std::fill(velocity_.begin(), velocity_.end(), Eigen::Vector3d::Zero());
  predictions_ = plans_ = escapes_ = 0;
  last_prediction_ = INFINITY;
}

void EscapeSupervisor::obstacles_at(double t, std::vector<Eigen::Isometry3d>& poses) const {
  for (size_t o = 0; o < poses.size(); ++o) {
    poses[o] = seen_[o];
    poses[o].translation() += (t - seen_time_) * velocity_[o];
  }
}

bool EscapeSupervisor::following(double t) const {
  return has_motion_ && t < motion_.end_time;
}

void EscapeSupervisor::update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                              const core::ControllerData& control,
                              const std::vector<core::LinkProximity>& proximities,
                              const std::vector<Eigen::Isometry3d>& obstacle_poses) {
  // The obstacles' velocities from their last two poses.
  for (size_t o = 0; o < seen_.size(); ++o) {
    if (seen_once_ && t > seen_time_) {
      velocity_[o] = (obstacle_poses[o].translation() - seen_[o].translation()) / (t - seen_time_);
    }
    seen_[o] = obstacle_poses[o];
  }
  seen_time_ = t;
  seen_once_ = true;
  if (following(t)) return;
  has_motion_ = false;
  if (t < next_check_) return;
  const double critical = options_.priority.critical_distance;
  bool near = control.activation > 0.0;
  for (const core::LinkProximity& p : proximities)
    near = near || p.distance < critical;
  if (!near) return;
  const EscapeSpec& spec = scenario_.avoidance.escape;
  last_prediction_ = predict(t, t + spec.horizon, q, v, control, true);
  ++predictions_;
  // The next check: a prediction that keeps L over the horizon stays above the margin for
  // the new part of the next one for as long as the gap can close at the obstacles' speed and
  // kClosingSpeed more (the arm's own motion is in the prediction): (L − margin) / closing, at
  // least `check`, at most half the horizon.
  double closing = kClosingSpeed;
  double fastest = 0.0;
  for (const Eigen::Vector3d& velocity : velocity_)
    fastest = std::max(fastest, velocity.norm());
  closing += fastest;
  const double wait =
      std::clamp((last_prediction_ - spec.margin) / closing, spec.check, 0.5 * spec.horizon);
  next_check_ = t + wait - 0.5 * scenario_.simulation.dt;
  if (!(last_prediction_ < spec.margin) || t < next_plan_) return;

  // The arm's acceleration under the last command, the motion's first knot.
  const int n = model_.nq();
  core::forward_kinematics(model_, dynamics_, q);
  const Eigen::MatrixXd& a = core::compute_mass_matrix(model_, dynamics_);
  const Eigen::VectorXd& h_plus_g =
      core::compute_nonlinear_effects(model_, dynamics_, v, options_.gravity);
  const core::JointLimitOptions& limits = options_.limits;
  EscapeProblem problem;
  problem.model = &model_;
  problem.geometry = scenario_.controller_kinematics_differ ? &scenario_.model : nullptr;
  problem.scene = &scene_;
  problem.ee = ee_;
  problem.gravity = options_.gravity;
  problem.lower = limits.lower.array() + limits.position_margin;
  problem.upper = limits.upper.array() - limits.position_margin;
  problem.velocity = limits.velocity;
  problem.acceleration = limits.acceleration;
  problem.effort = options_.torque_limits;
  problem.torque_rate = Eigen::VectorXd::Constant(n, limits.torque_rate);
  problem.q = q;
  problem.v = v;
  problem.a = a.llt().solve(control.tau - h_plus_g);
  problem.start = t;
  problem.end = t + spec.horizon;
  problem.obstacle_poses = [this](double time, std::vector<Eigen::Isometry3d>& poses) {
    obstacles_at(time, poses);
  };
  EscapeOptions search = online_options(scenario_, limits);
  search.seed = static_cast<std::uint64_t>(plans_) + 1;
  // The reactive law over the longest window a motion can take (its braking included): what a
  // motion is compared with, and the search's first candidate, its accelerations at the knots.
  Prediction reactive;
  predict(t, problem.end + kEscapeLongestStop, q, v, control, false, &reactive);
  problem.initial_knots.resize(search.segments + 1, n);
  problem.initial_knots.row(0) = problem.a.transpose();
  const double segment = spec.horizon / search.segments;
  for (int s = 1; s <= search.segments; ++s) {
    const size_t k = std::min(reactive.acceleration.size() - 1,
                              static_cast<size_t>(std::lround(s * segment / reactive.step)));
    problem.initial_knots.row(s) = reactive.acceleration[k].transpose();
  }
  ++plans_;
  EscapeResult motion = plan_escape(problem, search);
  const bool within = motion.speed_ratio <= 1.0 && motion.accel_ratio <= 1.0 + 1e-9 &&
                      motion.torque_ratio <= 1.0 && motion.torque_rate_ratio <= 1.0;
  // The reactive law over the motion's own window, to compare alike.
  double alike = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < reactive.clearance.size() && t + k * reactive.step < motion.end_time; ++k)
    alike = std::min(alike, reactive.clearance[k]);
  if (!within || !(motion.clearance > alike + kGain)) {
    next_plan_ = t + kReplanWait - 0.5 * scenario_.simulation.dt;
    return;
  }
  motion_ = std::move(motion);
  has_motion_ = true;
  ++escapes_;
}

double EscapeSupervisor::predict(double t, double end, const Eigen::VectorXd& q0,
                                 const Eigen::VectorXd& v0, const core::ControllerData& control,
                                 bool stop_below_margin, Prediction* record) {
  // The prediction's period: kPredictionTicks control periods (its torque rate per period
  // scaled to match), which halves its cost; the prediction stays within 2 mm of the run's own
  // (EscapePrediction test).
  const double dt = kPredictionTicks * scenario_.simulation.dt;
  const int steps = static_cast<int>(std::ceil((end - t) / dt));
  core::ControllerData data = control;  // the reactive law's own state, carried on
  const core::ControllerOptions& options = options_;
  Eigen::VectorXd q = q0, v = v0, qdd(model_.nq());
  double least = std::numeric_limits<double>::infinity();
  bool still = true;  // no obstacle moves: an arm come to rest stays there
  for (const Eigen::Vector3d& velocity : velocity_)
    still = still && velocity.norm() < kStill;
  if (record != nullptr) record->step = dt;
  for (int k = 0; k < steps; ++k) {
    const double time = t + k * dt;
    place_links(scenario_, q, data.dynamics, plant_kinematics_, link_poses_);
    obstacles_at(time, poses_);
    collision::compute_distances(scene_, scene_data_, link_poses_, poses_, query_);
    const double clearance =
        collect_proximities(scene_data_, field_acts_on_, options.field.rho0, proximities_);
    least = std::min(least, clearance);
    if (stop_below_margin && least < scenario_.avoidance.escape.margin) break;  // enough said
    data.tracking.target_offset = options.tracking.target_offset(time);
    core::compute_control_at_kinematics(model_, ee_, options, data, v, proximities_, dt);
    const Eigen::VectorXd& h_plus_g =
        core::compute_nonlinear_effects(model_, data.dynamics, v, options.gravity);
    qdd = data.llt.solve(data.tau - h_plus_g);
    if (record != nullptr) {
      record->clearance.push_back(clearance);
      record->acceleration.push_back(qdd);
    }
    v += qdd * dt;
    q += v * dt;
    if (record == nullptr && still && v.cwiseAbs().maxCoeff() < kEscapeAtRest &&
        qdd.cwiseAbs().maxCoeff() < kSteady)
      break;
  }
  return least;
}

void EscapeSupervisor::command(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::MatrixXd& a, const Eigen::VectorXd& h_plus_g,
                               Eigen::VectorXd& tau) const {
  const Eigen::MatrixXd& r = motion_.reference;
  const int n = model_.nq();
  // The reference between its samples (every search step), linear in time.
  const double step = r.rows() > 1 ? r(1, 0) - r(0, 0) : 1.0;
  const double x = std::clamp((t - r(0, 0)) / step, 0.0, static_cast<double>(r.rows() - 1));
  const Eigen::Index k = std::min<Eigen::Index>(static_cast<Eigen::Index>(x), r.rows() - 2);
  const double w = x - static_cast<double>(k);
  const auto at = [&](int column) {
    return ((1.0 - w) * r.row(k).segment(column, n) + w * r.row(k + 1).segment(column, n))
        .transpose();
  };
  const Eigen::VectorXd acceleration =
      at(1 + 2 * n) + kTrackingDamping * (at(1 + n) - v) + kTrackingStiffness * (at(1) - q);
  tau.noalias() = a * acceleration;
  tau += h_plus_g;
}

}  // namespace nsq::app
