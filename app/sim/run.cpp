#include "app/sim/run.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <future>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "app/report/json_util.hpp"
#include "app/sim/closed_loop.hpp"
#include "app/sim/csv_number.hpp"
#include "app/sim/interrupt.hpp"
#include "app/sim/posture_recovery.hpp"
#include "app/sim/replay_log.hpp"
#include "collision/scene.hpp"
#include "core/avoidance_controller.hpp"
#include "core/kinematics.hpp"
#include "core/response_metrics.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

void put(std::string& row, double value) {
  append_csv_number(row, value);
}

// The plant's limit checks and the priority's yield (issue 14), in summary.json's order.
void put_limits(nlohmann::ordered_json& doc, const RunSummary& s) {
  const auto optional = [](const std::optional<double>& value) {
    return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
  };
  doc["max_joint_speed_ratio"] = optional(s.max_joint_speed_ratio);
  doc["max_joint_accel_ratio"] = optional(s.max_joint_accel_ratio);
  doc["max_torque_rate_ratio"] = optional(s.max_torque_rate_ratio);
  doc["limit_violation_steps"] = s.limit_violation_steps;
  doc["reflex"] = s.reflex ? nlohmann::ordered_json{{"limit", s.reflex->limit},
                                                    {"joint", s.reflex->joint},
                                                    {"time_s", s.reflex->time_s},
                                                    {"value", s.reflex->value},
                                                    {"bound", s.reflex->bound}}
                           : nlohmann::ordered_json(nullptr);
  doc["task_yield_time_s"] = s.task_yield_time_s;
  doc["limit_scaled_steps"] = s.limit_scaled_steps;
  doc["override_steps"] = s.override_steps;
  doc["escapes"] = s.escapes;
  doc["escape_time_s"] = s.escape_time_s;
  doc["escape_plans"] = s.escape_plans;
}

// The posture task's parameters (issue 20), always the same keys (null when off) so that
// summary.csv's columns line up across runs with and without one.
void put_posture(nlohmann::ordered_json& parameters, const core::PostureTaskOptions& posture) {
  const bool on = posture.enabled();
  const nlohmann::ordered_json off(nullptr);
  parameters["posture"] = {
      {"form", on ? core::posture_form_name(posture.form) : "off"},
      {"target", on ? nlohmann::ordered_json(vector_json(posture.target)) : off},
      {"kp", on ? nlohmann::ordered_json(posture.kp) : off},
      {"kv", on ? nlohmann::ordered_json(posture.kv) : off}};
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::string& content) {
  const fs::path temporary =
      path.parent_path() / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()));
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(temporary.string() + ": cannot be written");
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(temporary.string() + ": write failed");
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    fs::remove(temporary);
    throw std::runtime_error(path.string() + ": cannot be written: " + error.message());
  }
}

