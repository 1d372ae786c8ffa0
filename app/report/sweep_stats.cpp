#include "app/report/sweep_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace nsq::app {
namespace {

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", x);
  return text;
}

std::string fixed(const char* format, double x) {
  char text[48];
  std::snprintf(text, sizeof text, format, x);
  return text;
}

bool tied(double a, double b) {
  return std::abs(a - b) <= 1e-6 * std::max(std::abs(a), std::abs(b));
}

// Counts wins of `a` over `b` (larger is better when `larger_wins`) and their ratios.
PairedMetric compare(const std::vector<std::pair<double, double>>& pairs, bool larger_wins) {
  PairedMetric m;
  std::vector<double> ratios;
  for (const auto& [a, b] : pairs) {
    if (tied(a, b)) {
      ++m.ties;
    } else if ((a > b) == larger_wins) {
      ++m.wins;
    } else {
      ++m.losses;
    }
    if (a > 0 && b > 0) ratios.push_back(a / b);
  }
  m.win_rate = pairs.empty() ? 0.0 : static_cast<double>(m.wins) / pairs.size();
  const Statistic r = describe_values(ratios);
  m.ratio_count = r.n;
  m.median_ratio = r.median;
  return m;
}

struct MetricName {
  const char* key;
  const char* title;
  const char* unit;
  double scale;
};
const MetricName kMetrics[] = {
    {"min_clearance_m", "min clearance", "mm", 1e3},
    {"peak_force_N", "peak force", "N", 1.0},
    {"force_impulse_Ns", "force impulse", "N s", 1.0},
    {"ee_pos_drift_max_m", "ee drift", "mm", 1e3},
};

const Statistic& statistic(const ModeAggregate& a, int metric) {
  switch (metric) {
    case 0:
      return a.min_clearance_m;
    case 1:
      return a.peak_force_N;
    case 2:
      return a.force_impulse_Ns;
    default:
      return a.ee_pos_drift_max_m;
  }
}

const PairedMetric& paired_metric(const PairedComparison& c, int metric) {
  switch (metric) {
    case 0:
      return c.min_clearance_m;
    case 1:
      return c.peak_force_N;
    default:
      return c.force_impulse_Ns;
  }
}

// The whole distribution beside the win rates: contacts, reflexes, yields, planned escapes,
// drift with and without contact, and the largest limit ratios (1: at the limit).
std::string limits_markdown(const std::vector<ModeAggregate>& aggregates) {
  std::string out = "\n## Drift, contacts and limits\n\n";
  out +=
      "| mode | runs | contact | reflex | task yielded | escaped | drift without contact median / "
      "p90 / max "
      "[mm] | drift all p90 / max [mm] | drift, task never yielded, max [mm] | speed / limit max | "
      "accel / limit max | torque rate / limit max | min task σ (J_P) min / median | runs near a "
      "singularity (σ < " +
      fixed("%.2f", kNearSingular) + ") / of them with a reflex |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const ModeAggregate& a : aggregates) {
    const Statistic& f = a.drift_without_contact_m;
    out += "| " + a.mode + " | " + std::to_string(a.runs - a.failed) + " | " +
           std::to_string(a.contact_runs) + " | " + std::to_string(a.reflex_runs) + " | " +
           std::to_string(a.yield_runs) + " | " + std::to_string(a.escape_runs) + " | " +
           fixed("%.3f", 1e3 * f.median) + " / " + fixed("%.3f", 1e3 * f.p90) + " / " +
           fixed("%.3f", 1e3 * f.max) + " | " + fixed("%.3f", 1e3 * a.ee_pos_drift_max_m.p90) +
           " / " + fixed("%.3f", 1e3 * a.ee_pos_drift_max_m.max) + " | " +
           fixed("%.3f", 1e3 * a.drift_without_yield_m.max) + " | " +
           fixed("%.3f", a.speed_ratio.max) + " | " + fixed("%.3f", a.accel_ratio.max) + " | " +
           fixed("%.3f", a.torque_rate_ratio.max) + " | " +
           (a.task_sigma.n > 0
                ? fixed("%.4f", a.task_sigma.min) + " / " + fixed("%.4f", a.task_sigma.median) +
                      " | " + std::to_string(a.near_singular_runs) + " / " +
                      std::to_string(a.near_singular_reflex_runs)
                : std::string("n/a | n/a")) +
           " |\n";
  }
  return out;
}

}  // namespace

