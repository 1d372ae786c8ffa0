// The nsq command line: validate, run, compare, escape, help, and their errors.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;
using test::run_nsq;

TEST(Validate, AcceptsAValidScenario) {
  const auto result =
      run_nsq("validate " + test::source_path("scenarios/paper/fig5_approach_link4.yaml"));
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("valid scenario 'fig5_approach_link4'"), std::string::npos)
      << result.output;
}

TEST(Validate, MalformedFileExitsTwoNamingTheFileAndLine) {
  const std::string file = test::source_path("tests/data/scenarios/bad/negative_dt.yaml");
  const auto result = run_nsq("validate " + file);
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find(file + ":4: simulation.dt:"), std::string::npos) << result.output;
}

TEST(Run, MalformedFileWritesNothing) {
  const fs::path out = fs::temp_directory_path() / ("nsq_cli_bad_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto result =
      run_nsq("run " + test::source_path("tests/data/scenarios/bad/unknown_top_key.yaml") +
              " --out " + out.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Compare, WritesBothModesAndPrintsThemSideBySide) {
  const fs::path out =
      fs::temp_directory_path() / ("nsq_cli_compare_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto result =
      run_nsq("compare " + test::source_path("scenarios/paper/fig5_approach_link4.yaml") +
              " --out " + out.string());
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("unprojected"), std::string::npos);
  EXPECT_NE(result.output.find("projected"), std::string::npos);
  EXPECT_NE(result.output.find("peak force [N]"), std::string::npos);
  std::ifstream in(out / "comparison.json");
  const nlohmann::json comparison = nlohmann::json::parse(in);
  EXPECT_EQ(comparison["modes"].size(), 2u);
  EXPECT_TRUE(fs::exists(out / "unprojected" / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(out / "projected" / "summary.json"));
  fs::remove_all(out);
}

TEST(Compare, UnknownModeIsAUsageError) {
  const auto result =
      run_nsq("compare " + test::source_path("scenarios/paper/fig5_approach_link4.yaml") +
              " --modes projected,sideways --out /tmp/nsq_unused");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("sideways"), std::string::npos) << result.output;
}

TEST(Escape, SearchesOnlyTheVariantsThatTouchedAndWritesEscapeCsv) {
  const fs::path dir = fs::temp_directory_path() / ("nsq_cli_escape_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sweep");
  std::ofstream(dir / "sweep" / "summary.csv") << "scenario,mode,contact_steps\n"
                                                  "approach_directions_safety_0000,projected,0\n"
                                                  "approach_directions_safety_0053,projected,461\n";
  const auto result = run_nsq(
      "escape --sweep " + test::source_path("scenarios/sweeps/approach_directions_safety.yaml") +
      " --touching " + (dir / "sweep").string() + " --iterations 2 --jobs 1 --out " +
      (dir / "escape").string());
  ASSERT_EQ(result.status, 0) << result.output;
  std::ifstream in(dir / "escape" / "escape.csv");
  std::string header, row, extra;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_FALSE(std::getline(in, extra)) << "only the touching variant: " << extra;
  EXPECT_EQ(header.rfind("scenario,approaches,start_time_s,still_clearance_m,", 0), 0u) << header;
  EXPECT_EQ(row.rfind("approach_directions_safety_0053,true,", 0), 0u) << row;
  std::ifstream trajectory(dir / "escape" / "trajectories" / "approach_directions_safety_0053.csv");
  std::string columns;
  std::getline(trajectory, columns);
  EXPECT_EQ(columns, "t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7,clearance");
  EXPECT_FALSE(fs::exists(dir / "escape" / "trajectories" / "approach_directions_safety_0000.csv"));
  fs::remove_all(dir);
}

TEST(Escape, TouchingRunsOfAnotherSweepAreAUsageError) {
  const fs::path dir =
      fs::temp_directory_path() / ("nsq_cli_escape_other_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "summary.csv") << "scenario,mode,contact_steps\n"
                                        "poses_and_links_safety_0008,projected,12\n";
  const auto result = run_nsq(
      "escape --sweep " + test::source_path("scenarios/sweeps/approach_directions_safety.yaml") +
      " --touching " + dir.string());
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("--touching: none of the 1 touching runs of"), std::string::npos)
      << result.output;
  fs::remove_all(dir);
}

TEST(Escape, SampleSeedDrawsTheSweepsVariantsAsSweepSeedDoes) {
  const fs::path dir =
      fs::temp_directory_path() / ("nsq_cli_escape_seed_" + std::to_string(::getpid()));
  const std::string sweep = test::source_path("scenarios/sweeps/poses_and_links_holdout.yaml");
  const auto row = [&](const std::string& extra) {
    const auto result = run_nsq("escape --sweep " + sweep + " --variants 0 --iterations 1 --out " +
                                dir.string() + extra);
    EXPECT_EQ(result.status, 0) << result.output;
    std::ifstream in(dir / "escape.csv");
    std::string header, line;
    std::getline(in, header);
    std::getline(in, line);
    return line;
  };
  const std::string file_seed = row("");
  const std::string other_seed = row(" --sample-seed 999");
  EXPECT_EQ(file_seed.rfind("poses_and_links_holdout_0000,", 0), 0u) << file_seed;
  EXPECT_EQ(other_seed.rfind("poses_and_links_holdout_0000,", 0), 0u) << other_seed;
  EXPECT_NE(file_seed, other_seed);  // another variant 0: another start, clearance
  fs::remove_all(dir);
}

TEST(Escape, AVariantBeyondTheSweepIsAUsageError) {
  const auto result = run_nsq(
      "escape --sweep " + test::source_path("scenarios/sweeps/approach_directions_safety.yaml") +
      " --variants 3,108");
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("--variants: '108' is not a variant index (expected 0 to 107)"),
            std::string::npos)
      << result.output;
}

TEST(Help, EveryCommandHasHelp) {
  for (const std::string command : {"", "inspect ", "validate ", "run ", "compare ", "escape "}) {
    const auto result = run_nsq(command + "--help");
    EXPECT_EQ(result.status, 0) << command;
    EXPECT_NE(result.output.find("Usage"), std::string::npos) << command << result.output;
  }
}

}  // namespace
}  // namespace nsq::app
