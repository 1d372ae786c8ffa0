#pragma once
// The readable table `nsq run` and `nsq compare` print: runs side by side, one column per mode.

#include <string>
#include <vector>

#include "app/sim/run.hpp"

namespace nsq::app {

/// The summaries side by side as a readable table, one column per mode. The secondary tracking
/// task's rows are left out when no run has a value for them.
std::string comparison_table(const std::vector<RunSummary>& summaries);

}  // namespace nsq::app
