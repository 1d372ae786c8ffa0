#include "app/sim/limit_monitor.hpp"

#include <algorithm>
#include <cmath>

namespace nsq::app {
namespace {

void raise(std::optional<double>& ratio, double value) {
  ratio = std::max(ratio.value_or(0.0), value);
}

}  // namespace

Eigen::VectorXd panda_acceleration_limits(const core::Model& model) {
  if (model.nq() != 7) return {};
  for (int i = 0; i < 7; ++i) {
    if (model.joints[i].name != "panda_joint" + std::to_string(i + 1)) return {};
  }
  Eigen::VectorXd limits(7);
  limits << 15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0;
  return limits;
}

LimitMonitor::LimitMonitor(const core::Model& model, PlantLimits limits, double dt,
                           const Eigen::VectorXd& tau_start)
    : model_(model),
      limits_(std::move(limits)),
      dt_(dt),
      v_previous_(Eigen::VectorXd::Zero(model.nq())),
      tau_previous_(tau_start) {}

void LimitMonitor::check(double t, const char* limit, int joint, double value, double bound,
                         bool& broken) {
  if (!(std::abs(value) > bound)) return;
  broken = true;
  if (!reflex_) reflex_ = Reflex{limit, model_.joints[joint].name, t, value, bound};
}

void LimitMonitor::observe(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           const Eigen::VectorXd& tau) {
  bool broken = false;
  for (int i = 0; i < model_.nq(); ++i) {
    if (limits_.lower.size() > i) {
      if (q[i] < limits_.lower[i]) check(t, "position", i, q[i], limits_.lower[i], broken);
      if (q[i] > limits_.upper[i]) check(t, "position", i, q[i], limits_.upper[i], broken);
    }
    if (limits_.velocity.size() > i && limits_.velocity[i] > 0) {
      raise(speed_, std::abs(v[i]) / limits_.velocity[i]);
      check(t, "velocity", i, v[i], limits_.velocity[i], broken);
    }
    if (!first_ && limits_.acceleration.size() > i) {
      raise(accel_, std::abs(v[i] - v_previous_[i]) / dt_ / limits_.acceleration[i]);
    }
    if (limits_.torque_rate.size() > i && limits_.torque_rate[i] > 0) {
      const double rate = (tau[i] - tau_previous_[i]) / dt_;
      // A rate within rounding of the limit is the limiter at work, not a violation.
      const double bound = limits_.torque_rate[i] * (1.0 + 1e-9);
      raise(rate_, std::abs(rate) / limits_.torque_rate[i]);
      check(t, "torque_rate", i, rate, bound, broken);
    }
  }
  if (broken) ++violations_;
  v_previous_ = v;
  tau_previous_ = tau;
  first_ = false;
}

}  // namespace nsq::app
