#include "app/cli/escape_cli.hpp"

#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include "app/cli/batch_cli.hpp"  // default_jobs, reseed_sweep
#include "app/cli/inspect.hpp"    // UsageError
#include "app/files/sweep.hpp"
#include "app/report/summary_table.hpp"
#include "app/sim/batch.hpp"
#include "app/sim/escape_search.hpp"
#include "app/sim/run.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

// The variants of DIR/summary.csv (a sweep's output) that touched in some mode.
std::set<std::string> touching_variants(const std::string& dir) {
  const fs::path file = fs::path(dir) / "summary.csv";
  std::string text;
  try {
    text = read_file(file);
  } catch (const UsageError& error) {
    throw UsageError(std::string("--touching: ") + error.what());
  }
  const SummaryTable table = parse_csv(text, file.string());
  if (table.column("scenario") < 0 || table.column("contact_steps") < 0) {
    throw UsageError("--touching: " + file.string() +
                     ": expected a sweep's summary.csv (columns scenario, contact_steps)");
  }
  std::set<std::string> names;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const std::optional<double> steps = cell_number(table.cell(r, "contact_steps"));
    if (steps && *steps > 0) names.insert(table.cell(r, "scenario"));
  }
  return names;
}

std::set<size_t> variant_indices(const std::string& text, size_t count) {
  std::set<size_t> indices;
  std::stringstream stream(text);
  for (std::string item; std::getline(stream, item, ',');) {
    size_t used = 0;
    unsigned long index = 0;
    try {
      index = std::stoul(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || item.empty() || index >= count) {
      throw UsageError("--variants: '" + item + "' is not a variant index (expected 0 to " +
                       std::to_string(count - 1) + ")");
    }
    indices.insert(index);
  }
  return indices;
}

std::vector<Scenario> scenarios_to_search(const EscapeArguments& a) {
  std::vector<Scenario> scenarios;
  if (a.sweep.empty()) {
    if (!a.touching.empty() || !a.variants.empty() || a.sample_seed)
      throw UsageError("--touching, --variants and --sample-seed need --sweep");
    if (a.files.empty()) throw UsageError("expected scenario files or --sweep FILE");
    for (const std::string& file : a.files)
      scenarios.push_back(load_scenario(file));
    return scenarios;
  }
  if (!a.files.empty()) throw UsageError("give scenario files or --sweep, not both");
  Sweep sweep = load_sweep(a.sweep);
  if (a.sample_seed) reseed_sweep(sweep, a.sweep, "--sample-seed", *a.sample_seed);
  const std::vector<std::vector<SweepValue>> points = sweep_points(sweep);
  const std::set<size_t> indices =
      a.variants.empty() ? std::set<size_t>{} : variant_indices(a.variants, points.size());
  const std::set<std::string> touched =
      a.touching.empty() ? std::set<std::string>{} : touching_variants(a.touching);
  size_t matched = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!indices.empty() && indices.count(i) == 0) continue;
    Scenario variant = sweep_variant(sweep, points[i], i);
    if (!a.touching.empty() && touched.count(variant.name) == 0) continue;
    matched += touched.count(variant.name);
    scenarios.push_back(std::move(variant));
  }
  if (!a.touching.empty() && !touched.empty() && indices.empty() && matched == 0) {
    throw UsageError("--touching: none of the " + std::to_string(touched.size()) +
                     " touching runs of " + (fs::path(a.touching) / "summary.csv").string() +
                     " is a variant of " + a.sweep + " (another sweep's output?)");
  }
  return scenarios;
}

std::string number(double x, int precision = 4) {
  std::ostringstream out;
  out << std::setprecision(precision) << x;
  return out.str();
}

// The best motion's samples as CSV: t, q1…qn, dq1…dqn, clearance (%.9g).
std::string trajectory_csv(const Scenario& scenario, const Eigen::MatrixXd& samples) {
  const int n = scenario.model.nq();
  std::ostringstream out;
  out << "t";
  for (int i = 1; i <= n; ++i)
    out << ",q" << i;
  for (int i = 1; i <= n; ++i)
    out << ",dq" << i;
  out << ",clearance\n" << std::setprecision(9);
  for (Eigen::Index r = 0; r < samples.rows(); ++r) {
    for (Eigen::Index c = 0; c < samples.cols(); ++c)
      out << (c > 0 ? "," : "") << samples(r, c);
    out << "\n";
  }
  return out.str();
}

std::string link_name(const Scenario& scenario, int link) {
  return link < 0 ? std::string("-") : scenario.model.links[link].name;
}

}  // namespace

