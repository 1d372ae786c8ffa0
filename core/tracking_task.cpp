#include "core/tracking_task.hpp"

#include <cmath>

namespace nsq::core {

const char* profile_name(TargetProfile profile) {
  return profile == TargetProfile::kStep ? "step" : "sine";
}

double TrackingTaskOptions::target_offset(double t) const {
  if (t < start_time) return 0.0;
  if (profile == TargetProfile::kStep) return amplitude;
  return amplitude * std::sin(2.0 * M_PI * (t - start_time) / period);
}

}  // namespace nsq::core
