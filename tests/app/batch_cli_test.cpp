// The batch, sweep, merge and check commands of the nsq binary: one row per scenario and mode,
// a malformed file named while the others complete, shards merged into the full run's bytes,
// expectations checked.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "csv_support.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;
using test::run_nsq;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

size_t lines(const std::string& text) {
  return std::count(text.begin(), text.end(), '\n');
}

class BatchCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nsq_batch_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A short approach of link 4 (0.4 s), with an optional expect block.
  std::string write(const std::string& name, double y, const std::string& expect = "") {
    const fs::path path = dir_ / (name + ".yaml");
    std::ofstream(path) << "name: " << name
                        << "\nrobot:\n  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, "
                           "1.5707963267948966, 0.7853981633974483]\n"
                           "simulation: {duration: 0.4}\n"
                           "obstacles:\n  - mesh: "
                        << test::source_path("assets/obstacles/sphere.obj")
                        << "\n    pose: {position: [-0.1026, " << y
                        << ", 0.6148]}\n    motion: {type: linear, velocity: [0, 0.1, 0]}\n"
                        << expect;
    return path.string();
  }

  // A small sweep of a link-4 approach (base.yaml, 0.4 s) whose file ends with `rest` (its
  // modes and parameters); returns the sweep file's path.
  std::string write_small_sweep(const std::string& rest) {
    std::ofstream(dir_ / "base.yaml")
        << "name: base\nrobot:\n  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, "
           "1.5707963267948966, 0.7853981633974483]\n"
           "simulation: {duration: 0.4}\nobstacles:\n  - mesh: "
        << test::source_path("assets/obstacles/sphere.obj") << "\n";
    std::ofstream(dir_ / "sweep.yaml")
        << "name: small\nscenario: base.yaml\n"
           "approach: {target: [-0.1026, -0.1292, 0.6148], distance: 0.2, start: 0}\n"
        << rest;
    return (dir_ / "sweep.yaml").string();
  }

  std::string three() {
    return write("a", -0.30) + " " + write("b", -0.28) + " " + write("c", -0.26);
  }

  fs::path dir_;
};

TEST_F(BatchCli, WritesOneRowPerScenarioAndMode) {
  const auto result =
      run_nsq("batch " + three() + " --modes none,unprojected,projected --jobs 2 --out " +
              (dir_ / "out").string());
  ASSERT_EQ(result.status, 0) << result.output;
  const std::string csv = read(dir_ / "out" / "summary.csv");
  EXPECT_EQ(lines(csv), 1u + 9u);
  EXPECT_EQ(csv.rfind("run,status,scenario,mode,min_clearance_m,", 0), 0u) << csv;
  EXPECT_EQ(csv.find("wall_time_s"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "out" / "b" / "unprojected" / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "batch.json"));
  // The table and a progress line per run (stdout is not a terminal here).
  EXPECT_NE(result.output.find("[9/9]"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("min clear [mm]"), std::string::npos);
}

TEST_F(BatchCli, AMalformedFileIsNamedAndTheOthersComplete) {
  const std::string bad = test::source_path("tests/data/scenarios/bad/negative_dt.yaml");
  const auto result = run_nsq("batch " + write("a", -0.30) + " " + bad + " " + write("b", -0.28) +
                              " --jobs 2 --out " + (dir_ / "out").string());
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find(bad + ":4: simulation.dt:"), std::string::npos) << result.output;
  const std::string csv = read(dir_ / "out" / "summary.csv");
  EXPECT_EQ(lines(csv), 1u + 5u) << csv;  // a and b in two modes, the bad file once
  size_t ok = 0;
  for (size_t at = csv.find(",ok,"); at != std::string::npos; at = csv.find(",ok,", at + 1))
    ++ok;
  EXPECT_EQ(ok, 4u);
  EXPECT_NE(csv.find(",invalid,negative_dt,"), std::string::npos) << csv;
  EXPECT_TRUE(fs::exists(dir_ / "out" / "b" / "projected" / "summary.json"));
}

