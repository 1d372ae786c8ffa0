#include "app/sim/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <ostream>
#include <set>
#include <sstream>
#include <thread>

#include "app/cli/inspect.hpp"  // UsageError
#include "app/files/yaml_reader.hpp"
#include "app/sim/interrupt.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

// A name as one safe path component: letters, digits, '.', '_' and '-'; others become '_'.
std::string folder_name(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) c = '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

// Progress of the runs, reported as each finishes: a line per run, or on a terminal one line
// rewritten in place.
class Progress {
 public:
  Progress(const BatchOptions& options, size_t total)
      : out_(options.progress),
        terminal_(options.progress_is_terminal),
        total_(total),
        started_(std::chrono::steady_clock::now()) {}

  void finished(const std::string& name, const std::string& mode, RunStatus status) {
    if (out_ == nullptr) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    char text[512];
    std::snprintf(text, sizeof text, "[%zu/%zu] %7.1f s  %s %s: %s", done_, total_, elapsed,
                  name.c_str(), mode.c_str(), status_name(status));
    if (terminal_) {
      *out_ << "\r\033[K" << text << std::flush;
      if (done_ == total_) *out_ << "\n" << std::flush;
    } else {
      *out_ << text << "\n" << std::flush;
    }
  }

 private:
  std::ostream* out_;
  bool terminal_;
  size_t total_;
  size_t done_ = 0;
  std::chrono::steady_clock::time_point started_;
  std::mutex mutex_;
};

}  // namespace

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path.string() + ": cannot be read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

Shard parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  const auto whole = [](const std::string& s, int& value) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    value = std::stoi(s);
    return true;
  };
  Shard shard;
  if (slash == std::string::npos || !whole(text.substr(0, slash), shard.index) ||
      !whole(text.substr(slash + 1), shard.count) || shard.count < 1 ||
      shard.index >= shard.count) {
    throw UsageError("--shard: expected I/N with 0 <= I < N (e.g. 0/4), got '" + text + "'");
  }
  return shard;
}

std::vector<AvoidanceMode> parse_mode_list(const std::string& text, const std::string& option) {
  std::vector<AvoidanceMode> modes;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const auto mode = core::parse_avoidance_mode(name);
    if (!mode) {
      throw UsageError(option + ": '" + name +
                       "' is not a mode (expected none, unprojected, projected, full)");
    }
    if (std::find(modes.begin(), modes.end(), *mode) != modes.end()) {
      throw UsageError(option + ": '" + name + "' is given twice");
    }
    modes.push_back(*mode);
  }
  if (modes.empty()) throw UsageError(option + ": expected at least one mode");
  return modes;
}

const char* status_name(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kInvalid:
      return "invalid";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

void parallel_for(size_t count, int jobs, const std::function<void(size_t)>& body) {
  const size_t threads = std::min<size_t>(std::max(1, jobs), count);
  std::atomic<size_t> next{0};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (size_t i = next++; i < count; i = next++) {
      try {
        body(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
      }
    }
  };
  if (threads <= 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (size_t t = 0; t < threads; ++t)
      pool.emplace_back(work);
    for (std::thread& thread : pool)
      thread.join();
  }
  if (first_error) std::rethrow_exception(first_error);
}

std::vector<BatchItem> load_batch_items(const std::vector<std::string>& files,
                                        const std::optional<std::vector<AvoidanceMode>>& modes,
                                        int jobs) {
  std::vector<BatchItem> items(files.size());
  parallel_for(files.size(), jobs, [&](size_t i) {
    BatchItem& item = items[i];
    item.file = files[i];
    item.name = fs::path(files[i]).stem().string();
    try {
      item.scenario = load_scenario(files[i]);
      item.name = item.scenario->name;
      item.modes = modes ? *modes : item.scenario->avoidance.modes;
    } catch (const ScenarioError& error) {
      item.error = one_line(error.what());
    } catch (const std::exception& error) {
      item.error = one_line(files[i] + ": " + error.what());
    }
    if (!item.scenario && modes) item.modes = *modes;
  });
  // Two scenarios of one name would write the same output folder.
  std::map<std::string, std::string> used;
  for (BatchItem& item : items) {
    if (!item.scenario) continue;
    const auto [it, fresh] = used.emplace(folder_name(item.name), item.file);
    if (!fresh) {
      item.scenario.reset();
      item.error = item.file + ": scenario name '" + item.name + "' is also used by " + it->second +
                   " (their outputs would collide; rename one)";
    }
  }
  return items;
}

std::vector<BatchRun> batch_runs(const std::vector<BatchItem>& items) {
  std::vector<BatchRun> runs;
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].modes.empty()) {
      runs.push_back({i, std::nullopt});
      continue;
    }
    for (AvoidanceMode mode : items[i].modes)
      runs.push_back({i, mode});
  }
  return runs;
}