std::vector<RunMetrics> metrics_from_table(const SummaryTable& table) {
  std::vector<RunMetrics> runs;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    RunMetrics m;
    m.variant = table.cell(r, "scenario");
    m.mode = table.cell(r, "mode");
    m.ok = table.cell(r, "status") == "ok";
    if (m.ok) {
      m.reached_zone = !table.cell(r, "avoidance_start_time_s").empty();
      m.min_clearance_m = cell_number(table.cell(r, "min_clearance_m")).value_or(0.0);
      m.peak_force_N = cell_number(table.cell(r, "peak_force_N")).value_or(0.0);
      m.force_impulse_Ns = cell_number(table.cell(r, "force_impulse_Ns")).value_or(0.0);
      m.ee_pos_drift_max_m = cell_number(table.cell(r, "ee_pos_drift_max_m")).value_or(0.0);
      m.contact_steps = static_cast<int>(cell_number(table.cell(r, "contact_steps")).value_or(0.0));
      m.reflex = !table.cell(r, "reflex.limit").empty();
      m.yielded = cell_number(table.cell(r, "task_yield_time_s")).value_or(0.0) > 0.0;
      m.escaped = cell_number(table.cell(r, "escapes")).value_or(0.0) > 0.0;
      m.max_joint_speed_ratio = cell_number(table.cell(r, "max_joint_speed_ratio")).value_or(0.0);
      m.max_joint_accel_ratio = cell_number(table.cell(r, "max_joint_accel_ratio")).value_or(0.0);
      m.max_torque_rate_ratio = cell_number(table.cell(r, "max_torque_rate_ratio")).value_or(0.0);
      m.min_task_sigma = cell_number(table.cell(r, "min_task_sigma"));
    }
    runs.push_back(std::move(m));
  }
  return runs;
}

Statistic describe_values(std::vector<double> values) {
  Statistic s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values)
    sum += v;
  s.mean = sum / values.size();
  const size_t half = values.size() / 2;
  s.median = values.size() % 2 == 1 ? values[half] : 0.5 * (values[half - 1] + values[half]);
  s.min = values.front();
  s.max = values.back();
  const size_t rank = static_cast<size_t>(std::ceil(0.9 * static_cast<double>(values.size())));
  s.p90 = values[std::max<size_t>(rank, 1) - 1];
  return s;
}

std::vector<ModeAggregate> aggregate_by_mode(const std::vector<RunMetrics>& runs) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const RunMetrics*>> by_mode;
  for (const RunMetrics& run : runs) {
    if (by_mode.count(run.mode) == 0) order.push_back(run.mode);
    by_mode[run.mode].push_back(&run);
  }
  std::vector<ModeAggregate> aggregates;
  for (const std::string& mode : order) {
    ModeAggregate a;
    a.mode = mode;
    std::vector<double> clearance, force, impulse, drift, free_drift, held_drift, speed, accel,
        rate, sigma;
    for (const RunMetrics* run : by_mode[mode]) {
      ++a.runs;
      if (!run->ok) {
        ++a.failed;
        continue;
      }
      if (run->contact_steps > 0) ++a.contact_runs;
      if (run->reflex) ++a.reflex_runs;
      if (run->yielded) ++a.yield_runs;
      if (run->escaped) ++a.escape_runs;
      if (run->contact_steps == 0) free_drift.push_back(run->ee_pos_drift_max_m);
      if (!run->yielded) held_drift.push_back(run->ee_pos_drift_max_m);
      speed.push_back(run->max_joint_speed_ratio);
      accel.push_back(run->max_joint_accel_ratio);
      rate.push_back(run->max_torque_rate_ratio);
      if (run->min_task_sigma) {
        sigma.push_back(*run->min_task_sigma);
        if (*run->min_task_sigma < kNearSingular) {
          ++a.near_singular_runs;
          if (run->reflex) ++a.near_singular_reflex_runs;
        }
      }
      clearance.push_back(run->min_clearance_m);
      force.push_back(run->peak_force_N);
      impulse.push_back(run->force_impulse_Ns);
      drift.push_back(run->ee_pos_drift_max_m);
    }
    a.min_clearance_m = describe_values(clearance);
    a.peak_force_N = describe_values(force);
    a.force_impulse_Ns = describe_values(impulse);
    a.ee_pos_drift_max_m = describe_values(drift);
    a.drift_without_contact_m = describe_values(free_drift);
    a.drift_without_yield_m = describe_values(held_drift);
    a.speed_ratio = describe_values(speed);
    a.accel_ratio = describe_values(accel);
    a.torque_rate_ratio = describe_values(rate);
    a.task_sigma = describe_values(sigma);
    aggregates.push_back(a);
  }
  return aggregates;
}

PairedComparison compare_paired(const std::vector<RunMetrics>& runs, const std::string& mode,
                                const std::string& baseline) {
  PairedComparison c;
  c.mode = mode;
  c.baseline = baseline;
  std::map<std::string, const RunMetrics*> base;
  for (const RunMetrics& run : runs) {
    if (run.mode == baseline && run.ok) base[run.variant] = &run;
  }
  std::vector<std::pair<double, double>> clearance, force, impulse;
  for (const RunMetrics& run : runs) {
    if (run.mode != mode || !run.ok) continue;
    const auto it = base.find(run.variant);
    if (it == base.end()) continue;
    ++c.pairs;
    const RunMetrics& b = *it->second;
    if (!run.reached_zone && !b.reached_zone) continue;
    ++c.active_pairs;
    clearance.emplace_back(run.min_clearance_m, b.min_clearance_m);
    force.emplace_back(run.peak_force_N, b.peak_force_N);
    impulse.emplace_back(run.force_impulse_Ns, b.force_impulse_Ns);
  }
  c.min_clearance_m = compare(clearance, true);
  c.peak_force_N = compare(force, false);
  c.force_impulse_Ns = compare(impulse, false);
  return c;
}