nlohmann::ordered_json summary_json(const RunSummary& s, const Scenario& scenario) {
  const auto optional = [](const std::optional<double>& value) {
    return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json doc;
  doc["scenario"] = s.scenario;
  doc["mode"] = core::mode_name(s.mode);
  doc["min_clearance_m"] = s.min_clearance_m;
  doc["time_in_zone_s"] = s.time_in_zone_s;
  doc["recovery_time_s"] = optional(s.recovery_time_s);
  doc["posture_error_final_rad"] = s.posture_error_final_rad;
  doc["peak_force_N"] = s.peak_force_N;
  doc["force_impulse_Ns"] = s.force_impulse_Ns;
  doc["peak_null_torque_Nm"] = s.peak_null_torque_Nm;
  doc["ee_pos_drift_max_m"] = s.ee_pos_drift_max_m;
  doc["ee_rot_drift_max_rad"] = s.ee_rot_drift_max_rad;
  doc["contact_steps"] = s.contact_steps;
  doc["saturated_steps"] = s.saturated_steps;
  put_limits(doc, s);
  doc["min_quality"] = optional(s.min_quality);
  doc["min_task_sigma"] = s.min_task_sigma;
  doc["duration_s"] = s.duration_s;
  doc["steps"] = s.steps;
  doc["avoidance_start_time_s"] = optional(s.avoidance_start_time_s);
  doc["avoidance_start_angle_deg"] = optional(s.avoidance_start_angle_deg);
  doc["first_contact_link"] = s.first_contact_link.empty()
                                  ? nlohmann::ordered_json(nullptr)
                                  : nlohmann::ordered_json(s.first_contact_link);
  doc["rise_time_s"] = optional(s.rise_time_s);
  doc["settling_time_s"] = optional(s.settling_time_s);
  doc["rms_error_m"] = optional(s.rms_error_m);
  doc["task_final_error_m"] = optional(s.task_final_error_m);
  doc["task_quality_initial"] = optional(s.task_quality_initial);
  doc["task_quality_min"] = optional(s.task_quality_min);
  doc["task_manipulability_initial"] = optional(s.task_manipulability_initial);
  doc["task_manipulability_min"] = optional(s.task_manipulability_min);
  doc["task_start_angle_deg"] = optional(s.task_start_angle_deg);
  doc["scenario_file"] = scenario.file;
  doc["scenario_hash"] = scenario.content_hash;
  doc["nsq_version"] = NSQ_VERSION;
  const core::ControllerOptions& c = scenario.controller;
  doc["parameters"] = {
      {"dt", scenario.simulation.dt},
      {"duration", scenario.simulation.duration},
      {"projector", core::projector_name(c.projector)},
      {"kp_position", c.kp_position},
      {"kd_position", c.kd_position},
      {"kp_orientation", c.kp_orientation},
      {"kd_orientation", c.kd_orientation},
      {"null_damping", c.null_damping},
      {"gain", c.field.gain},
      {"rho0", c.field.rho0},
      {"rho_min", c.field.rho_min},
      {"sign_band", c.projection.sign_band},
      {"q0", vector_json(scenario.robot.q0)},
  };
  if (c.projector == core::ProjectorKind::kStiffness)
    doc["parameters"]["projector_stiffness"] = matrix_json(c.projector_options.stiffness);
  put_posture(doc["parameters"], c.posture);
  const core::TrackingTaskOptions& task = c.tracking;
  if (task.enabled()) {
    doc["parameters"]["secondary_task"] = {
        {"link", scenario.model.links[task.link].name},
        {"point", {task.point.x(), task.point.y(), task.point.z()}},
        {"axis", {task.axis.x(), task.axis.y(), task.axis.z()}},
        {"kind", core::profile_name(task.profile)},
        {"amplitude", task.amplitude},
        {"period", task.period},
        {"start_time", task.start_time},
        {"kp", task.kp},
        {"kv", task.kv},
    };
  }
  // Wall-clock measurements last: everything above is reproducible to the byte.
  doc["wall_time_s"] = s.wall_time_s;
  doc["realtime_factor"] = s.realtime_factor;
  return doc;
}

namespace {

// The time series of a run (timeseries.csv): a header, then one row per logged sample. Rows
// only append to reserved strings: logging allocates nothing in the loop
// (tick_allocation_test).
class TimeSeries {
 public:
  // `samples` rows are reserved (0: nothing is reserved, for a run that writes no files).
  TimeSeries(const core::Model& model, const collision::Scene& scene, bool tracking, long samples)
      : tracking_(tracking) {
    csv_ = header(model, scene, tracking);
    // The longest possible row: 17 characters a number (",%.9g") and "\n".
    const size_t row_bound = 17 * (std::count(csv_.begin(), csv_.end(), ',') + 1) + 1;
    if (samples > 0) {
      row_.reserve(row_bound);
      csv_.reserve(csv_.size() + static_cast<size_t>(samples) * row_bound);
    }
  }

  // One row at time t; `nearest` is the active link nearest to an obstacle, if any.
  void append(double t, const ClosedLoop& loop, const core::LinkAvoidance* nearest);

  const std::string& csv() const { return csv_; }

 private:
  static std::string header(const core::Model& model, const collision::Scene& scene, bool tracking);
  void append_tracking(const core::TrackingState& track);

  bool tracking_;
  std::string csv_;
  std::string row_;
  Eigen::MatrixXd j_s_;  // the logged control point's J_S
};

std::string TimeSeries::header(const core::Model& model, const collision::Scene& scene,
                               bool tracking) {
  const int n = model.nq();
  std::string header = "t";
  for (int i = 0; i < n; ++i)
    header += ",q" + std::to_string(i + 1);
  for (int i = 0; i < n; ++i)
    header += ",dq" + std::to_string(i + 1);
  header += ",ee_err_x,ee_err_y,ee_err_z,ee_pos_err,ee_rot_err,clearance";
  for (int slot = 0; slot < scene.link_count(); ++slot) {
    header += ",clearance_" + model.links[scene.link(slot)].name;
  }
  header +=
      ",active_pairs,control_link,distance,raw_fx,raw_fy,raw_fz,applied_fx,applied_fy,"
      "applied_fz,quality,manipulability,dir_x,dir_y,dir_z,angle_deg";
  for (int i = 0; i < n; ++i)
    header += ",tau" + std::to_string(i + 1);
  for (int i = 0; i < n; ++i)
    header += ",tau_avoid" + std::to_string(i + 1);
  header += ",contacts,saturated,limit_scale,rate_scale,activation,brake,override";
  if (tracking) {
    header +=
        ",target_pos,task_pos,task_err,task_x,task_y,task_z,task_raw_fx,task_raw_fy,"
        "task_raw_fz,task_fx,task_fy,task_fz,task_quality,task_manipulability,task_dir_x,"
        "task_dir_y,task_dir_z,task_angle_deg,basis_dot1,basis_dot2,basis_dot3,basis_cos";
  }
  return header + "\n";
}

void TimeSeries::append(double t, const ClosedLoop& loop, const core::LinkAvoidance* nearest) {
  const core::ControllerData& control = loop.control();
  const collision::Scene& scene = loop.scene();
  const Eigen::VectorXd& q = loop.q();
  const int n = static_cast<int>(q.size());
  row_.clear();
  char time[32];
  row_.append(time, std::to_chars(time, time + sizeof time, t, std::chars_format::fixed, 6).ptr);
  for (int i = 0; i < n; ++i)
    put(row_, q[i]);
  for (int i = 0; i < n; ++i)
    put(row_, loop.v()[i]);
  for (int i = 0; i < 3; ++i)
    put(row_, control.position_error[i]);
  put(row_, control.position_error.norm());
  put(row_, control.rotation_error);
  put(row_, loop.clearance());
  for (int slot = 0; slot < scene.link_count(); ++slot) {
    put(row_, loop.scene_data().nearest[slot].distance);
  }
  put(row_, static_cast<double>(control.active.size()));
  put(row_, nearest ? nearest->link : -1);
  const core::LinkAvoidance none;
  const core::LinkAvoidance& a = nearest ? *nearest : none;
  put(row_, nearest ? a.distance : NAN);
  for (int i = 0; i < 3; ++i)
    put(row_, a.raw_force[i]);
  for (int i = 0; i < 3; ++i)
    put(row_, a.applied_force[i]);
  put(row_, nearest ? a.quality : NAN);
  if (nearest) {  // w at the control point, on the controller's model (the tick skips it)
    j_s_.resize(3, n);
    core::world_point_jacobian(loop.controller_model(), control.dynamics, a.link, a.point, j_s_);
    put(row_, core::manipulability(j_s_));
  } else {
    put(row_, NAN);
  }
  for (int i = 0; i < 3; ++i)
    put(row_, a.direction[i]);
  put(row_, nearest ? a.angle * 180.0 / M_PI : NAN);
  for (int i = 0; i < n; ++i)
    put(row_, control.tau[i]);
  for (int i = 0; i < n; ++i)
    put(row_, control.tau_avoidance[i]);
  put(row_, static_cast<int>(loop.contacts().size()));
  put(row_, control.saturated ? 1 : 0);
  put(row_, control.limit_scale);
  put(row_, control.rate_scale);
  put(row_, control.activation);
  put(row_, control.tau_brake.cwiseAbs().maxCoeff());
  put(row_, control.tau_override.cwiseAbs().maxCoeff());
  if (tracking_) append_tracking(control.tracking);
  row_ += "\n";
  csv_ += row_;
}

void TimeSeries::append_tracking(const core::TrackingState& track) {
  put(row_, track.target_offset);
  put(row_, track.offset);
  put(row_, track.error);
  for (int i = 0; i < 3; ++i)
    put(row_, track.position[i]);
  for (int i = 0; i < 3; ++i)
    put(row_, track.raw_force[i]);
  for (int i = 0; i < 3; ++i)
    put(row_, track.applied_force[i]);
  put(row_, track.quality);
  put(row_, track.manipulability);
  for (int i = 0; i < 3; ++i)
    put(row_, track.direction[i]);
  put(row_, track.angle * 180.0 / M_PI);
  for (int i = 0; i < 3; ++i)
    put(row_, track.basis_dots[i]);
  put(row_, track.principal_cosine);
}

// The run's metrics (RunSummary), recorded tick by tick and completed once the run has ended.
class RunRecorder {
 public:
  RunRecorder(const Scenario& scenario, AvoidanceMode mode, long steps,
              const Eigen::VectorXd& tau_start)
      : model_(scenario.model),
        task_(scenario.controller.tracking),
        rho0_(scenario.controller.field.rho0),
        dt_(scenario.simulation.dt),
        limits_(scenario.model, scenario.plant_limits, scenario.simulation.dt, tau_start),
        posture_on_(scenario.controller.posture.enabled()),
        posture_(posture_on_ ? scenario.controller.posture.target : scenario.robot.q0,
                 M_PI / 180.0) {
    summary_.scenario = scenario.name;
    summary_.mode = mode;
    summary_.steps = steps;
    summary_.duration_s = steps * dt_;
    summary_.min_clearance_m = std::numeric_limits<double>::infinity();
    // The tracking task's signals at every tick, for its response metrics.
    if (task_.enabled()) {
      task_time_.reserve(steps);
      task_offset_.reserve(steps);
      task_error_.reserve(steps);
    }
  }

  // Records tick k (at time t) of `loop`; returns the active link nearest to an obstacle, if
  // any.
  const core::LinkAvoidance* record(long k, double t, const ClosedLoop& loop);

  // The summary, given the run loop's wall-clock time (s).
  RunSummary finish(double wall_time_s);

 private:
  const core::LinkAvoidance* record_avoidance(double t, const core::ControllerData& control);
  void record_tracking(long k, double t, const core::TrackingState& track);

  const core::Model& model_;
  const core::TrackingTaskOptions& task_;
  const double rho0_;
  const double dt_;
  RunSummary summary_;
  bool in_zone_ = false, ever_in_zone_ = false;
  bool escaping_ = false;  // the last tick followed a planned escape
  long zone_steps_ = 0;
  double zone_entered_ = 0.0, last_exit_ = 0.0;
  std::vector<double> task_time_, task_offset_, task_error_;
  LimitMonitor limits_;  // what a real arm would have stopped on
  bool posture_on_;
  PostureRecovery posture_;  // the return to q_d (1°)
};

// σ_min of the 6×n task Jacobian: the square root of J_P J_Pᵀ's smallest eigenvalue (6×6, no
// allocation).
double task_sigma_min(const Eigen::MatrixXd& j) {
  Eigen::Matrix<double, 6, 6> gram;
  gram.noalias() = j * j.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(gram,
                                                                         Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eigen.eigenvalues()[0]));
}

const core::LinkAvoidance* RunRecorder::record(long k, double t, const ClosedLoop& loop) {
  const core::ControllerData& control = loop.control();
  const double clearance = loop.clearance();
  if (!loop.contacts().empty()) {
    ++summary_.contact_steps;
    if (summary_.first_contact_link.empty()) {
      summary_.first_contact_link = model_.links[loop.contacts().front().link].name;
    }
  }
  if (control.saturated) ++summary_.saturated_steps;
  limits_.observe(t, loop.q(), loop.v(), control.tau);
  posture_.observe(t, loop.q());
  if (control.activation > 0.0) summary_.task_yield_time_s += dt_;
  if (control.limit_scale < 1.0) ++summary_.limit_scaled_steps;
  if (!control.tau_override.isZero(0.0)) ++summary_.override_steps;
  if (loop.escaping()) {
    if (!escaping_) ++summary_.escapes;
    summary_.escape_time_s += dt_;
  }
  escaping_ = loop.escaping();
  if (loop.escape() != nullptr) summary_.escape_plans = loop.escape()->plans();
  summary_.min_clearance_m = std::min(summary_.min_clearance_m, clearance);
  const bool near = clearance < rho0_;
  if (near) ++zone_steps_;
  if (near && !in_zone_) {
    if (!ever_in_zone_) zone_entered_ = t;
    ever_in_zone_ = true;
  }
  if (!near && in_zone_) last_exit_ = t;
  in_zone_ = near;
  summary_.ee_pos_drift_max_m =
      std::max(summary_.ee_pos_drift_max_m, control.position_error.norm());
  summary_.ee_rot_drift_max_rad = std::max(summary_.ee_rot_drift_max_rad, control.rotation_error);
  summary_.min_task_sigma = std::min(summary_.min_task_sigma, task_sigma_min(control.j_p));
  const core::LinkAvoidance* nearest = record_avoidance(t, control);
  if (task_.enabled()) record_tracking(k, t, control.tracking);
  return nearest;
}

const core::LinkAvoidance* RunRecorder::record_avoidance(double t,
                                                         const core::ControllerData& control) {
  double force_sum = 0.0;
  const core::LinkAvoidance* nearest = nullptr;
  for (const core::LinkAvoidance& a : control.active) {
    const double force = a.applied_force.norm();
    force_sum += force;
    summary_.peak_force_N = std::max(summary_.peak_force_N, force);
    summary_.min_quality = std::min(summary_.min_quality.value_or(INFINITY), a.quality);
    if (nearest == nullptr || a.distance < nearest->distance) nearest = &a;
  }
  summary_.force_impulse_Ns += force_sum * dt_;
  summary_.peak_null_torque_Nm =
      std::max(summary_.peak_null_torque_Nm, control.tau_avoidance.cwiseAbs().maxCoeff());
  if (nearest != nullptr && !summary_.avoidance_start_time_s) {
    summary_.avoidance_start_time_s = t;
    summary_.avoidance_start_angle_deg = nearest->angle * 180.0 / M_PI;
  }
  return nearest;
}

void RunRecorder::record_tracking(long k, double t, const core::TrackingState& track) {
  task_time_.push_back(t);
  task_offset_.push_back(track.offset);
  task_error_.push_back(track.error);
  if (k == 0) {
    summary_.task_quality_initial = track.quality;
    summary_.task_manipulability_initial = track.manipulability;
    summary_.task_start_angle_deg = track.angle * 180.0 / M_PI;
  }
  summary_.task_quality_min = std::min(summary_.task_quality_min.value_or(INFINITY), track.quality);
  summary_.task_manipulability_min =
      std::min(summary_.task_manipulability_min.value_or(INFINITY), track.manipulability);
}

RunSummary RunRecorder::finish(double wall_time_s) {
  summary_.wall_time_s = wall_time_s;
  summary_.realtime_factor = summary_.duration_s / summary_.wall_time_s;
  summary_.time_in_zone_s = zone_steps_ * dt_;
  summary_.max_joint_speed_ratio = limits_.max_speed_ratio();
  summary_.max_joint_accel_ratio = limits_.max_accel_ratio();
  summary_.max_torque_rate_ratio = limits_.max_torque_rate_ratio();
  summary_.limit_violation_steps = limits_.violation_steps();
  summary_.reflex = limits_.reflex();
  if (task_.enabled() && !task_time_.empty()) {
    summary_.task_final_error_m = task_error_.back();
    if (task_.profile == core::TargetProfile::kStep) {
      summary_.rise_time_s =
          core::rise_time(task_time_, task_offset_, task_.start_time, task_.amplitude);
      summary_.settling_time_s =
          core::settling_time(task_time_, task_offset_, task_.start_time, task_.amplitude);
    } else {
      summary_.rms_error_m = core::rms_error(task_time_, task_error_,
                                             task_.start_time + task_.period, summary_.duration_s);
    }
  }
  summary_.posture_error_final_rad = posture_.final_error();
  if (posture_on_) {
    if (!in_zone_)
      summary_.recovery_time_s = posture_.recovery_time(ever_in_zone_ ? last_exit_ : 0);
  } else if (!ever_in_zone_) {
    summary_.recovery_time_s = 0.0;
  } else if (!in_zone_) {
    summary_.recovery_time_s = last_exit_ - zone_entered_;
  }
  return summary_;
}

}  // namespace

