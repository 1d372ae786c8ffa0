// Whole runs of the paper's tracking scenarios (scenarios/paper/fig3_*.yaml, fig4_*.yaml): the
// re-directed force (eq. 14) tracks steps and sines faster than the plain one, by the margins
// scenarios/paper/README.md reports; the Fig. 3 steps reach the singularity types they are
// named for; nsq plot draws figures of a comparison.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/sim/run.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

struct Pair {
  RunSummary unprojected, projected;
};

// Both modes of a scenario in scenarios/paper/, run once per test binary.
const Pair& runs(const std::string& name) {
  static std::map<std::string, Pair> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Scenario scenario = load_scenario(test::source_path("scenarios/paper/" + name + ".yaml"));
    const std::vector<RunSummary> s = compare_modes(
        scenario, {AvoidanceMode::kUnprojected, AvoidanceMode::kProjected}, fs::path());
    it = cache.emplace(name, Pair{s[0], s[1]}).first;
  }
  return it->second;
}

// 1 − projected/unprojected: the relative improvement (0.3 = 30 % smaller).
double improvement(const std::optional<double>& unprojected,
                   const std::optional<double>& projected) {
  EXPECT_TRUE(unprojected.has_value());
  EXPECT_TRUE(projected.has_value());
  if (!unprojected || !projected) return -1.0;
  return 1.0 - *projected / *unprojected;
}

void expect_end_effector_held(const Pair& pair) {
  for (const RunSummary* s : {&pair.unprojected, &pair.projected}) {
    EXPECT_LT(s->ee_pos_drift_max_m, 1e-3) << core::mode_name(s->mode);
    EXPECT_EQ(s->saturated_steps, 0) << core::mode_name(s->mode);
  }
}

TEST(Fig4, StepAlongZProjectedRisesAndSettlesFaster) {
  const Pair& r = runs("fig4_step_z");
  expect_end_effector_held(r);
  EXPECT_GT(improvement(r.unprojected.rise_time_s, r.projected.rise_time_s), 0.3);
  EXPECT_GT(improvement(r.unprojected.settling_time_s, r.projected.settling_time_s), 0.3);
  // Steps have no RMS metric.
  EXPECT_FALSE(r.projected.rms_error_m.has_value());
}

TEST(Fig4, StepAlongYProjectedImprovesByAtLeastThirtyPercent) {
  const Pair& r = runs("fig4_step_y");
  expect_end_effector_held(r);
  EXPECT_GE(improvement(r.unprojected.rise_time_s, r.projected.rise_time_s), 0.3);
  EXPECT_GE(improvement(r.unprojected.settling_time_s, r.projected.settling_time_s), 0.3);
}

TEST(Fig4, SineAlongZProjectedTracksWithSmallerRmsError) {
  const Pair& r = runs("fig4_sine_z");
  expect_end_effector_held(r);
  EXPECT_GT(improvement(r.unprojected.rms_error_m, r.projected.rms_error_m), 0.3);
  // Sines have no step metrics.
  EXPECT_FALSE(r.projected.rise_time_s.has_value());
  EXPECT_FALSE(r.projected.settling_time_s.has_value());
}

TEST(Fig4, SineAlongYProjectedImprovesRmsByAtLeastThirtyPercent) {
  const Pair& r = runs("fig4_sine_y");
  expect_end_effector_held(r);
  EXPECT_GE(improvement(r.unprojected.rms_error_m, r.projected.rms_error_m), 0.3);
}

TEST(Fig3, TypeOneStepDropsBothQualityAndManipulability) {
  const RunSummary& s = runs("fig3_type1").projected;
  ASSERT_TRUE(s.task_quality_initial && s.task_quality_min);
  ASSERT_TRUE(s.task_manipulability_initial && s.task_manipulability_min);
  EXPECT_LT(*s.task_quality_min, 0.5 * *s.task_quality_initial);
  EXPECT_LT(*s.task_manipulability_min, 0.5 * *s.task_manipulability_initial);
}