std::string aggregate_csv(const std::vector<ModeAggregate>& aggregates) {
  std::string out = "mode,runs,failed,contact_runs";
  for (const MetricName& m : kMetrics) {
    for (const char* s : {"n", "mean", "median", "min", "max"})
      out += std::string(",") + m.key + "_" + s;
  }
  out +=
      ",reflex_runs,yield_runs,drift_without_contact_max,drift_without_yield_max,"
      "speed_ratio_max,accel_ratio_max,torque_rate_ratio_max,task_sigma_min,task_sigma_median,"
      "near_singular_runs,near_singular_reflex_runs,escape_runs\n";
  for (const ModeAggregate& a : aggregates) {
    out += a.mode + "," + std::to_string(a.runs) + "," + std::to_string(a.failed) + "," +
           std::to_string(a.contact_runs);
    for (int i = 0; i < 4; ++i) {
      const Statistic& s = statistic(a, i);
      out += "," + std::to_string(s.n) + "," + number(s.mean) + "," + number(s.median) + "," +
             number(s.min) + "," + number(s.max);
    }
    out += "," + std::to_string(a.reflex_runs) + "," + std::to_string(a.yield_runs) + "," +
           number(a.drift_without_contact_m.max) + "," + number(a.drift_without_yield_m.max) + "," +
           number(a.speed_ratio.max) + "," + number(a.accel_ratio.max) + "," +
           number(a.torque_rate_ratio.max);
    if (a.task_sigma.n > 0) {
      out += "," + number(a.task_sigma.min) + "," + number(a.task_sigma.median) + "," +
             std::to_string(a.near_singular_runs) + "," +
             std::to_string(a.near_singular_reflex_runs);
    } else {
      out += ",,,,";
    }
    out += "," + std::to_string(a.escape_runs) + "\n";
  }
  return out;
}

std::string paired_csv(const PairedComparison& c) {
  std::string out =
      "mode,baseline,metric,pairs,active_pairs,wins,ties,losses,win_rate,ratio_count,"
      "median_ratio\n";
  for (int i = 0; i < 3; ++i) {
    const PairedMetric& m = paired_metric(c, i);
    out += c.mode + "," + c.baseline + "," + kMetrics[i].key + "," + std::to_string(c.pairs) + "," +
           std::to_string(c.active_pairs) + "," + std::to_string(m.wins) + "," +
           std::to_string(m.ties) + "," + std::to_string(m.losses) + "," + number(m.win_rate) +
           "," + std::to_string(m.ratio_count) + "," + number(m.median_ratio) + "\n";
  }
  return out;
}

std::string sweep_markdown(const std::string& title, const std::vector<ModeAggregate>& aggregates,
                           const PairedComparison& c) {
  std::string out = "# " + title + "\n\n## Per mode\n\n";
  out += "| mode | runs | failed | contact runs | metric | mean | median | min | max |\n";
  out += "|---|---:|---:|---:|---|---:|---:|---:|---:|\n";
  for (const ModeAggregate& a : aggregates) {
    for (int i = 0; i < 4; ++i) {
      const Statistic& s = statistic(a, i);
      const double k = kMetrics[i].scale;
      out += "| " + a.mode + " | " + std::to_string(a.runs) + " | " + std::to_string(a.failed) +
             " | " + std::to_string(a.contact_runs) + " | " + kMetrics[i].title + " [" +
             kMetrics[i].unit + "] | " + fixed("%.4g", k * s.mean) + " | " +
             fixed("%.4g", k * s.median) + " | " + fixed("%.4g", k * s.min) + " | " +
             fixed("%.4g", k * s.max) + " |\n";
    }
  }
  out += limits_markdown(aggregates);
  out += "\n## " + c.mode + " against " + c.baseline + ", paired by variant\n\n";
  out += std::to_string(c.pairs) + " pairs, " + std::to_string(c.active_pairs) +
         " in which a link came within rho0 (the others are identical runs and are left out).\n\n";
  out += "| metric | better is | wins | ties | losses | win rate | median ratio " + c.mode + "/" +
         c.baseline + " (pairs) |\n";
  out += "|---|---|---:|---:|---:|---:|---:|\n";
  for (int i = 0; i < 3; ++i) {
    const PairedMetric& m = paired_metric(c, i);
    out += std::string("| ") + kMetrics[i].title + " | " + (i == 0 ? "larger" : "smaller") + " | " +
           std::to_string(m.wins) + " | " + std::to_string(m.ties) + " | " +
           std::to_string(m.losses) + " | " + fixed("%.1f %%", 100 * m.win_rate) + " | " +
           fixed("%.3f", m.median_ratio) + " (" + std::to_string(m.ratio_count) + ") |\n";
  }
  return out;
}

}  // namespace nsq::app
