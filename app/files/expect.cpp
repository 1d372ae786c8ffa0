#include "app/files/expect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace nsq::app {
namespace {

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string millimetres(double metres) {
  return format("%.3f mm", 1e3 * metres);
}

}  // namespace

std::vector<AvoidanceMode> expectation_modes(const Scenario& scenario) {
  std::vector<AvoidanceMode> modes;
  for (const Expectation& e : scenario.expect) {
    for (AvoidanceMode mode : e.modes) {
      if (std::find(modes.begin(), modes.end(), mode) == modes.end()) modes.push_back(mode);
    }
  }
  return modes;
}

std::vector<ExpectationCheck> check_expectations(const Scenario& scenario,
                                                 const std::vector<RunSummary>& summaries) {
  std::vector<ExpectationCheck> checks;
  for (const Expectation& e : scenario.expect) {
    for (AvoidanceMode mode : e.modes) {
      const auto it = std::find_if(summaries.begin(), summaries.end(),
                                   [&](const RunSummary& s) { return s.mode == mode; });
      if (it == summaries.end()) {
        throw std::invalid_argument(std::string("no run in mode ") + core::mode_name(mode));
      }
      const RunSummary& s = *it;
      const auto add = [&](const char* check, std::string wanted, std::string measured,
                           bool passed) {
        checks.push_back({mode, check, std::move(wanted), std::move(measured), passed, e.line});
      };
      if (e.contact) {
        add("contact", *e.contact ? "contact" : "no contact",
            std::to_string(s.contact_steps) + " contact steps" +
                (s.first_contact_link.empty() ? "" : " (first " + s.first_contact_link + ")"),
            (s.contact_steps > 0) == *e.contact);
      }
      if (e.reaches_zone) {
        const bool reached = s.avoidance_start_time_s.has_value();
        add("reaches_zone", *e.reaches_zone ? "a link within rho0" : "no link within rho0",
            reached ? "within rho0 at " + format("%.3f s", *s.avoidance_start_time_s)
                    : "never within rho0",
            reached == *e.reaches_zone);
      }
      if (e.min_clearance_above) {
        add("min_clearance_above", "> " + millimetres(*e.min_clearance_above),
            millimetres(s.min_clearance_m), s.min_clearance_m > *e.min_clearance_above);
      }
      if (e.ee_drift_below) {
        add("ee_drift_below", "< " + millimetres(*e.ee_drift_below),
            millimetres(s.ee_pos_drift_max_m), s.ee_pos_drift_max_m < *e.ee_drift_below);
      }
      if (e.ee_rot_drift_below) {
        add("ee_rot_drift_below", "< " + format("%.3f mrad", 1e3 * *e.ee_rot_drift_below),
            format("%.3f mrad", 1e3 * s.ee_rot_drift_max_rad),
            s.ee_rot_drift_max_rad < *e.ee_rot_drift_below);
      }
      if (e.peak_force_below) {
        add("peak_force_below", "< " + format("%.3f N", *e.peak_force_below),
            format("%.3f N", s.peak_force_N), s.peak_force_N < *e.peak_force_below);
      }
      if (e.max_saturated_steps) {
        add("max_saturated_steps", "<= " + std::to_string(*e.max_saturated_steps),
            std::to_string(s.saturated_steps), s.saturated_steps <= *e.max_saturated_steps);
      }
      if (e.posture_error_below) {
        add("posture_error_below", "< " + format("%.3f deg", *e.posture_error_below * 180 / M_PI),
            format("%.3f deg", s.posture_error_final_rad * 180 / M_PI),
            s.posture_error_final_rad < *e.posture_error_below);
      }
      if (e.recovery_time_below) {
        add("recovery_time_below", "< " + format("%.3f s", *e.recovery_time_below),
            s.recovery_time_s ? format("%.3f s", *s.recovery_time_s) : "null (not recovered)",
            s.recovery_time_s && *s.recovery_time_s < *e.recovery_time_below);
      }
    }
  }
  return checks;
}

std::string expectation_report(const std::vector<ExpectationCheck>& checks) {
  std::string out;
  char text[256];
  for (const ExpectationCheck& c : checks) {
    std::snprintf(text, sizeof text, "%s  %-11s  %-20s  %s (expected %s)\n",
                  c.passed ? "PASS" : "FAIL", core::mode_name(c.mode), c.check.c_str(),
                  c.measured.c_str(), c.wanted.c_str());
    out += text;
  }
  return out;
}

}  // namespace nsq::app
