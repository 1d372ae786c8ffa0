#include "app/report/comparison_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <sstream>

namespace nsq::app {
namespace {

struct Row {
  const char* label;
  std::function<std::string(const RunSummary&)> value;
  bool tracking = false;  ///< a metric of the secondary tracking task
};

std::string number(double x, const char* format) {
  char text[48];
  std::snprintf(text, sizeof text, format, x);
  return std::string(text);
}

// "-" for a metric that does not apply; `scale` converts units (1e3: m → mm).
std::string optional(const std::optional<double>& x, const char* format, double scale = 1.0) {
  return x ? number(scale * *x, format) : std::string("-");
}

// The table's rows, in order: a table (one row per metric, its label, its cell).
const std::vector<Row>& comparison_rows() {
  static const std::vector<Row> rows = {
      {"min clearance [mm]",
       [](const RunSummary& s) { return number(1e3 * s.min_clearance_m, "%.2f"); }},
      {"time in zone [s]", [](const RunSummary& s) { return number(s.time_in_zone_s, "%.3f"); }},
      {"recovery time [s]",
       [](const RunSummary& s) { return optional(s.recovery_time_s, "%.3f"); }},
      {"posture error at end [deg]",
       [](const RunSummary& s) {
         return number(s.posture_error_final_rad * 180.0 / M_PI, "%.3f");
       }},
      {"peak force [N]", [](const RunSummary& s) { return number(s.peak_force_N, "%.3f"); }},
      {"force impulse [N s]",
       [](const RunSummary& s) { return number(s.force_impulse_Ns, "%.4f"); }},
      {"peak null torque [N m]",
       [](const RunSummary& s) { return number(s.peak_null_torque_Nm, "%.3f"); }},
      {"ee drift max [mm]",
       [](const RunSummary& s) { return number(1e3 * s.ee_pos_drift_max_m, "%.4f"); }},
      {"ee rotation drift [mrad]",
       [](const RunSummary& s) { return number(1e3 * s.ee_rot_drift_max_rad, "%.4f"); }},
      {"contact steps", [](const RunSummary& s) { return std::to_string(s.contact_steps); }},
      {"saturated steps", [](const RunSummary& s) { return std::to_string(s.saturated_steps); }},
      {"min quality Q", [](const RunSummary& s) { return optional(s.min_quality, "%.5f"); }},
      {"max speed / limit",
       [](const RunSummary& s) { return optional(s.max_joint_speed_ratio, "%.3f"); }},
      {"max accel / limit",
       [](const RunSummary& s) { return optional(s.max_joint_accel_ratio, "%.3f"); }},
      {"max torque rate / limit",
       [](const RunSummary& s) { return optional(s.max_torque_rate_ratio, "%.3f"); }},
      {"reflex", [](const RunSummary& s) { return s.reflex ? s.reflex->limit : std::string("-"); }},
      {"task yield time [s]",
       [](const RunSummary& s) { return number(s.task_yield_time_s, "%.3f"); }},
      {"rise time [s]", [](const RunSummary& s) { return optional(s.rise_time_s, "%.4f"); }, true},
      {"settling time [s]", [](const RunSummary& s) { return optional(s.settling_time_s, "%.4f"); },
       true},
      {"rms error [mm]", [](const RunSummary& s) { return optional(s.rms_error_m, "%.3f", 1e3); },
       true},
      {"task final error [mm]",
       [](const RunSummary& s) { return optional(s.task_final_error_m, "%.3f", 1e3); }, true},
      {"task Q initial",
       [](const RunSummary& s) { return optional(s.task_quality_initial, "%.5f"); }, true},
      {"task Q min", [](const RunSummary& s) { return optional(s.task_quality_min, "%.5f"); },
       true},
      {"task w initial [1e-3]",
       [](const RunSummary& s) { return optional(s.task_manipulability_initial, "%.4f", 1e3); },
       true},
      {"task w min [1e-3]",
       [](const RunSummary& s) { return optional(s.task_manipulability_min, "%.4f", 1e3); }, true},
      {"task angle axis/V [deg]",
       [](const RunSummary& s) { return optional(s.task_start_angle_deg, "%.1f"); }, true},
      {"angle F/V at start [deg]",
       [](const RunSummary& s) { return optional(s.avoidance_start_angle_deg, "%.1f"); }},
      {"wall time [s]", [](const RunSummary& s) { return number(s.wall_time_s, "%.3f"); }},
      {"realtime factor", [](const RunSummary& s) { return number(s.realtime_factor, "%.1f"); }},
  };
  return rows;
}

}  // namespace

std::string comparison_table(const std::vector<RunSummary>& summaries) {
  std::ostringstream out;
  char cell[64];
  std::snprintf(cell, sizeof cell, "%-26s", summaries.empty() ? "" : summaries[0].scenario.c_str());
  out << cell;
  for (const RunSummary& s : summaries) {
    std::snprintf(cell, sizeof cell, "%14s", core::mode_name(s.mode));
    out << cell;
  }
  out << "\n";
  for (const Row& row : comparison_rows()) {
    // Rows that apply to no run (the tracking metrics of an avoidance scenario) are left out.
    const bool applies = std::any_of(summaries.begin(), summaries.end(),
                                     [&](const RunSummary& s) { return row.value(s) != "-"; });
    if (!applies && row.tracking) continue;
    std::snprintf(cell, sizeof cell, "%-26s", row.label);
    out << cell;
    for (const RunSummary& s : summaries) {
      std::snprintf(cell, sizeof cell, "%14s", row.value(s).c_str());
      out << cell;
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace nsq::app
