#pragma once
// The posture metrics of a run (issue 20): how far the arm ends from its posture q_d, and how
// long after the last link leaves ρ_0 it takes to come back within a threshold of it.

#include <Eigen/Core>
#include <optional>

namespace nsq::app {

class PostureRecovery {
 public:
  /// `target` is q_d (the posture task's, or q0 without one), rad; `threshold` the largest
  /// joint error counted as back, rad (1°). The target is copied.
  explicit PostureRecovery(const Eigen::VectorXd& target, double threshold);

  /// One tick at time t (s) with joint positions q (rad).
  void observe(double t, const Eigen::Ref<const Eigen::VectorXd>& q);

  /// max_i |q_i − q_d,i| at the last tick observed, rad.
  double final_error() const { return final_error_; }

  /// s from `last_exit` (the last link leaving ρ_0) to the error staying below the threshold
  /// to the end; 0 when it was already below at that exit; nullopt when the run ends above it.
  std::optional<double> recovery_time(double last_exit) const;

 private:
  Eigen::VectorXd target_;
  double threshold_;
  double final_error_ = 0.0;
  std::optional<double> below_since_;  // s: the error has stayed below the threshold since
};

}  // namespace nsq::app
