#pragma once
// Batches: many scenarios in many modes, run in parallel (one run per worker at a time, each
// with its own world, scene and controller data; the scenarios are shared read-only), a
// deterministic share of them per shard, and the shards merged back into the one summary a
// full run gives.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/report/summary_table.hpp"
#include "app/sim/run.hpp"

namespace nsq::app {

/// Which share of a batch's runs one process does: run i (0-based, in the batch's order)
/// belongs to shard i mod count.
struct Shard {
  int index = 0;
  int count = 1;
  bool owns(size_t run) const {
    return static_cast<int>(run % static_cast<size_t>(count)) == index;
  }
};

/// The bytes of `path`; throws UsageError naming it when it cannot be read.
std::string read_file(const std::filesystem::path& path);

/// Parses `I/N` (0 ≤ I < N); throws UsageError naming --shard otherwise.
Shard parse_shard(const std::string& text);

/// Parses a comma-separated list of mode names, none repeated; throws UsageError naming
/// `option` otherwise.
std::vector<AvoidanceMode> parse_mode_list(const std::string& text, const std::string& option);

enum class RunStatus {
  kOk,           ///< ran to the end
  kInvalid,      ///< the scenario failed validation (ScenarioError); nothing ran
  kFailed,       ///< the run threw
  kInterrupted,  ///< SIGINT or SIGTERM stopped it, or came before it started; nothing written
};
const char* status_name(RunStatus status);

/// One scenario of a batch, loaded, or the reason it could not be.
struct BatchItem {
  std::string file;                  ///< as given; named in errors
  std::string name;                  ///< the scenario's name, or the file's stem when invalid
  std::optional<Scenario> scenario;  ///< nullopt: invalid
  std::string error;                 ///< why it is invalid
  std::vector<AvoidanceMode> modes;  ///< the modes to run it in, in order
  std::vector<std::string> extra;    ///< extra cells of its rows (a sweep's parameters)
};

/// One run: an item in one mode (no mode for an invalid item whose modes are unknown).
struct BatchRun {
  size_t item = 0;
  std::optional<AvoidanceMode> mode;
};

struct BatchResult {
  size_t run = 0;  ///< index in the batch's run list
  RunStatus status = RunStatus::kOk;
  std::string error;                  ///< for kInvalid and kFailed, one line
  std::optional<RunSummary> summary;  ///< for kOk
};

/// Runs body(0), …, body(count − 1) on `jobs` threads (each index once, in any order);
/// rethrows the first exception a body threw once all threads have finished.
void parallel_for(size_t count, int jobs, const std::function<void(size_t)>& body);

/// Loads every file on `jobs` threads. An invalid file becomes an item with its error; a second
/// file with an already used scenario name too (their outputs would collide). `modes` replaces
/// each scenario's avoidance.modes when given.
std::vector<BatchItem> load_batch_items(const std::vector<std::string>& files,
                                        const std::optional<std::vector<AvoidanceMode>>& modes,
                                        int jobs);

/// The batch's run list: items in order, each in its modes in order.
std::vector<BatchRun> batch_runs(const std::vector<BatchItem>& items);

struct BatchOptions {
  int jobs = 1;  ///< worker threads
  Shard shard;
  /// Outputs go to DIR/<name>/<mode>/ (summary.json, and timeseries.csv if write_timeseries);
  /// empty: nothing is written.
  std::filesystem::path out_dir;
  bool write_timeseries = true;
  std::ostream* progress = nullptr;   ///< where progress goes; nullptr: nowhere
  bool progress_is_terminal = false;  ///< one updating line instead of a line per run
};

/// Runs this shard's runs of `runs` on options.jobs threads, longest first; one run that fails
/// does not stop the others. Results in run-list order. After SIGINT or SIGTERM
/// (interrupt.hpp) the runs under way stop and the rest do not start: their status is
/// kInterrupted.
std::vector<BatchResult> run_batch(const std::vector<BatchItem>& items,
                                   const std::vector<BatchRun>& runs, const BatchOptions& options);

/// summary.csv: `run`, `status`, the summary columns, `extra_columns` (each item's extra cells),
/// `error`; one row per result.
SummaryTable batch_table(const std::vector<BatchItem>& items, const std::vector<BatchRun>& runs,
                         const std::vector<BatchResult>& results,
                         const std::vector<std::string>& extra_columns);

/// batch.json: what a merge checks shards against (kind, name, run count, a hash of the run
/// list, nsq version) and which shard this is.
nlohmann::ordered_json batch_manifest(const std::string& kind, const std::string& name,
                                      const std::vector<BatchItem>& items,
                                      const std::vector<BatchRun>& runs, const Shard& shard);

/// Writes DIR/summary.csv and DIR/batch.json.
void write_batch_summary(const std::filesystem::path& dir, const SummaryTable& table,
                         const nlohmann::ordered_json& manifest);

struct MergedBatch {
  SummaryTable table;               ///< every shard's rows, in run order
  nlohmann::ordered_json manifest;  ///< as a full (unsharded) run writes it
};

/// Reads DIR/batch.json and DIR/summary.csv of each shard and combines them into what the full
/// run writes. Throws UsageError when the folders are not the complete, non-overlapping shards
/// of one batch.
MergedBatch merge_batches(const std::vector<std::filesystem::path>& dirs);

/// When a signal stopped the batch: reports on `err` which runs finished (name and mode) and
/// that summary.csv was not written, and throws Interrupted. Does nothing otherwise.
void stop_if_interrupted(const std::vector<BatchItem>& items, const std::vector<BatchRun>& runs,
                         const std::vector<BatchResult>& results, std::ostream& err);

/// 2 if a row is `invalid`, else 1 if a row is `failed`, else 0.
int batch_exit_status(const SummaryTable& table);

/// The `file: error` lines of the rows that did not run, for stderr.
std::string batch_errors(const SummaryTable& table);

}  // namespace nsq::app
