#include "app/sim/posture_recovery.hpp"

#include <algorithm>

#include "core/posture_task.hpp"

namespace nsq::app {

PostureRecovery::PostureRecovery(const Eigen::VectorXd& target, double threshold)
    : target_(target), threshold_(threshold) {}

void PostureRecovery::observe(double t, const Eigen::Ref<const Eigen::VectorXd>& q) {
  final_error_ = core::posture_error(q, target_);
  if (final_error_ >= threshold_) {
    below_since_.reset();
  } else if (!below_since_) {
    below_since_ = t;
  }
}

std::optional<double> PostureRecovery::recovery_time(double last_exit) const {
  if (!below_since_) return std::nullopt;
  return std::max(0.0, *below_since_ - last_exit);
}

}  // namespace nsq::app
