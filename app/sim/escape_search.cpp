#include "app/sim/escape_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "app/sim/closed_loop.hpp"
#include "app/sim/interrupt.hpp"
#include "collision/scene.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

namespace nsq::app {
namespace {

// A standard normal draw (Box–Muller on the top 53 bits of two draws): the same on every
// standard library, unlike std::normal_distribution.
double standard_normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// The time after which no obstacle moves (a linear motion's stop; the run's end for the others).
double last_motion_time(const Scenario& scenario) {
  double last = 0.0;
  for (const ObstacleSpec& o : scenario.obstacles) {
    switch (o.motion.kind) {
      case MotionKind::kStatic:
        break;
      case MotionKind::kLinear:
        last = std::max(last, std::min(o.motion.stop_time, scenario.simulation.duration));
        break;
      case MotionKind::kWaypoints:
        last = std::max(last, o.motion.times.empty() ? 0.0 : o.motion.times.back());
        break;
      case MotionKind::kSinusoid:
        last = scenario.simulation.duration;
        break;
    }
  }
  return std::min(last, scenario.simulation.duration);
}

// The scene query of one arm configuration at one time: the least link–obstacle distance.
class Clearance {
 public:
  explicit Clearance(const EscapeProblem& problem)
      : problem_(problem),
        geometry_(problem.geometry != nullptr ? *problem.geometry : *problem.model),
        data_(*problem.scene),
        kinematics_(geometry_),
        links_(geometry_.links.size()),
        obstacles_(problem.scene->obstacle_count()) {
    options_.cutoff = kCutoff;
  }

  // The least distance at (q, t), and the link it is on in `link` (−1: none within the cutoff).
  double at(const Eigen::VectorXd& q, double t, int& link) {
    core::forward_kinematics(geometry_, kinematics_, q);
    for (size_t l = 0; l < links_.size(); ++l)
      links_[l] = core::link_pose(geometry_, kinematics_, static_cast<int>(l));
    problem_.obstacle_poses(t, obstacles_);
    collision::compute_distances(*problem_.scene, data_, links_, obstacles_, options_);
    double least = kCutoff;
    link = -1;
    for (int index : data_.evaluated) {
      const collision::LinkObstacleDistance& pair = data_.pairs[index];
      if (pair.computed && pair.distance < least) {
        least = pair.distance;
        link = pair.link;
      }
    }
    return least;
  }

 private:
  static constexpr double kCutoff = 0.5;  // m: clearances beyond it are reported as this
  const EscapeProblem& problem_;
  const core::Model& geometry_;
  collision::SceneData data_;
  collision::QueryOptions options_;
  core::Data kinematics_;
  std::vector<Eigen::Isometry3d> links_, obstacles_;
};

// 1/s: how fast a joint's speed is steered onto the bound it reaches (limit_fraction of its
// velocity limit, or the speed it can still brake from before a position limit), so that it
// reaches the bound within a few hundredths of a second and its acceleration stays continuous.
constexpr double kSpeedGain = 20.0;
constexpr int kSampleSteps = 5;  // steps between the best motion's trajectory samples
// EscapeOptions::stop_at_end: the acceleration's lag while braking (s).
constexpr double kBrakeLag = 0.02;

struct Candidate {
  Eigen::MatrixXd knots;  // (segments + 1) × n
  EscapeResult figures;   // clearance, drift and ratios of its motion
  double score = -std::numeric_limits<double>::infinity();
};

// Simulates one candidate motion from the problem's start state and fills its figures and score.
class Rollout {
 public:
  Rollout(const EscapeProblem& problem, const EscapeOptions& options)
      : problem_(problem),
        options_(options),
        clearance_(problem),
        dynamics_(*problem.model),
        velocity_(options.limit_fraction * problem.velocity),
        acceleration_(options.limit_fraction * problem.acceleration) {
    core::forward_kinematics(*problem.model, dynamics_, problem.q);
    ee_start_ = core::link_pose(*problem.model, dynamics_, problem.ee).translation();
  }

  double clearance_at(const Eigen::VectorXd& q, double t) {
    int link = -1;
    return clearance_.at(q, t, link);
  }

