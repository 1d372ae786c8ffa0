#pragma once
// Statistics over a sweep's runs: per mode the distribution of the main metrics, and paired
// comparisons of one mode against another on the same variants (projected against
// unprojected): win rates and median ratios. Computed from summary.csv's rows, so that a merge
// of shards gives the same numbers as the full run.

#include <optional>
#include <string>
#include <vector>

#include "app/report/summary_table.hpp"

namespace nsq::app {

/// What the statistics need of one run.
struct RunMetrics {
  std::string variant;  ///< pairs runs across modes (the scenario name)
  std::string mode;
  bool ok = true;             ///< false: the run did not happen; no metrics
  bool reached_zone = false;  ///< a link came within ρ_0 (the field had work to do)
  double min_clearance_m = 0.0;
  double peak_force_N = 0.0;
  double force_impulse_Ns = 0.0;
  double ee_pos_drift_max_m = 0.0;
  int contact_steps = 0;
  bool reflex = false;   ///< a real arm would have stopped (summary.json's `reflex`)
  bool yielded = false;  ///< the task yielded to avoidance (task_yield_time_s > 0)
  bool escaped = false;  ///< the run followed a planned escape (escapes > 0, avoidance.escape)
  double max_joint_speed_ratio = 0.0, max_joint_accel_ratio = 0.0, max_torque_rate_ratio = 0.0;
  /// summary.json's min_task_sigma (unset in a table written before it existed)
  std::optional<double> min_task_sigma;
};

/// The rows of a summary table as metrics.
std::vector<RunMetrics> metrics_from_table(const SummaryTable& table);

struct Statistic {
  int n = 0;
  double mean = 0.0, median = 0.0, min = 0.0, max = 0.0;  ///< 0 when n = 0
  double p90 = 0.0;  ///< the 90th percentile (nearest rank), 0 when n = 0
};
/// Mean, median (mean of the middle two for an even count), min, max and 90th percentile.
Statistic describe_values(std::vector<double> values);

struct ModeAggregate {
  std::string mode;
  int runs = 0;          ///< rows of the mode
  int failed = 0;        ///< of which did not run (left out of the statistics)
  int contact_runs = 0;  ///< of which the obstacle touched the arm
  int reflex_runs = 0;   ///< of which a real arm would have stopped on a limit
  int yield_runs = 0;    ///< of which the task yielded (safety priority)
  int escape_runs = 0;   ///< of which a planned escape was followed (safety priority)
  Statistic min_clearance_m, peak_force_N, force_impulse_Ns, ee_pos_drift_max_m;
  Statistic drift_without_contact_m;  ///< ee drift over the runs without contact
  Statistic drift_without_yield_m;    ///< ee drift over the runs in which the task never yielded
  Statistic speed_ratio, accel_ratio, torque_rate_ratio;  ///< the runs' largest limit ratios
  /// The runs' min_task_sigma (the closest each came to a singularity of the held task), and how
  /// many of the runs below kNearSingular reflexed.
  Statistic task_sigma;
  int near_singular_runs = 0, near_singular_reflex_runs = 0;
};
/// σ_min(J_P) below which a sweep's statistics count a run as having passed near a singularity
/// (README, "Sweeps nobody tuned": on the held-out sweeps most reflexes are below it).
inline constexpr double kNearSingular = 0.02;
/// One aggregate per mode, in order of first appearance.
std::vector<ModeAggregate> aggregate_by_mode(const std::vector<RunMetrics>& runs);

/// One metric compared over the active pairs: a win is the mode being better (larger
/// clearance; smaller force or impulse), a tie equal within 1 ppm.
struct PairedMetric {
  int wins = 0, ties = 0, losses = 0;
  double win_rate = 0.0;      ///< wins / active pairs (0 when there are none)
  int ratio_count = 0;        ///< pairs whose ratio is defined (both values > 0)
  double median_ratio = 0.0;  ///< median of mode / baseline over those (0 when none)
};

struct PairedComparison {
  std::string mode, baseline;
  int pairs = 0;         ///< variants run without failure in both modes
  int active_pairs = 0;  ///< of which a link came within ρ_0 in either (identical otherwise)
  PairedMetric min_clearance_m, peak_force_N, force_impulse_Ns;
};
PairedComparison compare_paired(const std::vector<RunMetrics>& runs, const std::string& mode,
                                const std::string& baseline);

/// aggregate.csv and paired.csv.
std::string aggregate_csv(const std::vector<ModeAggregate>& aggregates);
std::string paired_csv(const PairedComparison& comparison);
/// The same as a Markdown report with a title.
std::string sweep_markdown(const std::string& title, const std::vector<ModeAggregate>& aggregates,
                           const PairedComparison& comparison);

}  // namespace nsq::app