std::vector<BatchResult> run_batch(const std::vector<BatchItem>& items,
                                   const std::vector<BatchRun>& runs, const BatchOptions& options) {
  std::vector<size_t> mine;
  for (size_t r = 0; r < runs.size(); ++r) {
    if (options.shard.owns(r)) mine.push_back(r);
  }
  // Longest first, so that the last run to start is a short one (ties: run order).
  const auto cost = [&](size_t r) {
    const std::optional<Scenario>& s = items[runs[r].item].scenario;
    return s ? s->simulation.duration / s->simulation.dt * (1.0 + s->obstacles.size()) : 0.0;
  };
  std::vector<size_t> order(mine.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cost(mine[a]) > cost(mine[b]); });

  if (!options.out_dir.empty()) fs::create_directories(options.out_dir);
  std::vector<BatchResult> results(mine.size());
  Progress progress(options, mine.size());
  parallel_for(order.size(), options.jobs, [&](size_t k) {
    const size_t slot = order[k];
    const BatchRun& run = runs[mine[slot]];
    const BatchItem& item = items[run.item];
    BatchResult& result = results[slot];
    result.run = mine[slot];
    const std::string mode = run.mode ? core::mode_name(*run.mode) : "";
    if (interrupt_signal() != 0) {
      result.status = RunStatus::kInterrupted;
      result.error = "not started: " + signal_name(interrupt_signal());
    } else if (!item.scenario) {
      result.status = RunStatus::kInvalid;
      result.error = item.error;
    } else {
      try {
        RunOptions run_options;
        const fs::path dir =
            options.out_dir.empty() ? fs::path() : options.out_dir / folder_name(item.name) / mode;
        if (options.write_timeseries) run_options.out_dir = dir;
        result.summary = run_scenario(*item.scenario, *run.mode, run_options);
        if (!dir.empty() && !options.write_timeseries) {
          fs::create_directories(dir);
          write_file_atomically(dir / "summary.json",
                                summary_json(*result.summary, *item.scenario).dump(2) + "\n");
        }
        result.status = RunStatus::kOk;
      } catch (const Interrupted& interrupted) {
        result.status = RunStatus::kInterrupted;
        result.summary.reset();
        result.error = std::string("stopped: ") + interrupted.what();
      } catch (const std::exception& error) {
        result.status = RunStatus::kFailed;
        result.summary.reset();
        result.error = one_line(std::string("error: ") + error.what());
      } catch (...) {
        result.status = RunStatus::kFailed;
        result.summary.reset();
        result.error = "error: unknown exception";
      }
    }
    progress.finished(item.name, mode, result.status);
  });
  return results;
}

SummaryTable batch_table(const std::vector<BatchItem>& items, const std::vector<BatchRun>& runs,
                         const std::vector<BatchResult>& results,
                         const std::vector<std::string>& extra_columns) {
  SummaryTable table;
  const std::vector<std::string> summary = summary_columns();
  table.columns.push_back("run");
  table.columns.push_back("status");
  table.columns.insert(table.columns.end(), summary.begin(), summary.end());
  table.columns.insert(table.columns.end(), extra_columns.begin(), extra_columns.end());
  table.columns.push_back("error");
  for (const BatchResult& result : results) {
    const BatchRun& run = runs[result.run];
    const BatchItem& item = items[run.item];
    std::vector<std::string> row;
    row.push_back(std::to_string(result.run));
    row.push_back(status_name(result.status));
    if (result.summary) {
      const std::vector<std::string> cells = summary_cells(*result.summary, *item.scenario);
      row.insert(row.end(), cells.begin(), cells.end());
    } else {
      // What is known of a run that did not happen: which scenario and mode it was.
      std::vector<std::string> cells(summary.size());
      for (size_t c = 0; c < summary.size(); ++c) {
        if (summary[c] == "scenario") cells[c] = item.name;
        if (summary[c] == "mode" && run.mode) cells[c] = core::mode_name(*run.mode);
        if (summary[c] == "scenario_file") cells[c] = item.file;
      }
      row.insert(row.end(), cells.begin(), cells.end());
    }
    std::vector<std::string> extra = item.extra;
    extra.resize(extra_columns.size());
    row.insert(row.end(), extra.begin(), extra.end());
    row.push_back(result.error);
    table.rows.push_back(std::move(row));
  }
  return table;
}

