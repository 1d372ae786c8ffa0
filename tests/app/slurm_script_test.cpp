// `nsq sweep|batch --slurm N`: the job script's directives, shard and merge commands and quoting,
// checked on the text and by bash itself (syntax, and the words a quoted path reads back as).

#include "app/cli/slurm_script.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/cli/inspect.hpp"  // UsageError
#include "test_support.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

SlurmJob four_shards() {
  SlurmJob job;
  job.name = "nsq-approach_directions";
  job.nsq = "/opt/nsq/bin/nsq";
  job.workdir = "/home/u/nsq";
  job.command = {"sweep", "scenarios/sweeps/approach_directions.yaml"};
  job.out = "/home/u/nsq/out/approach_directions";
  job.shards = 4;
  return job;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SlurmScript, IsAnArrayOfShardsWhoseTaskZeroSubmitsTheMergeAfterThem) {
  const std::string s = slurm_script(four_shards());
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_TRUE(has(s, "\n#SBATCH --array=0-3\n")) << s;
  EXPECT_TRUE(has(s, "\n#SBATCH --job-name=nsq-approach_directions\n")) << s;
  EXPECT_TRUE(has(s, "\n#SBATCH --cpus-per-task=1\n")) << s;
  EXPECT_TRUE(has(s, "\n#SBATCH --chdir=/home/u/nsq\n")) << s;
  EXPECT_TRUE(has(s, "\n#SBATCH --output=/home/u/nsq/out/approach_directions/logs/shard-%a.log\n"))
      << s;
  EXPECT_FALSE(has(s, "--partition")) << s;
  EXPECT_FALSE(has(s, "--time")) << s;
  EXPECT_TRUE(has(s, "#   sbatch /home/u/nsq/out/approach_directions/slurm.sh\n")) << s;
  // Every shard runs its part of the run list; the merge waits for all of them to succeed.
  EXPECT_TRUE(has(s,
                  "exec /opt/nsq/bin/nsq sweep scenarios/sweeps/approach_directions.yaml"
                  " --jobs 1 --shard \"$SLURM_ARRAY_TASK_ID/4\" --out "
                  "/home/u/nsq/out/approach_directions/shards/\"$SLURM_ARRAY_TASK_ID\"\n"))
      << s;
  EXPECT_TRUE(has(s, "if [ \"$SLURM_ARRAY_TASK_ID\" = 0 ]; then\n  sbatch --parsable")) << s;
  EXPECT_TRUE(has(s, " --dependency=afterok:\"$SLURM_ARRAY_JOB_ID\" --kill-on-invalid-dep=yes"))
      << s;
  EXPECT_TRUE(has(s,
                  " --wrap='/opt/nsq/bin/nsq merge /home/u/nsq/out/approach_directions/shards/0 "
                  "/home/u/nsq/out/approach_directions/shards/1 "
                  "/home/u/nsq/out/approach_directions/shards/2 "
                  "/home/u/nsq/out/approach_directions/shards/3 --out "
                  "/home/u/nsq/out/approach_directions'\n"))
      << s;
  EXPECT_FALSE(has(s, "shards/4")) << s;
}

TEST(SlurmScript, PartitionTimeAndCoresGoToTheDirectivesAndTheShards) {
  SlurmJob job = four_shards();
  job.partition = "short";
  job.time = "00:30:00";
  job.cpus_per_task = 8;
  const std::string s = slurm_script(job);
  EXPECT_TRUE(has(s, "\n#SBATCH --partition=short\n#SBATCH --time=00:30:00\n")) << s;
  EXPECT_TRUE(has(s, "\n#SBATCH --cpus-per-task=8\n")) << s;
  EXPECT_TRUE(has(s, " --jobs 8 --shard ")) << s;
  // The merge job goes to the same partition with the same limit.
  EXPECT_TRUE(has(s,
                  "--kill-on-invalid-dep=yes --chdir=/home/u/nsq --partition=short "
                  "--time=00:30:00 --output="))
      << s;
}

TEST(SlurmScript, ADirectiveValueThatIsNotOneWordIsRefused) {
  SlurmJob job = four_shards();
  job.partition = "short\n#SBATCH --mem=1T";
  EXPECT_THROW(slurm_script(job), UsageError);
  job.partition = "";
  job.time = "1 day";
  EXPECT_THROW(slurm_script(job), UsageError);
}