  // Distances every `check_every` steps (and at the last). With `trajectory`, the motion's
  // samples every kSampleSteps steps: t, q, q̇, clearance (one row each); with `reference`,
  // every step's t, q, q̇, q̈.
  void run(Candidate& c, int check_every, Eigen::MatrixXd* trajectory = nullptr,
           Eigen::MatrixXd* reference = nullptr) {
    const EscapeProblem& p = problem_;
    const core::Model& model = *p.model;
    const int n = model.nq();
    const double h = options_.step;
    const double start = p.start;
    const int steps = static_cast<int>(std::ceil((p.end - start) / h));
    // With stop_at_end, up to kEscapeLongestStop more of braking to rest.
    const int most =
        steps + (options_.stop_at_end ? static_cast<int>(std::ceil(kEscapeLongestStop / h)) : 0);
    const double segment = (p.end - start) / options_.segments;
    Eigen::VectorXd q = p.q, v = p.v, a(n), tau_last;
    int last = most;  // the last step simulated
    EscapeResult& f = c.figures;
    f.clearance = std::numeric_limits<double>::infinity();
    f.ee_drift = f.speed_ratio = f.accel_ratio = f.torque_ratio = f.torque_rate_ratio = 0.0;
    if (trajectory != nullptr) trajectory->resize(most / kSampleSteps + 1, 2 * n + 2);
    if (reference != nullptr) {
      reference->resize(most + 2, 3 * n + 1);
      reference->row(0) << start, q.transpose(), v.transpose(), c.knots.row(0);
    }
    for (int k = 0; k <= most; ++k) {
      const double t = start + k * h;
      if (k <= steps) {
        const double x = std::min((t - start) / segment, static_cast<double>(options_.segments));
        const int piece = std::min(static_cast<int>(x), options_.segments - 1);
        const double w = x - piece;
        a = (1.0 - w) * c.knots.row(piece).transpose() + w * c.knots.row(piece + 1).transpose();
      } else {
        // Braking to rest: each joint's acceleration follows, with a lag of kBrakeLag (so that
        // the torque moves at a bounded rate), the one that steers its speed to 0 at kSpeedGain
        // within the share of its acceleration limit.
        for (int i = 0; i < n; ++i) {
          const double target = std::clamp(-kSpeedGain * v[i], -acceleration_[i], acceleration_[i]);
          a[i] += std::min(1.0, h / kBrakeLag) * (target - a[i]);
        }
      }
      // Velocity limits, and braking before the position limits at the acceleration limit:
      // each joint's speed is steered towards what they allow at kSpeedGain, so that its
      // acceleration (and the torque) stays continuous where it reaches them.
      for (int i = 0; i < n; ++i) {
        const double room_hi = std::max(0.0, p.upper[i] - q[i]);
        const double room_lo = std::max(0.0, q[i] - p.lower[i]);
        const double v_hi = std::min(velocity_[i], std::sqrt(2.0 * acceleration_[i] * room_hi));
        const double v_lo = std::max(-velocity_[i], -std::sqrt(2.0 * acceleration_[i] * room_lo));
        a[i] = std::clamp(a[i], kSpeedGain * (v_lo - v[i]), kSpeedGain * (v_hi - v[i]));
        v[i] += a[i] * h;
      }
      q += v * h;
      if (reference != nullptr) {  // row k's acceleration is the one applied from it
        reference->row(k).tail(n) = a.transpose();
        reference->row(k + 1) << t + h, q.transpose(), v.transpose(), a.transpose();
      }
      core::forward_kinematics(model, dynamics_, q);
      const Eigen::VectorXd& tau = core::rnea(model, dynamics_, v, a, p.gravity);
      for (int i = 0; i < n; ++i) {
        f.speed_ratio = std::max(f.speed_ratio, std::abs(v[i]) / p.velocity[i]);
        f.accel_ratio = std::max(f.accel_ratio, std::abs(a[i]) / p.acceleration[i]);
        if (p.effort.size() == n)
          f.torque_ratio = std::max(f.torque_ratio, std::abs(tau[i]) / p.effort[i]);
        if (k > 0 && p.torque_rate.size() == n && p.torque_rate[i] > 0) {
          f.torque_rate_ratio =
              std::max(f.torque_rate_ratio, std::abs(tau[i] - tau_last[i]) / h / p.torque_rate[i]);
        }
      }
      tau_last = tau;
      f.ee_drift = std::max(
          f.ee_drift, (core::link_pose(model, dynamics_, p.ee).translation() - ee_start_).norm());
      if (k % check_every == 0 || k == steps) {
        int link = -1;
        const double clearance = clearance_.at(q, t + h, link);
        if (clearance < f.clearance) {
          f.clearance = clearance;
          f.closest_link = link;
        }
        if (trajectory != nullptr && k % kSampleSteps == 0) {
          auto row = trajectory->row(k / kSampleSteps);
          row[0] = t + h;
          row.segment(1, n) = q.transpose();
          row.segment(1 + n, n) = v.transpose();
          row[1 + 2 * n] = clearance;
        }
      }
      if (options_.stop_at_end && k >= steps && v.cwiseAbs().maxCoeff() < kEscapeAtRest) {
        last = k;
        break;
      }
    }
    if (options_.stop_at_end) {
      f.end_time = start + (last + 1) * h;
      if (trajectory != nullptr) trajectory->conservativeResize(last / kSampleSteps + 1, 2 * n + 2);
      if (reference != nullptr) reference->conservativeResize(last + 2, 3 * n + 1);
    }
    // A motion beyond the accelerations, the torque or its rate is ranked by how far beyond.
    const double reach = options_.hold_margin > 0.0 ? std::min(f.clearance, options_.hold_margin) -
                                                          kHoldWeight * f.ee_drift
                                                    : f.clearance;
    c.score =
        reach - 0.1 * (std::max(0.0, f.accel_ratio - 1.0) + std::max(0.0, f.torque_ratio - 1.0) +
                       std::max(0.0, f.torque_rate_ratio - 1.0));
  }

