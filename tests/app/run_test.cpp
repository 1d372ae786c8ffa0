// Whole runs of the paper's avoidance scenario (fig5_approach_link4.yaml): the end effector
// holds, the obstacle hits the arm without avoidance and not with it, projected beats
// unprojected as the paper claims, reruns give identical bytes, outputs have their keys.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <Eigen/SVD>

#include "app/sim/run.hpp"
#include "core/kinematics.hpp"
#include "csv_support.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

const Scenario& fig5() {
  static const Scenario scenario =
      load_scenario(test::source_path("scenarios/paper/fig5_approach_link4.yaml"));
  return scenario;
}

const RunSummary& run_once(AvoidanceMode mode) {
  static std::map<AvoidanceMode, RunSummary> cache;
  auto it = cache.find(mode);
  if (it == cache.end()) it = cache.emplace(mode, run_scenario(fig5(), mode, {})).first;
  return it->second;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The text without the lines of the wall-clock keys (wall_time_s, realtime_factor).
std::string without_wall_clock(const std::string& text) {
  std::istringstream in(text);
  std::string line, kept;
  while (std::getline(in, line)) {
    if (line.find("\"wall_time_s\"") != std::string::npos ||
        line.find("\"realtime_factor\"") != std::string::npos)
      continue;
    kept += line + "\n";
  }
  return kept;
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("nsq_run_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(Fig5, ProjectedHoldsTheEndEffectorWhileLink4IsPushedAway) {
  const RunSummary& s = run_once(AvoidanceMode::kProjected);
  EXPECT_LT(s.ee_pos_drift_max_m, 1e-3);
  EXPECT_LT(s.ee_rot_drift_max_rad, 1e-2);
  EXPECT_EQ(s.contact_steps, 0);
  EXPECT_GT(s.min_clearance_m, 0.02);
  EXPECT_GT(s.peak_force_N, 0.0);  // the field did act
  EXPECT_EQ(s.saturated_steps, 0);
}

TEST(Fig5, WithoutAvoidanceTheObstacleHitsTheArm) {
  const RunSummary& s = run_once(AvoidanceMode::kNone);
  EXPECT_GT(s.contact_steps, 0);
  EXPECT_FALSE(s.first_contact_link.empty());
  EXPECT_EQ(s.peak_force_N, 0.0);
}

TEST(Fig5, ProjectedNeedsLessForceAndKeepsMoreClearanceThanUnprojected) {
  const RunSummary& projected = run_once(AvoidanceMode::kProjected);
  const RunSummary& unprojected = run_once(AvoidanceMode::kUnprojected);
  EXPECT_EQ(unprojected.contact_steps, 0);
  EXPECT_LE(projected.peak_force_N, unprojected.peak_force_N);
  EXPECT_GE(projected.min_clearance_m, unprojected.min_clearance_m);
  EXPECT_LE(projected.force_impulse_Ns, unprojected.force_impulse_Ns);
  // The two differ because the field and the controllable direction differ (DESIGN.md §8).
  ASSERT_TRUE(projected.avoidance_start_angle_deg.has_value());
  EXPECT_GT(*projected.avoidance_start_angle_deg, 30.0);
}

TEST(Fig5, StiffnessProjectorAvoidsButOnlyTheDynamicOneDecouplesTheTask) {
  // The stiffness-consistent projector (K_q = the libfranka example's joint-impedance gains)
  // avoids as well; with the operational-space law only the dynamically consistent projector
  // makes null-space torques cause no end-effector acceleration, so the stiffness one lets the
  // end effector turn more (measured: 2.2 against 0.08 mrad).
  Scenario scenario = fig5();
  scenario.controller.projector = core::ProjectorKind::kStiffness;
  scenario.controller.projector_options.stiffness =
      (Eigen::VectorXd(7) << 600, 600, 600, 600, 250, 150, 50).finished().asDiagonal();
  const RunSummary s = run_scenario(scenario, AvoidanceMode::kProjected, {});
  EXPECT_EQ(s.contact_steps, 0);
  EXPECT_GT(s.min_clearance_m, 0.06);
  EXPECT_LT(s.ee_pos_drift_max_m, 1e-3);
  EXPECT_LT(s.ee_rot_drift_max_rad, 1e-2);
  EXPECT_GT(s.ee_rot_drift_max_rad, 5 * run_once(AvoidanceMode::kProjected).ee_rot_drift_max_rad);
}

TEST(Fig5, ClassicKhatibDisturbsTheEndEffector) {
  const RunSummary& full = run_once(AvoidanceMode::kFull);
  EXPECT_GT(full.ee_pos_drift_max_m, 5 * run_once(AvoidanceMode::kProjected).ee_pos_drift_max_m);
}

TEST(Fig5, RerunGivesIdenticalTimeSeries) {
  const fs::path a = temp_dir("a"), b = temp_dir("b");
  RunOptions options;
  options.out_dir = a;
  run_scenario(fig5(), AvoidanceMode::kProjected, options);
  options.out_dir = b;
  run_scenario(fig5(), AvoidanceMode::kProjected, options);
  const std::string first = read(a / "timeseries.csv");
  EXPECT_GT(first.size(), 10000u);
  EXPECT_EQ(first, read(b / "timeseries.csv"));
  // The summaries agree byte for byte except for the wall-clock measurements, which stand on
  // their own lines.
  const std::string summary_a = read(a / "summary.json"), summary_b = read(b / "summary.json");
  EXPECT_EQ(without_wall_clock(summary_a), without_wall_clock(summary_b));
  for (const std::string& summary : {summary_a, summary_b}) {
    const std::string kept = without_wall_clock(summary);
    EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'),
              std::count(kept.begin(), kept.end(), '\n') + 2);
    const nlohmann::json json = nlohmann::json::parse(summary);
    EXPECT_GT(json["wall_time_s"].get<double>(), 0.0);
    EXPECT_GT(json["realtime_factor"].get<double>(), 0.0);
  }
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Fig5, OutputsHaveTheDocumentedShape) {
  const fs::path dir = temp_dir("shape");
  compare_modes(fig5(), {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}, dir);
  const nlohmann::json comparison = nlohmann::json::parse(read(dir / "comparison.json"));
  EXPECT_EQ(comparison["scenario"], "fig5_approach_link4");
  ASSERT_TRUE(comparison["modes"].contains("projected"));
  ASSERT_TRUE(comparison["modes"].contains("unprojected"));
  const nlohmann::json summary = nlohmann::json::parse(read(dir / "projected" / "summary.json"));
  EXPECT_EQ(summary, comparison["modes"]["projected"]);
  const std::vector<std::string> keys = {"scenario",
                                         "mode",
                                         "min_clearance_m",
                                         "time_in_zone_s",
                                         "recovery_time_s",
                                         "posture_error_final_rad",
                                         "peak_force_N",
                                         "force_impulse_Ns",
                                         "peak_null_torque_Nm",
                                         "ee_pos_drift_max_m",
                                         "ee_rot_drift_max_rad",
                                         "contact_steps",
                                         "saturated_steps",
                                         "min_quality",
                                         "duration_s",
                                         "steps"};
  for (const std::string& key : keys)
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["mode"], "projected");
  EXPECT_EQ(summary["steps"], 8000);
  // The time series: a header and one row per sample at 100 Hz, every row as wide as it.
  std::ifstream csv(dir / "projected" / "timeseries.csv");
  std::string header, line;
  std::getline(csv, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  for (const std::string column :
       {"t,", ",q1,", ",ee_pos_err,", ",clearance,", ",clearance_panda_link4,", ",raw_fy,",
        ",applied_fy,", ",quality,", ",manipulability,", ",dir_x,", ",tau7,", ",contacts,"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  int rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << "row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, 800);
  fs::remove_all(dir);
}

// σ_min(J_P) by an independent SVD of the end-effector Jacobian at q.
double task_sigma(const Scenario& scenario, const Eigen::VectorXd& q) {
  core::Data d(scenario.model);
  core::forward_kinematics(scenario.model, d, q);
  Eigen::MatrixXd j(6, scenario.model.nq());
  core::link_jacobian(scenario.model, d, scenario.model.link_index(scenario.robot.ee), j);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues().minCoeff();
}

// min_task_sigma is the smallest singular value of J_P over the ticks: at most that of every
// logged sample (Jacobi SVD of J_P at the logged q) and, the arm moving slowly between samples,
// within 1 % of their smallest. Held at Fig. 5's pose it is far from 0; held with joint 2 at 0
// (joints 1 and 3 aligned) and joint 3 at -1.5 rad, a singular pose of the kind near which the
// joint limits break on held-out sweeps (README, "Sweeps nobody tuned"), it is below 0.01.
TEST(Summary, MinTaskSigmaIsTheTaskJacobiansSmallestSingularValue) {
  const fs::path dir = temp_dir("sigma");
  RunOptions options;
  options.out_dir = dir;
  const RunSummary s = run_scenario(fig5(), AvoidanceMode::kProjected, options);
  std::ifstream in(dir / "timeseries.csv");
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::vector<std::string>> q;
  for (int i = 1; i <= 7; ++i)
    q.push_back(test::csv_column(text.str(), "q" + std::to_string(i)));
  double logged = INFINITY;
  for (size_t row = 0; row < q[0].size(); ++row) {
    Eigen::VectorXd qi(7);
    for (int i = 0; i < 7; ++i)
      qi[i] = std::stod(q[i][row]);
    logged = std::min(logged, task_sigma(fig5(), qi));
  }
  EXPECT_LE(s.min_task_sigma, logged + 1e-9);
  EXPECT_GT(s.min_task_sigma, 0.99 * logged);
  EXPECT_GT(s.min_task_sigma, 0.05);
  const nlohmann::json summary = nlohmann::json::parse(read(dir / "summary.json"));
  EXPECT_DOUBLE_EQ(summary["min_task_sigma"].get<double>(), s.min_task_sigma);
  fs::remove_all(dir);

  Scenario shoulder = fig5();
  shoulder.robot.q0 << 0.4, 0.0, -1.5, -1.9, 0.9, 2.1, -0.5;
  shoulder.simulation.duration = 0.2;
  shoulder.obstacles.clear();
  const double at_start = task_sigma(shoulder, shoulder.robot.q0);
  ASSERT_LT(at_start, 0.01);
  const RunSummary near = run_scenario(shoulder, AvoidanceMode::kProjected, {});
  EXPECT_LE(near.min_task_sigma, at_start + 1e-9);
  EXPECT_GT(near.min_task_sigma, 0.9 * at_start);
}

// An obstacle that starts 2 cm deep in link 4: every mode runs to the end, the time series holds
// only finite torques and forces, and the torques stay within the limits.
TEST(Robustness, ObstacleStartingInsideALinkRunsToCompletion) {
  const Scenario scenario =
      load_scenario(test::source_path("tests/data/scenarios/obstacle_inside_link.yaml"));
  for (AvoidanceMode mode : {AvoidanceMode::kNone, AvoidanceMode::kUnprojected,
                             AvoidanceMode::kProjected, AvoidanceMode::kFull}) {
    SCOPED_TRACE(core::mode_name(mode));
    const fs::path dir = temp_dir(std::string("inside_") + core::mode_name(mode));
    RunOptions options;
    options.out_dir = dir;
    const RunSummary summary = run_scenario(scenario, mode, options);
    EXPECT_EQ(summary.steps, 500);
    EXPECT_LT(summary.min_clearance_m, -0.01);  // it did start inside
    EXPECT_TRUE(std::isfinite(summary.peak_force_N));
    EXPECT_TRUE(std::isfinite(summary.ee_pos_drift_max_m));
    EXPECT_TRUE(std::isfinite(summary.peak_null_torque_Nm));
    // Every tau, tau_avoid, raw_ and applied_ cell of the time series is a finite number.
    std::istringstream csv(read(dir / "timeseries.csv"));
    std::string line;
    std::getline(csv, line);
    std::vector<std::string> header;
    for (std::istringstream cells(line); std::getline(cells, line, ',');)
      header.push_back(line);
    const Eigen::VectorXd limits = scenario.controller.torque_limits;
    int rows = 0;
    while (std::getline(csv, line)) {
      std::istringstream cells(line);
      std::string cell;
      for (size_t c = 0; std::getline(cells, cell, ','); ++c) {
        const std::string& name = header.at(c);
        if (name.rfind("tau", 0) != 0 && name.rfind("raw_", 0) != 0 &&
            name.rfind("applied_", 0) != 0)
          continue;
        const double value = std::stod(cell);
        EXPECT_TRUE(std::isfinite(value)) << name << " at row " << rows;
        if (name.rfind("tau", 0) == 0 && name.rfind("tau_avoid", 0) != 0) {
          EXPECT_LE(std::abs(value), limits[std::stoi(name.substr(3)) - 1] + 1e-9) << name;
        }
      }
      ++rows;
    }
    EXPECT_EQ(rows, 50);
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace nsq::app