CLI::App* add_escape_command(CLI::App& cli, EscapeArguments& a) {
  CLI::App* cmd = cli.add_subcommand(
      "escape",
      "Whether any joint motion within the robot's limits (the task let go) keeps the "
      "obstacles off the arm: an offline search per scenario or sweep variant");
  cmd->add_option("files", a.files, "Scenario files");
  cmd->add_option("--sweep", a.sweep, "A sweep file: search its variants instead");
  cmd->add_option("--touching", a.touching,
                  "With --sweep: only the variants that touched in this output folder of "
                  "`nsq sweep` (its summary.csv)");
  cmd->add_option("--variants", a.variants, "With --sweep: only these variant indices (i,j,...)");
  cmd->add_option("--out", a.out,
                  "Folder for escape.csv and trajectories/NAME.csv (default: print only)");
  cmd->add_option("-j,--jobs", a.jobs, "Worker threads (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--start-clearance", a.start_clearance,
                  "m: the search starts when the arm held still comes this close")
      ->check(CLI::Range(0.001, 0.5))
      ->capture_default_str();
  cmd->add_option("--hold", a.hold,
                  "m: instead of the most clearance, the escape that keeps this much and moves "
                  "the end effector least")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--limit-fraction", a.limit_fraction,
                  "The motions keep this fraction of the velocity and acceleration limits (the "
                  "controller keeps 0.9)")
      ->check(CLI::Range(0.05, 1.0))
      ->capture_default_str();
  cmd->add_option("--iterations", a.iterations, "Cross-entropy iterations")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--seed", a.seed, "The search's random stream")->capture_default_str();
  cmd->add_option("--sample-seed", a.sample_seed,
                  "With --sweep: its random sample drawn with this seed, as `nsq sweep --seed` "
                  "draws it")
      ->check(CLI::Range(std::uint64_t{0}, kMaxSeed));
  return cmd;
}

int run_escape_command(const EscapeArguments& a) {
  const std::vector<Scenario> scenarios = scenarios_to_search(a);
  EscapeOptions options;
  options.start_clearance = a.start_clearance;
  options.iterations = a.iterations;
  options.hold_margin = a.hold;
  options.limit_fraction = a.limit_fraction;
  options.seed = a.seed;
  std::vector<EscapeResult> results(scenarios.size());
  const int jobs = a.jobs > 0 ? a.jobs : default_jobs();
  parallel_for(scenarios.size(), jobs,
               [&](size_t i) { results[i] = search_escape(scenarios[i], options); });
  SummaryTable table;
  table.columns = {"scenario",           "approaches",   "start_time_s", "still_clearance_m",
                   "escape_clearance_m", "closest_link", "escapes",      "ee_drift_m",
                   "speed_ratio",        "accel_ratio",  "torque_ratio", "torque_rate_ratio",
                   "evaluations"};
  std::cout << std::left << std::setw(34) << "scenario" << std::right << std::setw(9) << "start s"
            << std::setw(12) << "still mm" << std::setw(12) << "escape mm" << std::setw(14)
            << "closest" << std::setw(9) << "escapes" << std::setw(10) << "ee mm" << std::setw(9)
            << "torque" << std::setw(9) << "rate"
            << "\n";
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const EscapeResult& r = results[i];
    table.rows.push_back(
        {scenarios[i].name, r.approaches ? "true" : "false", number(r.start_time, 6),
         number(r.still_clearance, 6), number(r.clearance, 6),
         link_name(scenarios[i], r.closest_link), r.escapes() ? "true" : "false",
         number(r.ee_drift, 6), number(r.speed_ratio, 6), number(r.accel_ratio, 6),
         number(r.torque_ratio, 6), number(r.torque_rate_ratio, 6), std::to_string(r.evaluations)});
    std::cout << std::left << std::setw(34) << scenarios[i].name << std::right << std::fixed
              << std::setprecision(3) << std::setw(9) << r.start_time << std::setprecision(1)
              << std::setw(12) << 1000 * r.still_clearance << std::setw(12) << 1000 * r.clearance
              << std::setw(14) << link_name(scenarios[i], r.closest_link) << std::setw(9)
              << (r.escapes() ? "yes" : "no") << std::setw(10) << 1000 * r.ee_drift
              << std::setprecision(2) << std::setw(9) << r.torque_ratio << std::setw(9)
              << r.torque_rate_ratio << std::defaultfloat << "\n";
  }
  if (!a.out.empty()) {
    fs::create_directories(fs::path(a.out) / "trajectories");
    for (size_t i = 0; i < scenarios.size(); ++i) {
      if (results[i].trajectory.rows() == 0) continue;
      write_file_atomically(fs::path(a.out) / "trajectories" / (scenarios[i].name + ".csv"),
                            trajectory_csv(scenarios[i], results[i].trajectory));
    }
    write_file_atomically(fs::path(a.out) / "escape.csv", to_csv(table));
    std::cout << "wrote " << (fs::path(a.out) / "escape.csv").string() << "\n";
  }
  return 0;
}

}  // namespace nsq::app