nlohmann::ordered_json batch_manifest(const std::string& kind, const std::string& name,
                                      const std::vector<BatchItem>& items,
                                      const std::vector<BatchRun>& runs, const Shard& shard) {
  // What identifies the batch: every run's file, name, mode, content and extra cells.
  std::string identity = kind + "\n";
  for (const BatchRun& run : runs) {
    const BatchItem& item = items[run.item];
    identity += item.file + "\t" + item.name + "\t" + (run.mode ? core::mode_name(*run.mode) : "") +
                "\t" + (item.scenario ? item.scenario->content_hash : "");
    for (const std::string& cell : item.extra)
      identity += "\t" + cell;
    identity += "\n";
  }
  nlohmann::ordered_json manifest;
  manifest["kind"] = kind;
  manifest["name"] = name;
  manifest["runs"] = runs.size();
  manifest["run_list_hash"] = yaml::fnv1a_hex(identity);
  manifest["nsq_version"] = NSQ_VERSION;
  manifest["shard"] = {{"index", shard.index}, {"count", shard.count}};
  return manifest;
}

void write_batch_summary(const fs::path& dir, const SummaryTable& table,
                         const nlohmann::ordered_json& manifest) {
  fs::create_directories(dir);
  write_file_atomically(dir / "summary.csv", to_csv(table));
  write_file_atomically(dir / "batch.json", manifest.dump(2) + "\n");
}

namespace {

// DIR/batch.json, with the keys a merge needs.
nlohmann::ordered_json read_manifest(const fs::path& manifest_file) {
  nlohmann::ordered_json manifest;
  try {
    manifest = nlohmann::ordered_json::parse(read_file(manifest_file));
    for (const char* key : {"kind", "name", "runs", "run_list_hash", "shard"}) {
      if (!manifest.contains(key)) throw std::runtime_error(std::string("no '") + key + "'");
    }
    manifest["shard"].at("index").get<int>();
    manifest["shard"].at("count").get<int>();
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& error) {
    throw UsageError(manifest_file.string() + ": not a batch manifest: " + error.what());
  }
  return manifest;
}

// Fails unless `manifest` is of the same batch and split as `first` (read from `first_dir`).
// Non-const: a key missing from either compares as null (operator[] adds it, as null).
void check_same_batch(nlohmann::ordered_json& manifest, nlohmann::ordered_json& first,
                      const fs::path& manifest_file, const fs::path& first_dir) {
  for (const char* key : {"kind", "name", "runs", "run_list_hash", "nsq_version"}) {
    if (manifest[key] != first[key]) {
      throw UsageError(manifest_file.string() + ": " + key + " " + manifest[key].dump() +
                       " differs from " + first[key].dump() + " in " + first_dir.string() +
                       ": not a shard of the same batch");
    }
  }
  const int index = manifest["shard"]["index"].get<int>();
  const int count = manifest["shard"]["count"].get<int>();
  if (count != first["shard"]["count"].get<int>()) {
    throw UsageError(manifest_file.string() + ": shard " + std::to_string(index) + "/" +
                     std::to_string(count) + " is from a split into " + std::to_string(count) +
                     ", the others into " + first["shard"]["count"].dump());
  }
}

// DIR/summary.csv of a shard.
SummaryTable read_shard_table(const fs::path& csv_file) {
  try {
    return parse_csv(read_file(csv_file), csv_file.string());
  } catch (const UsageError&) {
    throw;
  } catch (const std::exception& error) {
    throw UsageError(error.what());
  }
}

// Moves the table's rows into `rows` by run number; each must be a run of `shard`, once.
void take_shard_rows(SummaryTable& table, const Shard& shard, const fs::path& csv_file,
                     std::map<long, std::vector<std::string>>& rows) {
  for (std::vector<std::string>& row : table.rows) {
    const std::optional<double> run = cell_number(row.empty() ? "" : row.front());
    if (!run || *run < 0 || *run != static_cast<double>(static_cast<long>(*run)) ||
        !shard.owns(static_cast<size_t>(*run))) {
      throw UsageError(csv_file.string() + ": row '" + (row.empty() ? "" : row.front()) +
                       "' is not a run of shard " + std::to_string(shard.index) + "/" +
                       std::to_string(shard.count));
    }
    if (!rows.emplace(static_cast<long>(*run), std::move(row)).second) {
      throw UsageError(csv_file.string() + ": run " + std::to_string(static_cast<long>(*run)) +
                       " appears twice");
    }
  }
}

}  // namespace

