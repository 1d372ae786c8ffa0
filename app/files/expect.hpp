#pragma once
// A scenario's expectations (`expect:` blocks) checked against its runs: what `nsq check` and
// the scripted-approach tests assert.

#include <string>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/sim/run.hpp"

namespace nsq::app {

/// The result of one check on one run.
struct ExpectationCheck {
  AvoidanceMode mode = AvoidanceMode::kNone;
  std::string check;     ///< the key, e.g. "min_clearance_above"
  std::string wanted;    ///< e.g. "> 20 mm"
  std::string measured;  ///< e.g. "51.94 mm"
  bool passed = false;
  int line = 0;  ///< of the block in the scenario file
};

/// The modes the expectations need runs of, in order of first mention.
std::vector<AvoidanceMode> expectation_modes(const Scenario& scenario);

/// Every check of every block against the summary of its mode's run. Throws
/// std::invalid_argument when `summaries` lacks a mode a block needs.
std::vector<ExpectationCheck> check_expectations(const Scenario& scenario,
                                                 const std::vector<RunSummary>& summaries);

/// One line per check: `PASS|FAIL  mode  check  measured (wanted)`.
std::string expectation_report(const std::vector<ExpectationCheck>& checks);

}  // namespace nsq::app