 private:
  const EscapeProblem& problem_;
  const EscapeOptions& options_;
  Clearance clearance_;
  core::Data dynamics_;
  Eigen::VectorXd velocity_, acceleration_;  // what the motions keep: limit_fraction of the limits
  Eigen::Vector3d ee_start_;
};

void check_options(const EscapeOptions& options) {
  if (options.segments < 1 || options.population < 2 || options.elites < 1 ||
      options.elites > options.population || options.iterations < 1 || !(options.step > 0) ||
      options.check_every < 1 || !(options.limit_fraction > 0.0 && options.limit_fraction <= 1.0)) {
    throw std::invalid_argument("search_escape: invalid options");
  }
}

// The cross-entropy search over the knots after the first (the start's acceleration), from
// `first`, the candidate every other is measured against.
EscapeResult search(const EscapeProblem& problem, const EscapeOptions& options, Rollout& rollout,
                    const Candidate& first) {
  const int n = problem.model->nq();
  const Eigen::VectorXd& acceleration = problem.acceleration;
  EscapeResult result;
  result.approaches = true;
  result.start_time = problem.start;
  result.end_time = problem.end;
  Candidate best = first;
  int evaluations = 1;
  Eigen::MatrixXd mean = first.knots.bottomRows(options.segments);
  Eigen::MatrixXd spread(options.segments, n);
  for (int s = 0; s < options.segments; ++s)
    spread.row(s) = 0.7 * options.limit_fraction * acceleration.transpose();
  std::mt19937_64 rng(options.seed);
  std::vector<Candidate> population(options.population);
  std::vector<int> order(options.population);
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    for (int c = 0; c < options.population; ++c) {
      Candidate& candidate = population[c];
      candidate.knots = first.knots;
      for (int s = 0; s < options.segments; ++s) {
        for (int i = 0; i < n; ++i) {
          const double draw = c == 0 ? mean(s, i)  // the mean itself is always a candidate
                                     : mean(s, i) + spread(s, i) * standard_normal(rng);
          candidate.knots(s + 1, i) = std::clamp(draw, -options.limit_fraction * acceleration[i],
                                                 options.limit_fraction * acceleration[i]);
        }
      }
      throw_if_interrupted();  // Ctrl-C stops a search between candidates
      rollout.run(candidate, options.check_every);
      ++evaluations;
    }
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + options.elites, order.end(),
                      [&](int x, int y) { return population[x].score > population[y].score; });
    if (population[order[0]].score > best.score) best = population[order[0]];
    mean.setZero();
    for (int e = 0; e < options.elites; ++e)
      mean += population[order[e]].knots.bottomRows(options.segments);
    mean /= options.elites;
    spread.setZero();
    for (int e = 0; e < options.elites; ++e) {
      spread += (population[order[e]].knots.bottomRows(options.segments) - mean)
                    .array()
                    .square()
                    .matrix();
    }
    spread = (spread / options.elites).array().sqrt().matrix();
    for (int s = 0; s < options.segments; ++s)  // keeps the search from collapsing early
      spread.row(s) += 0.05 * acceleration.transpose();
    if (options.hold_margin <= 0.0 && best.figures.escapes() &&
        best.figures.clearance >= options.good_enough)
      break;
  }
  // The figures of the best motion with a distance query at every step; should they rank it
  // below the first candidate (a dip between the candidates' queries), the first it is.
  Eigen::MatrixXd* reference = options.keep_reference ? &result.reference : nullptr;
  rollout.run(best, 1, &result.trajectory, reference);
  if (best.score < first.score) {
    best = first;
    rollout.run(best, 1, &result.trajectory, reference);
  }
  const EscapeResult& f = best.figures;
  result.clearance = f.clearance;
  result.closest_link = f.closest_link;
  result.ee_drift = f.ee_drift;
  result.speed_ratio = f.speed_ratio;
  result.accel_ratio = f.accel_ratio;
  result.torque_ratio = f.torque_ratio;
  result.torque_rate_ratio = f.torque_rate_ratio;
  result.evaluations = evaluations;
  result.knots = best.knots;
  if (options.stop_at_end) result.end_time = f.end_time;
  return result;
}

}  // namespace