TEST_F(BatchCli, ARunThatFailsExitsOneAndTheOthersComplete) {
  // A file where a run's output folder should be makes that run fail while it writes.
  fs::create_directories(dir_ / "out");
  std::ofstream(dir_ / "out" / "b") << "in the way\n";
  const auto result = run_nsq("batch " + write("a", -0.30) + " " + write("b", -0.28) +
                              " --jobs 2 --out " + (dir_ / "out").string());
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("b.yaml (unprojected): error:"), std::string::npos) << result.output;
  const std::string csv = read(dir_ / "out" / "summary.csv");
  EXPECT_NE(csv.find(",failed,b,projected,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",ok,a,projected,"), std::string::npos) << csv;
}

TEST_F(BatchCli, ShardsMergedGiveTheFullRunByteForByte) {
  const std::string files = three() + " " +
                            test::source_path("tests/data/scenarios/bad/negative_dt.yaml") +
                            " --modes none,projected";
  const std::string full = (dir_ / "full").string();
  const std::string s0 = (dir_ / "s0").string(), s1 = (dir_ / "s1").string();
  EXPECT_EQ(run_nsq("batch " + files + " --jobs 2 --out " + full).status, 2);
  EXPECT_EQ(run_nsq("batch " + files + " --jobs 1 --shard 0/2 --out " + s0).status, 2);
  EXPECT_EQ(run_nsq("batch " + files + " --jobs 1 --shard 1/2 --out " + s1).status, 2);
  EXPECT_LT(lines(read(dir_ / "s0" / "summary.csv")), lines(read(dir_ / "full" / "summary.csv")));
  const auto merged = run_nsq("merge " + s1 + " " + s0 + " --out " + (dir_ / "m").string());
  EXPECT_EQ(merged.status, 2) << merged.output;  // as the full run: one file is invalid
  EXPECT_EQ(read(dir_ / "m" / "summary.csv"), read(dir_ / "full" / "summary.csv"));
  EXPECT_EQ(read(dir_ / "m" / "batch.json"), read(dir_ / "full" / "batch.json"));
}

TEST_F(BatchCli, MergeRefusesIncompleteOrForeignShards) {
  const std::string files = three() + " --modes projected";
  const std::string s0 = (dir_ / "s0").string();
  ASSERT_EQ(run_nsq("batch " + files + " --shard 0/2 --out " + s0).status, 0);
  const auto missing = run_nsq("merge " + s0 + " --out " + (dir_ / "m").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("shard 1/2 is missing"), std::string::npos) << missing.output;
  const auto twice = run_nsq("merge " + s0 + " " + s0 + " --out " + (dir_ / "m").string());
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.output.find("given twice"), std::string::npos) << twice.output;
  const std::string other = (dir_ / "other").string();
  ASSERT_EQ(
      run_nsq("batch " + write("d", -0.3) + " --modes projected --shard 1/2 --out " + other).status,
      0);
  const auto foreign = run_nsq("merge " + s0 + " " + other + " --out " + (dir_ / "m").string());
  EXPECT_EQ(foreign.status, 2);
  EXPECT_NE(foreign.output.find("not a shard of the same batch"), std::string::npos)
      << foreign.output;
}

TEST_F(BatchCli, BadShardIsAUsageError) {
  const auto result =
      run_nsq("batch " + write("a", -0.3) + " --shard 2/2 --out " + (dir_ / "out").string());
  EXPECT_EQ(result.status, 2);
  EXPECT_NE(result.output.find("--shard"), std::string::npos) << result.output;
}

TEST_F(BatchCli, CheckPassesFailsAndNeedsAnExpectBlock) {
  const std::string pass = write("pass", -0.30,
                                 "expect:\n  - {modes: [projected], contact: false, "
                                 "reaches_zone: true}\n");
  const std::string fail =
      write("fail", -0.30, "expect: {modes: [projected], min_clearance_above: 1.0}\n");
  const std::string none = write("none", -0.30);
  auto result = run_nsq("check " + pass);
  EXPECT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("2 of 2 expectations hold"), std::string::npos) << result.output;
  result = run_nsq("check " + pass + " " + fail);
  EXPECT_EQ(result.status, 1) << result.output;
  EXPECT_NE(result.output.find("FAIL  projected    min_clearance_above"), std::string::npos)
      << result.output;
  result = run_nsq("check " + none);
  EXPECT_EQ(result.status, 2) << result.output;
  EXPECT_NE(result.output.find("none.yaml: no expect block"), std::string::npos) << result.output;
}

TEST_F(BatchCli, SweepWritesStatisticsAndItsShardsMerge) {
  const std::string sweep =
      write_small_sweep("parameters:\n  azimuth_deg: [-90, 180]\n  speed: [0.1, 0.2]\n");
  const auto full = run_nsq("sweep " + sweep + " --jobs 2 --out " + (dir_ / "full").string());
  ASSERT_EQ(full.status, 0) << full.output;
  EXPECT_NE(full.output.find("small: 4 variants x 2 modes = 8 runs"), std::string::npos)
      << full.output;
  EXPECT_NE(full.output.find("## projected against unprojected"), std::string::npos);
  const std::string csv = read(dir_ / "full" / "summary.csv");
  EXPECT_EQ(lines(csv), 9u);
  // The approach's travel follows the parameters (0.2 m: the distance, nothing moves or stops it).
  EXPECT_NE(csv.find(",sweep.azimuth_deg,sweep.speed,sweep.travel_m,error\n"), std::string::npos)
      << csv;
  EXPECT_NE(csv.find("small_0003"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "full" / "small_0002" / "projected" / "summary.json"));
  EXPECT_FALSE(fs::exists(dir_ / "full" / "small_0002" / "projected" / "timeseries.csv"));
  for (const std::string shard : {"0/3", "1/3", "2/3"}) {
    const std::string out = (dir_ / ("s" + shard.substr(0, 1))).string();
    ASSERT_EQ(run_nsq("sweep " + sweep + " --jobs 1 --shard " + shard + " --out " + out).status, 0);
  }
  const auto merged = run_nsq("merge " + (dir_ / "s0").string() + " " + (dir_ / "s1").string() +
                              " " + (dir_ / "s2").string() + " --out " + (dir_ / "m").string());
  ASSERT_EQ(merged.status, 0) << merged.output;
  for (const char* file :
       {"summary.csv", "batch.json", "aggregate.csv", "paired.csv", "report.md"}) {
    EXPECT_EQ(read(dir_ / "m" / file), read(dir_ / "full" / file)) << file;
  }
}

