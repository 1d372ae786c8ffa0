#pragma once
// The `nsq escape` subcommand (README "Which contacts could be avoided"): for scenarios, or a
// sweep's variants, whether any joint motion within the robot's limits keeps the obstacles off
// the arm (app/sim/escape_search.hpp). Part of the nsq executable, not of the library.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace nsq::app {

/// The subcommand's options as given on the command line, filled in by CLI11 while parsing.
struct EscapeArguments {
  std::vector<std::string> files;  ///< scenario files
  std::string sweep;               ///< a sweep file (instead of scenario files)
  std::string touching;            ///< a sweep's output folder: only its variants that touched
  std::string variants;            ///< comma-separated variant indices of the sweep
  std::string out;                 ///< folder for escape.csv (default: none)
  int jobs = 0;                    ///< 0: the number of cores
  double start_clearance = 0.045;
  double hold = 0.0;            ///< m, EscapeOptions::hold_margin
  double limit_fraction = 1.0;  ///< EscapeOptions::limit_fraction
  int iterations = 30;
  unsigned long long seed = 1;
  std::optional<std::uint64_t> sample_seed;  ///< --sample-seed: the sweep's sample drawn with it
};

/// Adds the subcommand and its options to `cli`, writing them into `arguments` (which must
/// outlive the parsing), and returns it.
CLI::App* add_escape_command(CLI::App& cli, EscapeArguments& arguments);

/// Runs the subcommand and returns its exit status (0). Bad options are UsageErrors, bad files
/// ScenarioErrors, both thrown to the caller.
int run_escape_command(const EscapeArguments& arguments);

}  // namespace nsq::app
