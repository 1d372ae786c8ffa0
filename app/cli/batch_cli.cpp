#include "app/cli/batch_cli.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "app/cli/inspect.hpp"  // UsageError
#include "app/cli/slurm_script.hpp"
#include "app/files/expect.hpp"
#include "app/files/scenario_overrides.hpp"
#include "app/files/sweep.hpp"
#include "app/report/sweep_stats.hpp"
#include "app/sim/batch.hpp"

namespace nsq::app {
int default_jobs() {
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

namespace fs = std::filesystem;

BatchOptions batch_options(int jobs, const std::string& shard, const fs::path& out) {
  BatchOptions options;
  options.jobs = jobs > 0 ? jobs : default_jobs();
  options.shard = parse_shard(shard);
  options.out_dir = out;
  options.progress = &std::cout;
  options.progress_is_terminal = ::isatty(STDOUT_FILENO) != 0;
  return options;
}

// The sweep's statistics files from its summary table (the same for a full run and a merge).
void write_sweep_reports(const fs::path& dir, const std::string& title, const SummaryTable& table,
                         std::ostream& out) {
  const std::vector<RunMetrics> metrics = metrics_from_table(table);
  const std::vector<ModeAggregate> aggregates = aggregate_by_mode(metrics);
  const PairedComparison paired = compare_paired(metrics, "projected", "unprojected");
  const std::string markdown = sweep_markdown(title, aggregates, paired);
  write_file_atomically(dir / "aggregate.csv", aggregate_csv(aggregates));
  write_file_atomically(dir / "paired.csv", paired_csv(paired));
  write_file_atomically(dir / "report.md", markdown);
  out << markdown;
}

int finish(const SummaryTable& table, const fs::path& out, bool print_table) {
  if (print_table) std::cout << readable_table(table);
  const std::string errors = batch_errors(table);
  if (!errors.empty()) std::cerr << errors;
  std::cout << "wrote " << (out / "summary.csv").string() << " (" << table.rows.size()
            << " runs)\n";
  return batch_exit_status(table);
}

}  // namespace

void reseed_sweep(Sweep& sweep, const std::string& file, const std::string& option,
                  std::uint64_t seed) {
  if (!sweep.random) {
    throw UsageError(file + ": " + option +
                     ": the sweep's sample is a grid; only a random sample "
                     "(sample: {type: random, count, seed}) has a seed");
  }
  sweep.seed = seed;
}

BatchCommands::BatchCommands(CLI::App& cli) {
  const std::string jobs_help =
      "Worker threads (default: the number of cores, " + std::to_string(default_jobs()) + " here)";
  const std::string shard_help =
      "Run only shard I of N: the runs whose index i (in the full run list) has i mod N = I";

  batch_ = cli.add_subcommand(
      "batch", "Run many scenarios in every mode in parallel; summary.csv and a table");
  batch_->add_option("files", files_, "Scenario files (YAML)")->required();
  batch_->add_option("--modes", modes_,
                     "Comma-separated modes for every scenario (default: each scenario's "
                     "avoidance.modes)");
  batch_->add_option("--jobs,-j", jobs_, jobs_help)->check(CLI::PositiveNumber);
  batch_->add_option("--out", out_,
                     "Output folder (default out/batch): summary.csv, batch.json, and "
                     "NAME/MODE/{timeseries.csv,summary.json}");
  batch_->add_option("--shard", shard_, shard_help)->capture_default_str();
  add_slurm_options(batch_);

  sweep_ = cli.add_subcommand(
      "sweep", "Run a parameter sweep: per-run summaries, per-mode statistics, paired comparison");
  sweep_->add_option("file", sweep_file_, "Sweep file (YAML)")->required();
  sweep_->add_option("--jobs,-j", jobs_, jobs_help)->check(CLI::PositiveNumber);
  sweep_->add_option("--out", out_,
                     "Output folder (default out/<sweep name>): summary.csv, aggregate.csv, "
                     "paired.csv, report.md, batch.json, NAME/MODE/summary.json");
  sweep_->add_option("--shard", shard_, shard_help)->capture_default_str();
  sweep_->add_flag("--timeseries", timeseries_, "Also write every run's timeseries.csv");
  sweep_->add_option("--set", sweep_sets_,
                     "Override a key of the base scenario before it is checked, as run --set "
                     "does: KEY=VALUE (repeatable); the sweep's own parameters still set theirs");
  sweep_
      ->add_option("--seed", seed_,
                   "Draw the random sample with this seed instead of the file's sample.seed: "
                   "another sample of the same distribution (a held-out check); an error for "
                   "a grid sweep")
      ->check(CLI::Range(std::uint64_t{0}, kMaxSeed));
  add_slurm_options(sweep_);

  merge_ = cli.add_subcommand(
      "merge", "Combine the output folders of a batch's or sweep's shards into the full result");
  merge_->add_option("dirs", merge_dirs_, "Shard output folders (each with batch.json)")
      ->required();
  merge_->add_option("--out", out_, "Output folder for the merged summary")->required();

  check_ = cli.add_subcommand(
      "check", "Run scenarios in the modes their expect blocks name and check the expectations");
  check_->add_option("files", check_files_, "Scenario files (YAML) with expect blocks")->required();
  check_->add_option("--jobs,-j", jobs_, jobs_help)->check(CLI::PositiveNumber);
  check_->add_option("--out", out_, "Also write NAME/MODE/{timeseries.csv,summary.json} here");
}

void BatchCommands::add_slurm_options(CLI::App* command) {
  CLI::Option* slurm =
      command
          ->add_option("--slurm", slurm_,
                       "Run nothing here: write OUT/slurm.sh, a Slurm job array of N shards "
                       "and a merge job after them (afterok); submit it with "
                       "`sbatch OUT/slurm.sh`, the merged result lands in OUT")
          ->check(CLI::PositiveNumber);
  slurm->excludes(command->get_option("--shard"));
  slurm->excludes(command->get_option("--jobs"));
  command->add_option("--partition", partition_, "With --slurm: the partition of the jobs")
      ->needs(slurm);
  command->add_option("--time", time_, "With --slurm: each job's time limit (Slurm's --time)")
      ->needs(slurm);
  command
      ->add_option("--cpus-per-task", cpus_per_task_,
                   "With --slurm: cores of each shard, which runs that many worker threads")
      ->check(CLI::PositiveNumber)
      ->needs(slurm)
      ->capture_default_str();
}

int BatchCommands::write_slurm_job(const std::string& name, const std::vector<std::string>& command,
                                   const fs::path& out) const {
  SlurmJob job;
  job.name = "nsq-" + name;
  job.nsq = fs::canonical("/proc/self/exe");
  job.workdir = fs::current_path();
  job.command = command;
  job.out = fs::absolute(out).lexically_normal();
  job.shards = slurm_;
  job.partition = partition_;
  job.time = time_;
  job.cpus_per_task = cpus_per_task_;
  const fs::path script = write_slurm_script(job);
  std::cout << "wrote " << script.string() << " (" << slurm_ << " shards and a merge job)\n"
            << "submit it with: sbatch " << shell_quote(script.string()) << "\n";
  return 0;
}

std::optional<int> BatchCommands::run() const {
  if (*batch_) return run_batch_command();
  if (*sweep_) return run_sweep_command();
  if (*merge_) return run_merge_command();
  if (*check_) return run_check_command();
  return std::nullopt;
}

int BatchCommands::run_batch_command() const {
  const fs::path out = out_.empty() ? fs::path("out/batch") : fs::path(out_);
  if (slurm_ > 0) {
    std::vector<std::string> command{"batch"};
    command.insert(command.end(), files_.begin(), files_.end());
    if (!modes_.empty()) {
      parse_mode_list(modes_, "--modes");  // a bad list fails here, not in every shard
      command.insert(command.end(), {"--modes", modes_});
    }
    return write_slurm_job("batch", command, out);
  }
  BatchOptions options = batch_options(jobs_, shard_, out);
  std::optional<std::vector<AvoidanceMode>> modes;
  if (!modes_.empty()) modes = parse_mode_list(modes_, "--modes");
  const std::vector<BatchItem> items = load_batch_items(files_, modes, options.jobs);
  const std::vector<BatchRun> runs = batch_runs(items);
  const std::vector<BatchResult> results = run_batch(items, runs, options);
  stop_if_interrupted(items, runs, results, std::cerr);
  const SummaryTable table = batch_table(items, runs, results, {});
  write_batch_summary(out, table, batch_manifest("batch", "batch", items, runs, options.shard));
  return finish(table, out, true);
}

int BatchCommands::run_sweep_command() const {
  std::vector<ScenarioOverride> overrides;
  for (const std::string& set : sweep_sets_)
    overrides.push_back(parse_override(set));
  Sweep sweep = load_sweep(sweep_file_, overrides);
  if (seed_) reseed_sweep(sweep, sweep_file_, "--seed", *seed_);
  const fs::path out = out_.empty() ? fs::path("out") / sweep.name : fs::path(out_);
  if (slurm_ > 0) {
    std::vector<std::string> command{"sweep", sweep_file_};
    if (timeseries_) command.push_back("--timeseries");
    if (seed_) {
      command.push_back("--seed");
      command.push_back(std::to_string(*seed_));
    }
    for (const std::string& set : sweep_sets_) {
      command.push_back("--set");
      command.push_back(set);
    }
    return write_slurm_job(sweep.name, command, out);
  }
  BatchOptions options = batch_options(jobs_, shard_, out);
  options.write_timeseries = timeseries_;
  const std::vector<std::vector<SweepValue>> points = sweep_points(sweep);
  std::vector<BatchItem> items(points.size());
  parallel_for(points.size(), options.jobs, [&](size_t i) {
    BatchItem& item = items[i];
    item.file = sweep.file;
    item.scenario = sweep_variant(sweep, points[i], i);
    item.name = item.scenario->name;
    item.modes = sweep.modes;
    item.extra = sweep_cells(sweep, points[i], *item.scenario);
  });
  const std::vector<BatchRun> runs = batch_runs(items);
  std::cout << sweep.name << ": " << items.size() << " variants x " << sweep.modes.size()
            << " modes = " << runs.size() << " runs";
  if (options.shard.count > 1) {
    std::cout << ", shard " << options.shard.index << "/" << options.shard.count;
  }
  std::cout << "\n";
  const std::vector<BatchResult> results = run_batch(items, runs, options);
  stop_if_interrupted(items, runs, results, std::cerr);
  const SummaryTable table = batch_table(items, runs, results, sweep_columns(sweep));
  nlohmann::ordered_json manifest = batch_manifest("sweep", sweep.name, items, runs, options.shard);
  if (sweep.random) manifest["seed"] = sweep.seed;  // the file's, or --seed's
  write_batch_summary(out, table, manifest);
  write_sweep_reports(out, sweep.name, table, std::cout);
  return finish(table, out, false);
}

int BatchCommands::run_merge_command() const {
  std::vector<fs::path> dirs(merge_dirs_.begin(), merge_dirs_.end());
  const MergedBatch merged = merge_batches(dirs);
  const fs::path out = out_;
  write_batch_summary(out, merged.table, merged.manifest);
  const bool sweep = merged.manifest["kind"] == "sweep";
  if (sweep) {
    write_sweep_reports(out, merged.manifest["name"].get<std::string>(), merged.table, std::cout);
  }
  return finish(merged.table, out, !sweep);
}

int BatchCommands::run_check_command() const {
  BatchOptions options = batch_options(jobs_, "0/1", out_);
  options.progress = nullptr;
  std::vector<BatchItem> items = load_batch_items(check_files_, std::nullopt, options.jobs);
  for (BatchItem& item : items) {
    if (!item.scenario) continue;
    item.modes = expectation_modes(*item.scenario);
    if (item.modes.empty()) {
      item.error = item.file + ": no expect block: nothing to check";
      item.scenario.reset();
    }
  }
  const std::vector<BatchRun> runs = batch_runs(items);
  const std::vector<BatchResult> results = run_batch(items, runs, options);
  stop_if_interrupted(items, runs, results, std::cerr);
  int status = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    const BatchItem& item = items[i];
    if (!item.scenario) {
      std::cerr << "nsq: " << item.error << "\n";
      status = 2;
      continue;
    }
    std::vector<RunSummary> summaries;
    bool ran = true;
    for (const BatchResult& result : results) {
      if (runs[result.run].item != i) continue;
      if (result.summary) {
        summaries.push_back(*result.summary);
      } else {
        std::cerr << "nsq: " << item.file << " (" << core::mode_name(*runs[result.run].mode)
                  << "): " << result.error << "\n";
        ran = false;
      }
    }
    if (!ran) {
      status = std::max(status, 1);
      continue;
    }
    const std::vector<ExpectationCheck> checks = check_expectations(*item.scenario, summaries);
    int failed = 0;
    for (const ExpectationCheck& c : checks)
      failed += c.passed ? 0 : 1;
    std::cout << item.file << ": " << checks.size() - failed << " of " << checks.size()
              << " expectations hold\n"
              << expectation_report(checks);
    if (failed > 0) status = std::max(status, 1);
  }
  return status;
}

}  // namespace nsq::app