MergedBatch merge_batches(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw UsageError("merge: expected at least one shard folder");
  MergedBatch merged;
  std::map<long, std::vector<std::string>> rows;
  std::set<int> shards;
  for (const fs::path& dir : dirs) {
    const fs::path manifest_file = dir / "batch.json";
    nlohmann::ordered_json manifest = read_manifest(manifest_file);
    const Shard shard{manifest["shard"]["index"].get<int>(), manifest["shard"]["count"].get<int>()};
    if (merged.manifest.is_null()) {
      merged.manifest = manifest;
    } else {
      check_same_batch(manifest, merged.manifest, manifest_file, dirs.front());
    }
    if (!shards.insert(shard.index).second) {
      throw UsageError(manifest_file.string() + ": shard " + std::to_string(shard.index) + "/" +
                       std::to_string(shard.count) + " is given twice");
    }
    const fs::path csv_file = dir / "summary.csv";
    SummaryTable table = read_shard_table(csv_file);
    if (merged.table.columns.empty()) {
      merged.table.columns = table.columns;
    } else if (table.columns != merged.table.columns) {
      throw UsageError(csv_file.string() + ": its columns differ from " +
                       (dirs.front() / "summary.csv").string());
    }
    take_shard_rows(table, shard, csv_file, rows);
  }
  const int count = merged.manifest["shard"]["count"].get<int>();
  for (int i = 0; i < count; ++i) {
    if (shards.count(i) == 0) {
      throw UsageError("merge: shard " + std::to_string(i) + "/" + std::to_string(count) +
                       " is missing");
    }
  }
  const long total = merged.manifest["runs"].get<long>();
  if (static_cast<long>(rows.size()) != total) {
    throw UsageError("merge: the shards hold " + std::to_string(rows.size()) + " runs, the batch " +
                     std::to_string(total) + " (an unfinished shard?)");
  }
  for (auto& [run, row] : rows)
    merged.table.rows.push_back(std::move(row));
  merged.manifest["shard"] = {{"index", 0}, {"count", 1}};
  return merged;
}

void stop_if_interrupted(const std::vector<BatchItem>& items, const std::vector<BatchRun>& runs,
                         const std::vector<BatchResult>& results, std::ostream& err) {
  const int signal = interrupt_signal();
  if (signal == 0) return;
  std::string finished;
  size_t count = 0;
  for (const BatchResult& result : results) {
    if (result.status == RunStatus::kInterrupted) continue;
    const BatchRun& run = runs[result.run];
    finished += "  " + items[run.item].name + " " +
                (run.mode ? core::mode_name(*run.mode) : "(no mode)") + ": " +
                status_name(result.status) + "\n";
    ++count;
  }
  err << "nsq: " << signal_name(signal) << ": stopped; " << count << " of " << results.size()
      << " runs finished" << (count > 0 ? ":\n" : "\n") << finished
      << "nsq: summary.csv and batch.json not written (the finished runs' own files are)\n";
  throw Interrupted(signal);
}

int batch_exit_status(const SummaryTable& table) {
  int status = 0;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& s = table.cell(r, "status");
    if (s == "invalid") status = 2;
    if (s == "failed" && status == 0) status = 1;
  }
  return status;
}

std::string batch_errors(const SummaryTable& table) {
  std::string out;
  std::set<std::string> said;  // an invalid file fails every one of its modes the same way
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::string& status = table.cell(r, "status");
    if (status == "ok") continue;
    const std::string& file = table.cell(r, "scenario_file");
    const std::string& error = table.cell(r, "error");
    std::string line;
    if (status == "invalid") {
      line = error.rfind(file, 0) == 0 ? error : file + ": " + error;
    } else {
      line = file + " (" + table.cell(r, "mode") + "): " + error;
    }
    if (said.insert(line).second) out += line + "\n";
  }
  return out;
}

}  // namespace nsq::app