// `sweep --set`: the base scenario's keys overridden before it is checked, for every variant
// (the sweep's own parameters still set theirs), in the rows' scenario hash; a bad value is the
// usual FILE:LINE: key: expected error with exit 2 and no output; --slurm passes it on.
TEST_F(BatchCli, SweepSetOverridesTheBaseScenario) {
  const std::string sweep =
      write_small_sweep("modes: [projected]\nparameters:\n  speed: [0.1, 0.2]\n");
  ASSERT_EQ(run_nsq("sweep " + sweep + " --jobs 2 --out " + (dir_ / "plain").string()).status, 0);
  const auto set = run_nsq("sweep " + sweep + " --jobs 2 --set simulation.duration=0.25 " +
                           "--set avoidance.rho0=0.1 --out " + (dir_ / "set").string());
  ASSERT_EQ(set.status, 0) << set.output;
  const std::string plain = read(dir_ / "plain" / "summary.csv");
  const std::string overridden = read(dir_ / "set" / "summary.csv");
  EXPECT_EQ(test::csv_column(plain, "duration_s"), (std::vector<std::string>{"0.4", "0.4"}));
  EXPECT_EQ(test::csv_column(overridden, "duration_s"), (std::vector<std::string>{"0.25", "0.25"}));
  EXPECT_EQ(test::csv_column(overridden, "parameters.rho0"),
            (std::vector<std::string>{"0.1", "0.1"}));
  EXPECT_EQ(test::csv_column(overridden, "sweep.speed"), test::csv_column(plain, "sweep.speed"));
  EXPECT_NE(test::csv_column(overridden, "scenario_hash"),
            test::csv_column(plain, "scenario_hash"));

  const auto bad =
      run_nsq("sweep " + sweep + " --set avoidance.rho0=-1 --out " + (dir_ / "bad").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("sweep.yaml:2: scenario: "), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("avoidance.rho0: expected"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  const auto malformed = run_nsq("sweep " + sweep + " --set rho0 --out " + (dir_ / "bad").string());
  EXPECT_EQ(malformed.status, 2) << malformed.output;
  EXPECT_NE(malformed.output.find("expected KEY=VALUE"), std::string::npos) << malformed.output;

  const auto slurm = run_nsq("sweep " + sweep + " --set simulation.duration=0.25 --slurm 2 --out " +
                             (dir_ / "job").string());
  ASSERT_EQ(slurm.status, 0) << slurm.output;
  EXPECT_NE(read(dir_ / "job" / "slurm.sh").find("--set simulation.duration=0.25"),
            std::string::npos);
}

// --seed draws the random sample another seed gives, as if the file said it: the same rows as
// the file with that seed written in (whose sample differs from the file's own), the seed in
// batch.json and in the Slurm job; a grid sweep has no seed to replace.
TEST_F(BatchCli, SweepSeedDrawsTheSampleOfAnotherSeed) {
  const std::string rest =
      "modes: [projected]\nsample: {type: random, count: 3, seed: SEED}\n"
      "parameters:\n  speed: {from: 0.05, to: 0.2}\n";
  auto with_seed = [&](const std::string& seed) {
    std::string text = rest;
    text.replace(text.find("SEED"), 4, seed);
    return write_small_sweep(text);
  };
  std::string sweep = with_seed("2");
  ASSERT_EQ(run_nsq("sweep " + sweep + " --jobs 2 --out " + (dir_ / "two").string()).status, 0);
  sweep = with_seed("1");
  ASSERT_EQ(run_nsq("sweep " + sweep + " --jobs 2 --out " + (dir_ / "one").string()).status, 0);
  const auto seeded =
      run_nsq("sweep " + sweep + " --seed 2 --jobs 2 --out " + (dir_ / "s").string());
  ASSERT_EQ(seeded.status, 0) << seeded.output;
  const std::string two = read(dir_ / "two" / "summary.csv");
  const std::string one = read(dir_ / "one" / "summary.csv");
  const std::string s = read(dir_ / "s" / "summary.csv");
  EXPECT_EQ(test::csv_column(s, "sweep.speed"), test::csv_column(two, "sweep.speed"));
  EXPECT_EQ(test::csv_column(s, "min_clearance_m"), test::csv_column(two, "min_clearance_m"));
  EXPECT_NE(test::csv_column(s, "sweep.speed"), test::csv_column(one, "sweep.speed"));
  EXPECT_NE(read(dir_ / "s" / "batch.json").find("\"seed\": 2"), std::string::npos);
  EXPECT_NE(read(dir_ / "one" / "batch.json").find("\"seed\": 1"), std::string::npos);

  const auto slurm =
      run_nsq("sweep " + sweep + " --seed 2 --slurm 2 --out " + (dir_ / "job").string());
  ASSERT_EQ(slurm.status, 0) << slurm.output;
  EXPECT_NE(read(dir_ / "job" / "slurm.sh").find("--seed 2"), std::string::npos);

  const std::string grid = write_small_sweep("modes: [projected]\nparameters:\n  speed: [0.1]\n");
  const auto refused = run_nsq("sweep " + grid + " --seed 2 --out " + (dir_ / "grid").string());
  EXPECT_EQ(refused.status, 2) << refused.output;
  EXPECT_NE(refused.output.find("sweep.yaml: --seed: the sweep's sample is a grid"),
            std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(dir_ / "grid"));
  const auto negative = run_nsq("sweep " + sweep + " --seed -1 --out " + (dir_ / "neg").string());
  EXPECT_EQ(negative.status, 2) << negative.output;
  EXPECT_FALSE(fs::exists(dir_ / "neg"));
}

// The same sweep and batch in two clones at different paths, each run from its clone's root:
// summary.csv holds the paths as given (relative), so every output file has the same bytes.
TEST_F(BatchCli, TheSameSweepFromTwoClonesAtDifferentPathsGivesTheSameBytes) {
  std::vector<fs::path> clones{dir_ / "one" / "nsq", dir_ / "two" / "deeper" / "nsq"};
  for (const fs::path& clone : clones) {
    fs::create_directories(clone / "sweeps");
    fs::copy_file(test::source_path("assets/obstacles/sphere.obj"), clone / "sphere.obj");
    std::ofstream(clone / "base.yaml")
        << "name: base\nrobot:\n  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, "
           "1.5707963267948966, 0.7853981633974483]\n"
           "simulation: {duration: 0.2}\nobstacles:\n  - mesh: sphere.obj\n"
           "    pose: {position: [-0.1026, -0.30, 0.6148]}\n";
    std::ofstream(clone / "sweeps" / "small.yaml")
        << "name: small\nscenario: ../base.yaml\n"
           "approach: {target: [-0.1026, -0.1292, 0.6148], distance: 0.2, start: 0}\n"
           "parameters:\n  speed: [0.1, 0.2]\n";
    for (const std::string command : {"sweep sweeps/small.yaml --jobs 1 --out out/sweep",
                                      "batch base.yaml --jobs 1 --out out/batch"}) {
      const std::string line =
          "cd '" + clone.string() + "' && " + NSQ_BINARY + " " + command + " > /dev/null 2>&1";
      ASSERT_EQ(std::system(line.c_str()), 0) << line;
    }
  }
  const std::string csv = read(clones[0] / "out" / "sweep" / "summary.csv");
  EXPECT_NE(csv.find(",base.yaml,"), std::string::npos) << csv;
  EXPECT_EQ(csv.find(dir_.string()), std::string::npos) << csv;
  for (const char* file :
       {"sweep/summary.csv", "sweep/batch.json", "sweep/aggregate.csv", "sweep/paired.csv",
        "sweep/report.md", "batch/summary.csv", "batch/batch.json"}) {
    const std::string first = read(clones[0] / "out" / file);
    EXPECT_FALSE(first.empty()) << file;
    EXPECT_EQ(first, read(clones[1] / "out" / file)) << file;
  }
  // A run's summary.json (which also holds its wall-clock time) names the file the same way.
  const std::string json =
      read(clones[1] / "out" / "sweep" / "small_0001" / "projected" / "summary.json");
  EXPECT_NE(json.find("\"scenario_file\": \"base.yaml\""), std::string::npos) << json;
}

TEST(BatchCliHelp, EveryNewCommandHasHelp) {
  for (const std::string command : {"batch", "sweep", "merge", "check"}) {
    const auto result = run_nsq(command + " --help");
    EXPECT_EQ(result.status, 0) << command;
    EXPECT_NE(result.output.find("Usage"), std::string::npos) << command << result.output;
  }
}

}  // namespace
}  // namespace nsq::app
