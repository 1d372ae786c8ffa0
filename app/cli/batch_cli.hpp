#pragma once
// The `nsq` subcommands over many runs: batch, sweep, merge and check (README "Batches and
// sweeps"). Part of the nsq executable, not of the library.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace nsq::app {

struct Sweep;

/// Worker threads when --jobs is not given: the number of cores (at least 1).
int default_jobs();

/// `--seed N` of a command over a sweep (sweep, escape): draws `sweep`'s random sample with N
/// instead of the file's sample.seed; a UsageError naming `file` and `option` for a grid.
void reseed_sweep(Sweep& sweep, const std::string& file, const std::string& option,
                  std::uint64_t seed);

class BatchCommands {
 public:
  /// Adds the subcommands to `cli`; the object must outlive its parsing.
  explicit BatchCommands(CLI::App& cli);

  /// Runs the subcommand the command line chose, if it is one of these, and returns its exit
  /// status; nullopt otherwise. Errors in the input files are ScenarioErrors or UsageErrors
  /// thrown to the caller (exit 2).
  std::optional<int> run() const;

 private:
  int run_batch_command() const;
  int run_sweep_command() const;
  int run_merge_command() const;
  int run_check_command() const;
  void add_slurm_options(CLI::App* command);
  // With --slurm: writes the job script for `command` (nsq's arguments) and returns 0.
  int write_slurm_job(const std::string& name, const std::vector<std::string>& command,
                      const std::filesystem::path& out) const;

  CLI::App* batch_ = nullptr;
  CLI::App* sweep_ = nullptr;
  CLI::App* merge_ = nullptr;
  CLI::App* check_ = nullptr;
  std::vector<std::string> files_;
  std::string sweep_file_;
  std::vector<std::string> sweep_sets_;  ///< sweep --set KEY=VALUE, on the base scenario
  std::optional<std::uint64_t> seed_;    ///< sweep --seed: a random sample's seed over the file's
  std::vector<std::string> merge_dirs_;
  std::vector<std::string> check_files_;
  std::string modes_;
  int jobs_ = 0;
  std::string out_;
  std::string shard_ = "0/1";
  bool timeseries_ = false;
  int slurm_ = 0;  ///< --slurm N: 0 runs here
  std::string partition_;
  std::string time_;
  int cpus_per_task_ = 1;
};

}  // namespace nsq::app