TEST(Fig3, TypeTwoStepDropsQualityWhileManipulabilityStays) {
  const RunSummary& s = runs("fig3_type2").projected;
  ASSERT_TRUE(s.task_quality_initial && s.task_quality_min);
  ASSERT_TRUE(s.task_manipulability_initial && s.task_manipulability_min);
  EXPECT_LT(*s.task_quality_min, 0.25 * *s.task_quality_initial);
  EXPECT_GT(*s.task_manipulability_min, 0.8 * *s.task_manipulability_initial);
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("nsq_paper_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// A short copy of fig4_step_y.yaml (1.5 s), so that the plotting tests run quickly.
fs::path short_scenario(const fs::path& dir) {
  fs::create_directories(dir);
  std::string text = read(test::source_path("scenarios/paper/fig4_step_y.yaml"));
  const std::string from = "duration: 4.0", to = "duration: 1.5";
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), to);
  const std::string urdf = "../../assets/panda/panda.urdf";
  text.replace(text.find(urdf), urdf.size(), test::panda_urdf());
  const fs::path file = dir / "short.yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(Plot, CompareFolderGivesAtLeastThreePngFigures) {
  const fs::path dir = temp_dir("png");
  const fs::path file = short_scenario(dir);
  const test::CommandResult compare =
      test::run_nsq("compare " + file.string() + " --out " + (dir / "out").string());
  ASSERT_EQ(compare.status, 0) << compare.output;
  const test::CommandResult plot = test::run_nsq("plot " + (dir / "out").string());
  ASSERT_EQ(plot.status, 0) << plot.output;
  int figures = 0;
  for (const auto& entry : fs::directory_iterator(dir / "out" / "figures")) {
    if (entry.path().extension() != ".png") continue;
    const std::string bytes = read(entry.path());
    ASSERT_GT(bytes.size(), 1000u) << entry.path();
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << entry.path();
    ++figures;
  }
  EXPECT_GE(figures, 3);
  // Both modes on the same axes: the script plots each mode's series.
  const std::string script = read(dir / "out" / "figures" / "plot.gp");
  EXPECT_NE(script.find("unprojected/timeseries.csv"), std::string::npos);
  EXPECT_NE(script.find("projected/timeseries.csv"), std::string::npos);
  EXPECT_NE(script.find("set xlabel 'time t [s]'"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Plot, RunWithPlotFlagWritesSvgFigures) {
  const fs::path dir = temp_dir("svg");
  const fs::path file = short_scenario(dir);
  const test::CommandResult run = test::run_nsq("run " + file.string() + " --out " +
                                                (dir / "out").string() + " --plot --format svg");
  ASSERT_EQ(run.status, 0) << run.output;
  int figures = 0;
  for (const auto& entry : fs::directory_iterator(dir / "out" / "projected" / "figures")) {
    if (entry.path().extension() != ".svg") continue;
    EXPECT_NE(read(entry.path()).find("<svg"), std::string::npos) << entry.path();
    ++figures;
  }
  EXPECT_GE(figures, 3);
  fs::remove_all(dir);
}

TEST(Plot, FolderWithoutTimeSeriesIsAnError) {
  const fs::path dir = temp_dir("empty");
  fs::create_directories(dir);
  const test::CommandResult plot = test::run_nsq("plot " + dir.string());
  EXPECT_EQ(plot.status, 1);
  EXPECT_NE(plot.output.find("no timeseries.csv"), std::string::npos) << plot.output;
  const test::CommandResult missing = test::run_nsq("plot " + (dir / "nothing").string());
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("no such folder"), std::string::npos) << missing.output;
  fs::remove_all(dir);
}

TEST(Plot, MissingGnuplotIsAClearError) {
  const fs::path dir = temp_dir("nognuplot");
  const fs::path file = short_scenario(dir);
  ASSERT_EQ(test::run_nsq("compare " + file.string() + " --out " + (dir / "out").string()).status,
            0);
  const test::CommandResult plot = test::run_nsq("plot " + (dir / "out").string());
  ASSERT_EQ(plot.status, 0) << plot.output;
  ::setenv("NSQ_GNUPLOT", "/nonexistent/gnuplot", 1);
  const test::CommandResult missing = test::run_nsq("plot " + (dir / "out").string());
  ::unsetenv("NSQ_GNUPLOT");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.output.find("cannot run '/nonexistent/gnuplot'"), std::string::npos)
      << missing.output;
  EXPECT_NE(missing.output.find("gnuplot-nox"), std::string::npos) << missing.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace nsq::app
