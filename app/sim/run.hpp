#pragma once
// Running a scenario headless in one avoidance mode, and comparing modes: the Bullet world,
// the FCL scene and the controller every tick; a time series and a summary per run.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/sim/limit_monitor.hpp"

namespace nsq::app {

/// The metrics of one run (summary.json; README "Metrics" says what each means).
struct RunSummary {
  std::string scenario;
  AvoidanceMode mode = AvoidanceMode::kNone;
  double min_clearance_m = 0.0;
  double time_in_zone_s = 0.0;
  /// Without a posture task: from first entering ρ_0 to last leaving it. With one
  /// (controller.posture): from the last link leaving ρ_0 to every joint within 1° of q_d.
  std::optional<double> recovery_time_s;
  /// max_i |q_i − q_d,i| at the end, rad (q_d: the posture's target, or q0 without one).
  double posture_error_final_rad = 0.0;
  double peak_force_N = 0.0;
  double force_impulse_Ns = 0.0;
  double peak_null_torque_Nm = 0.0;
  double ee_pos_drift_max_m = 0.0;
  double ee_rot_drift_max_rad = 0.0;
  int contact_steps = 0;
  int saturated_steps = 0;
  // The plant's limit checks (limit_monitor.hpp): ratios unset where the robot has no limit.
  std::optional<double> max_joint_speed_ratio;  ///< largest |q̇_i| / q̇_max,i
  std::optional<double> max_joint_accel_ratio;  ///< largest |q̈_i| / q̈_max,i
  std::optional<double> max_torque_rate_ratio;  ///< largest |τ̇_i| / τ̇_max,i (commanded)
  long limit_violation_steps = 0;               ///< ticks breaking a position, speed or rate limit
  std::optional<Reflex> reflex;                 ///< the first limit a real arm would stop on
  double task_yield_time_s = 0.0;               ///< s with the task yielding (safety priority)
  long limit_scaled_steps = 0;                  ///< ticks where the limits scaled avoidance
  long override_steps = 0;  ///< ticks where the joint limits overrode the task (a push, a hit)
  /// Safety priority's planned escape (avoidance.escape): motions followed, s following them,
  /// and motions searched (where the reactive law was predicted to touch).
  int escapes = 0;
  double escape_time_s = 0.0;
  int escape_plans = 0;
  std::optional<double> min_quality;
  /// The smallest singular value of the end-effector task's Jacobian J_P over the ticks (the
  /// controller's model; positions in m per rad, rotations in rad per rad): near 0 the task
  /// passed near a singularity, where its joint accelerations grow as 1/σ.
  double min_task_sigma = INFINITY;
  double duration_s = 0.0;
  long steps = 0;
  /// Angle between F_obs and the controllable directions when avoidance first starts, deg.
  std::optional<double> avoidance_start_angle_deg;
  std::optional<double> avoidance_start_time_s;  ///< s, when a link first came within ρ_0
  std::string first_contact_link;                ///< empty when nothing touched
  // The secondary tracking task (scenarios with `secondary_task`; nullopt where they do not
  // apply).
  std::optional<double> rise_time_s;         ///< step: 10–90 % of the amplitude, s
  std::optional<double> settling_time_s;     ///< step: from its start until inside the 2 % band, s
  std::optional<double> rms_error_m;         ///< sine: RMS error along the axis after one period, m
  std::optional<double> task_final_error_m;  ///< error along the axis at the end, m
  std::optional<double> task_quality_initial;         ///< Q at the point at t = 0
  std::optional<double> task_quality_min;             ///< smallest Q at the point over the run
  std::optional<double> task_manipulability_initial;  ///< w at the point at t = 0
  std::optional<double> task_manipulability_min;      ///< smallest w at the point
  /// Angle between the task axis and the controllable direction(s) at t = 0, deg: near 0 the
  /// two modes coincide.
  std::optional<double> task_start_angle_deg;
  /// Wall-clock time of the run loop (the ticks, their metrics and logging; not loading or
  /// writing files), s. The only values of a run that are not reproducible.
  double wall_time_s = 0.0;
  double realtime_factor = 0.0;  ///< simulated seconds per wall-clock second of the run loop
};

/// The summary as JSON: the documented keys first, then what makes it reproducible (scenario
/// file, content hash, resolved parameters, nsq version), then the wall-clock measurements
/// (wall_time_s, realtime_factor).
nlohmann::ordered_json summary_json(const RunSummary& summary, const Scenario& scenario);

struct RunOptions {
  /// Folder for this mode's timeseries.csv and summary.json; empty: write nothing.
  std::filesystem::path out_dir;
  /// When set, receives the text of timeseries.csv, written to a file or not (the Python
  /// module's time series).
  std::string* timeseries = nullptr;
  /// When set, called between ticks every 256 ticks, where the run polls for SIGINT; it may
  /// throw to stop the run, which then writes nothing (the Python module's Ctrl-C check).
  std::function<void()> between_ticks;
};

/// Runs every mode of `modes` in turn (each its own world and data), writing
/// DIR/MODE/{timeseries.csv,summary.json} and DIR/comparison.json when `out_dir` is set.
std::vector<RunSummary> compare_modes(const Scenario& scenario,
                                      const std::vector<AvoidanceMode>& modes,
                                      const std::filesystem::path& out_dir);

/// Runs the scenario in one mode. Deterministic: the same scenario and mode give the same
/// bytes. Outputs are written atomically (a temporary file renamed into place).
RunSummary run_scenario(const Scenario& scenario, AvoidanceMode mode, const RunOptions& options);

/// Writes `content` to `path` through a temporary file in the same folder and a rename, so
/// that `path` never holds a partial file.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace nsq::app