EscapeResult plan_escape(const EscapeProblem& problem, const EscapeOptions& options) {
  check_options(options);
  const int n = problem.model->nq();
  Rollout rollout(problem, options);
  // The first candidate: initial_knots, or the start's acceleration kept; within the share of
  // the acceleration limits.
  Candidate first;
  const bool given =
      problem.initial_knots.rows() == options.segments + 1 && problem.initial_knots.cols() == n;
  first.knots.resize(options.segments + 1, n);
  for (int i = 0; i < n; ++i) {
    const double most = options.limit_fraction * problem.acceleration[i];
    for (int s = 0; s <= options.segments; ++s) {
      const double knot = given && s > 0 ? problem.initial_knots(s, i) : problem.a[i];
      first.knots(s, i) = std::clamp(knot, -most, most);
    }
  }
  rollout.run(first, 1);
  EscapeResult result = search(problem, options, rollout, first);
  result.still_clearance = first.figures.clearance;
  return result;
}

EscapeResult search_escape(const Scenario& scenario, const EscapeOptions& options) {
  const core::Model& model = scenario.model;
  const int n = model.nq();
  const PlantLimits& limits = scenario.plant_limits;
  if (limits.acceleration.size() != n || limits.velocity.size() != n || limits.lower.size() != n ||
      limits.upper.size() != n) {
    throw std::invalid_argument(scenario.file +
                                ": robot.limits.acceleration: expected an acceleration limit for "
                                "every joint (the escape search keeps them; only the Panda's are "
                                "known without the key)");
  }
  check_options(options);
  const std::unique_ptr<collision::Scene> scene = make_distance_scene(scenario);
  EscapeProblem problem;
  problem.model = &model;
  problem.scene = scene.get();
  problem.ee = model.link_index(scenario.robot.ee);
  problem.gravity = scenario.simulation.gravity;
  problem.lower = limits.lower;
  problem.upper = limits.upper;
  problem.velocity = limits.velocity;
  problem.acceleration = limits.acceleration;
  problem.effort = scenario.controller.torque_limits;
  problem.torque_rate = limits.torque_rate;
  problem.q = scenario.robot.q0;
  problem.v = problem.a = Eigen::VectorXd::Zero(n);  // the arm starts from rest
  problem.obstacle_poses = [&](double t, std::vector<Eigen::Isometry3d>& poses) {
    for (size_t o = 0; o < poses.size(); ++o)
      poses[o] = obstacle_pose(scenario.obstacles[o], t);
  };
  // Where the still arm first comes within start_clearance.
  Rollout rollout(problem, options);
  const double last_motion = last_motion_time(scenario);
  const double scan = 0.005;
  double start = 0.0;
  while (start <= last_motion &&
         rollout.clearance_at(scenario.robot.q0, start) > options.start_clearance)
    start += scan;
  const double end = std::min(scenario.simulation.duration, last_motion + options.settle);
  if (!(start <= last_motion && start < end)) {
    EscapeResult result;
    result.start_time = start;
    result.end_time = end;
    result.knots = Eigen::MatrixXd::Zero(options.segments + 1, n);
    result.still_clearance = result.clearance = rollout.clearance_at(scenario.robot.q0, 0.0);
    return result;
  }
  problem.start = start;
  problem.end = end;
  return plan_escape(problem, options);
}

}  // namespace nsq::app
