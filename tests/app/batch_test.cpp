// Batches in the library: shard assignment, the run list, loading with invalid files and
// colliding names, parallel_for, and results that do not depend on the number of jobs.

#include "app/sim/batch.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "app/cli/inspect.hpp"
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

TEST(Shard, RunIGoesToShardIModN) {
  const Shard shard = parse_shard("1/3");
  EXPECT_EQ(shard.index, 1);
  EXPECT_EQ(shard.count, 3);
  std::vector<size_t> mine;
  for (size_t r = 0; r < 10; ++r) {
    if (shard.owns(r)) mine.push_back(r);
  }
  EXPECT_EQ(mine, (std::vector<size_t>{1, 4, 7}));
  EXPECT_TRUE(Shard{}.owns(5));  // the default is the whole batch
  for (const char* bad : {"3/3", "1", "a/2", "-1/2", "1/0", "0/2/3", ""}) {
    EXPECT_THROW(parse_shard(bad), UsageError) << bad;
  }
}

TEST(ModeList, ParsesNamesAndRejectsRepeats) {
  EXPECT_EQ(parse_mode_list("none,projected", "--modes"),
            (std::vector<AvoidanceMode>{AvoidanceMode::kNone, AvoidanceMode::kProjected}));
  EXPECT_THROW(parse_mode_list("projected,projected", "--modes"), UsageError);
  EXPECT_THROW(parse_mode_list("sideways", "--modes"), UsageError);
}

TEST(ParallelFor, RunsEveryIndexOnceAndRethrows) {
  std::vector<std::atomic<int>> hits(100);
  parallel_for(hits.size(), 4, [&](size_t i) { ++hits[i]; });
  for (const auto& h : hits)
    EXPECT_EQ(h.load(), 1);
  EXPECT_THROW(parallel_for(10, 2,
                            [](size_t i) {
                              if (i == 7) throw std::runtime_error("seven");
                            }),
               std::runtime_error);
}

class BatchFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nsq_batch_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A short approach of link 4 (0.3 s); `name` names the scenario, `file` the file.
  std::string write(const std::string& file, const std::string& name, double y = -0.30) {
    const fs::path path = dir_ / file;
    std::ofstream(path) << "name: " << name
                        << "\nrobot:\n  q0: [0.9, -0.7853981633974483, 0, -2.356194490192345, 0, "
                           "1.5707963267948966, 0.7853981633974483]\n"
                           "simulation: {duration: 0.3}\n"
                           "obstacles:\n  - mesh: "
                        << test::source_path("assets/obstacles/sphere.obj")
                        << "\n    pose: {position: [-0.1026, " << y
                        << ", 0.6148]}\n    motion: {type: linear, velocity: [0, 0.1, 0]}\n";
    return path.string();
  }

  fs::path dir_;
};

TEST_F(BatchFiles, RunListIsFilesInOrderThenModesInOrder) {
  const std::string bad = test::source_path("tests/data/scenarios/bad/negative_dt.yaml");
  const std::vector<BatchItem> items =
      load_batch_items({write("a.yaml", "a"), bad, write("b.yaml", "b")}, std::nullopt, 2);
  ASSERT_EQ(items.size(), 3u);
  EXPECT_TRUE(items[0].scenario.has_value());
  EXPECT_FALSE(items[1].scenario.has_value());
  EXPECT_EQ(items[1].name, "negative_dt");
  EXPECT_EQ(items[1].error.rfind(bad + ":4: simulation.dt:", 0), 0u) << items[1].error;
  const std::vector<BatchRun> runs = batch_runs(items);
  ASSERT_EQ(runs.size(), 5u);  // a: 2 modes, the bad file: 1 run, b: 2 modes
  EXPECT_EQ(runs[0].item, 0u);
  EXPECT_EQ(*runs[0].mode, AvoidanceMode::kUnprojected);
  EXPECT_EQ(*runs[1].mode, AvoidanceMode::kProjected);
  EXPECT_EQ(runs[2].item, 1u);
  EXPECT_FALSE(runs[2].mode.has_value());
  EXPECT_EQ(runs[4].item, 2u);
  // With --modes, an invalid file has a (failing) run per mode too.
  const auto with_modes = load_batch_items(
      {bad}, std::vector<AvoidanceMode>{AvoidanceMode::kNone, AvoidanceMode::kProjected}, 1);
  EXPECT_EQ(batch_runs(with_modes).size(), 2u);
}

TEST_F(BatchFiles, ASecondScenarioOfTheSameNameIsRefused) {
  const std::vector<BatchItem> items =
      load_batch_items({write("one.yaml", "same"), write("two.yaml", "same")}, std::nullopt, 1);
  EXPECT_TRUE(items[0].scenario.has_value());
  EXPECT_FALSE(items[1].scenario.has_value());
  EXPECT_NE(items[1].error.find("scenario name 'same' is also used by"), std::string::npos);
}

TEST_F(BatchFiles, ResultsDoNotDependOnJobsOrShards) {
  const std::vector<BatchItem> items = load_batch_items(
      {write("a.yaml", "a"), write("b.yaml", "b", -0.28), write("c.yaml", "c", -0.26)},
      std::vector<AvoidanceMode>{AvoidanceMode::kNone, AvoidanceMode::kProjected}, 2);
  const std::vector<BatchRun> runs = batch_runs(items);
  BatchOptions options;
  options.jobs = 1;
  const std::string serial = to_csv(batch_table(items, runs, run_batch(items, runs, options), {}));
  options.jobs = 3;
  const std::string parallel =
      to_csv(batch_table(items, runs, run_batch(items, runs, options), {}));
  EXPECT_EQ(serial, parallel);
  // Shard 1/2 holds runs 1, 3, 5, in that order.
  options.shard = Shard{1, 2};
  const std::vector<BatchResult> half = run_batch(items, runs, options);
  ASSERT_EQ(half.size(), 3u);
  EXPECT_EQ(half[0].run, 1u);
  EXPECT_EQ(half[2].run, 5u);
  const SummaryTable table = batch_table(items, runs, half, {});
  EXPECT_EQ(table.cell(0, "run"), "1");
  EXPECT_EQ(table.cell(0, "scenario"), "a");
  EXPECT_EQ(table.cell(0, "mode"), "projected");
  EXPECT_EQ(table.cell(0, "status"), "ok");
}

TEST_F(BatchFiles, WritesEachRunsOutputsUnderItsNameAndMode) {
  const std::vector<BatchItem> items = load_batch_items(
      {write("a.yaml", "a/../x")}, std::vector<AvoidanceMode>{AvoidanceMode::kProjected}, 1);
  const std::vector<BatchRun> runs = batch_runs(items);
  BatchOptions options;
  options.out_dir = dir_ / "out";
  run_batch(items, runs, options);
  // The name is made one safe folder.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "a_.._x" / "projected" / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "a_.._x" / "projected" / "summary.json"));
  options.write_timeseries = false;
  options.out_dir = dir_ / "lean";
  run_batch(items, runs, options);
  EXPECT_FALSE(fs::exists(dir_ / "lean" / "a_.._x" / "projected" / "timeseries.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "lean" / "a_.._x" / "projected" / "summary.json"));
}

}  // namespace
}  // namespace nsq::app