RunSummary run_scenario(const Scenario& scenario, AvoidanceMode mode, const RunOptions& options) {
  // Set-up: the plant, the sensor and the controller; the metrics and the time series.
  const double dt = scenario.simulation.dt;
  const long steps = std::lround(scenario.simulation.duration / dt);
  const long log_every = std::max(1L, std::lround(1.0 / (scenario.simulation.log_rate * dt)));
  const bool write = !options.out_dir.empty();
  const bool log = write || options.timeseries != nullptr;  // the time series is kept
  ClosedLoop loop(scenario, mode);
  RunRecorder metrics(scenario, mode, steps, loop.control().tau_previous);
  const long samples = log ? (steps + log_every - 1) / log_every : 0;
  TimeSeries series(scenario.model, loop.scene(), scenario.controller.tracking.enabled(), samples);
  std::optional<ReplayLog> replay;  // poses.csv and geometry.json, for nsq view
  if (write) replay.emplace(scenario, loop, samples);

  const auto started = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    // A signal stops the run between ticks; nothing has been written yet.
    if (k % 256 == 0) {
      throw_if_interrupted();
      if (options.between_ticks) options.between_ticks();
    }
    const double t = k * dt;
    // One tick; the query on logged samples also finds every link's nearest obstacle (its
    // clearance column), the cut-off one the field's input.
    const bool sample = k % log_every == 0;
    loop.tick(sample);
    const core::LinkAvoidance* nearest = metrics.record(k, t, loop);
    if (log && sample) series.append(t, loop, nearest);
    if (write && sample) replay->record(t);
  }
  const RunSummary summary = metrics.finish(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());

  if (write) {
    throw_if_interrupted();  // an interrupted run writes nothing
    fs::create_directories(options.out_dir);
    // Two threads: Bullet's teardown and the time series on one, the summary and the replay
    // files on this one (together a tenth of a short run's process, about evenly split).
    std::future<void> plant_and_series = std::async(std::launch::async, [&] {
      loop.release_world();
      write_file_atomically(options.out_dir / "timeseries.csv", series.csv());
    });
    write_file_atomically(options.out_dir / "summary.json",
                          summary_json(summary, scenario).dump(2) + "\n");
    replay->write(options.out_dir);
    plant_and_series.get();
  }
  if (options.timeseries != nullptr) *options.timeseries = series.csv();
  return summary;
}

}  // namespace nsq::app

namespace nsq::app {

std::vector<RunSummary> compare_modes(const Scenario& scenario,
                                      const std::vector<AvoidanceMode>& modes,
                                      const std::filesystem::path& out_dir) {
  std::vector<RunSummary> summaries;
  nlohmann::ordered_json comparison;
  comparison["scenario"] = scenario.name;
  comparison["modes"] = nlohmann::ordered_json::object();
  for (AvoidanceMode mode : modes) {
    RunOptions options;
    if (!out_dir.empty()) options.out_dir = out_dir / core::mode_name(mode);
    summaries.push_back(run_scenario(scenario, mode, options));
    comparison["modes"][core::mode_name(mode)] = summary_json(summaries.back(), scenario);
  }
  if (!out_dir.empty()) {
    write_file_atomically(out_dir / "comparison.json", comparison.dump(2) + "\n");
  }
  return summaries;
}

}  // namespace nsq::app