// What bash makes of the script: valid syntax, and quoted words that read back as written.
class SlurmScriptFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("nsq_slurm_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(SlurmScriptFiles, WrittenExecutableWithItsLogFolderAndValidForBash) {
  SlurmJob job = four_shards();
  job.out = dir_ / "it's out";
  const fs::path script = write_slurm_script(job);
  EXPECT_EQ(script, dir_ / "it's out" / "slurm.sh");
  EXPECT_TRUE(fs::is_directory(dir_ / "it's out" / "logs"));
  EXPECT_NE(fs::status(script).permissions() & fs::perms::owner_exec, fs::perms::none);
  EXPECT_EQ(std::system(("bash -n " + shell_quote(script.string())).c_str()), 0);
  // Run outside a job, it refuses and says how to submit it.
  const std::string run = "bash " + shell_quote(script.string()) + " 2>/dev/null";
  const int status = std::system(run.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
}

TEST(ShellQuote, LeavesPlainWordsBareAndQuotesTheRest) {
  EXPECT_EQ(shell_quote("out/shards/0"), "out/shards/0");
  EXPECT_EQ(shell_quote("--time=1:00"), "--time=1:00");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
}

TEST(ShellQuote, ReadsBackAsTheSameWordInSh) {
  for (const std::string& word : {std::string("plain/a.yaml"), std::string("it's"), std::string(""),
                                  std::string("a b"), std::string("$HOME `x` \"q\" \\ *")}) {
    const fs::path file = fs::temp_directory_path() / ("nsq_quote_" + std::to_string(::getpid()));
    const std::string command =
        "sh -c 'printf %s \"$1\"' sh " + shell_quote(word) + " > " + shell_quote(file.string());
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream in(file);
    std::stringstream read;
    read << in.rdbuf();
    EXPECT_EQ(read.str(), word);
    fs::remove(file);
  }
}

// Through the binary: the script for the repository's sweep, and the option rules.
TEST_F(SlurmScriptFiles, SweepAndBatchWriteTheScriptAndSayHowToSubmitIt) {
  const std::string sweep = test::source_path("scenarios/sweeps/approach_directions.yaml");
  const std::string out = (dir_ / "sweep").string();
  auto result = test::run_nsq("sweep " + sweep + " --slurm 4 --time 10:00 --out " + out);
  ASSERT_EQ(result.status, 0) << result.output;
  EXPECT_NE(result.output.find("submit it with: sbatch " + out + "/slurm.sh"), std::string::npos)
      << result.output;
  std::ifstream in(dir_ / "sweep" / "slurm.sh");
  std::stringstream script;
  script << in.rdbuf();
  EXPECT_NE(script.str().find("\n#SBATCH --array=0-3\n"), std::string::npos) << script.str();
  EXPECT_NE(script.str().find(" sweep " + sweep + " --jobs 1 --shard "), std::string::npos);
  EXPECT_NE(script.str().find("--time=10:00"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "sweep" / "summary.csv"));  // nothing ran

  const std::string scenario = test::source_path("scenarios/paper/fig5_approach_link4.yaml");
  result = test::run_nsq("batch " + scenario + " --modes projected --slurm 2 --cpus-per-task 2" +
                         " --out " + (dir_ / "batch").string());
  ASSERT_EQ(result.status, 0) << result.output;
  std::ifstream batch_in(dir_ / "batch" / "slurm.sh");
  std::stringstream batch;
  batch << batch_in.rdbuf();
  EXPECT_NE(batch.str().find(" batch " + scenario + " --modes projected --jobs 2 --shard "),
            std::string::npos)
      << batch.str();
  EXPECT_NE(batch.str().find("#SBATCH --job-name=nsq-batch\n"), std::string::npos);

  EXPECT_EQ(test::run_nsq("sweep " + sweep + " --slurm 4 --shard 0/4").status, 2);
  EXPECT_EQ(test::run_nsq("sweep " + sweep + " --partition short").status, 2);
  EXPECT_EQ(test::run_nsq("sweep " + sweep + " --slurm 0").status, 2);
  EXPECT_EQ(test::run_nsq("sweep " + sweep + " --slurm 2 --partition 'a b' --out " + out).status,
            2);
  for (const std::string& command : {std::string("sweep"), std::string("batch")}) {
    const auto help = test::run_nsq(command + " --help");
    EXPECT_NE(help.output.find("sbatch OUT/slurm.sh"), std::string::npos) << help.output;
  }
}

}  // namespace
}  // namespace nsq::app
