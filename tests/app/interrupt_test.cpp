// SIGINT and SIGTERM on a running `nsq run` and `nsq batch`: the process stops by itself (not
// killed by the signal) with status 128 + signal, says what finished, and leaves no output file
// under its final name that is not complete (an unfinished run writes nothing at all).

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace nsq::test {
namespace {

namespace fs = std::filesystem;

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / (std::string("nsq_interrupt_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A scenario with a sphere passing link 4, `duration` simulated seconds long.
  fs::path scenario(const std::string& name, double duration) const {
    const fs::path path = dir_ / (name + ".yaml");
    std::ofstream(path) << "name: " << name << "\nsimulation: {duration: " << duration
                        << ", log_rate: 10}\nobstacles:\n  - mesh: \""
                        << source_path("assets/obstacles/sphere.obj")
                        << "\"\n    pose: {position: [0.2, -0.4, 0.6]}\n"
                        << "    motion: {type: linear, velocity: [0, 0.01, 0]}\n";
    return path;
  }

  // Sends `signal` once `ready(output, seconds)` holds.
  static ProcessWatcher signal_when(int signal,
                                    std::function<bool(const std::string&, double)> ready) {
    auto sent = std::make_shared<bool>(false);
    return [=](pid_t pid, const std::string& output, double seconds) {
      if (!*sent && ready(output, seconds)) {
        ::kill(pid, signal);
        *sent = true;
      }
    };
  }

  fs::path dir_;
};

// Every file under `dir` is complete: no temporary left, each summary.json parses.
void expect_only_complete_files(const fs::path& dir) {
  for (const std::string& relative : files_under(dir.string())) {
    const fs::path path = dir / relative;
    if (fs::is_directory(path)) continue;
    EXPECT_EQ(path.filename().string().find(".tmp"), std::string::npos) << "left " << path;
    if (path.filename() == "summary.json") {
      std::ifstream in(path);
      std::stringstream text;
      text << in.rdbuf();
      EXPECT_NO_THROW((void)nlohmann::json::parse(text.str())) << path << " is not complete";
    }
  }
}

TEST_F(Interrupt, SigintStopsARunWithoutWritingIt) {
  const fs::path out = dir_ / "out";
  const ProcessResult r =
      run_process(NSQ_BINARY, {"run", scenario("long", 600).string(), "--out", out.string()}, 60,
                  signal_when(SIGINT, [](const std::string&, double s) { return s > 1.0; }));
  EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\n" << r.output;
  EXPECT_EQ(r.status, 130) << r.output;
  EXPECT_NE(r.output.find("SIGINT"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "projected" / "timeseries.csv"));
  EXPECT_FALSE(fs::exists(out / "projected" / "summary.json"));
  EXPECT_TRUE(files_under(out.string()).empty()) << "wrote under " << out;
  EXPECT_LT(r.seconds, 30.0) << "did not stop promptly";
}

TEST_F(Interrupt, SigtermStopsACompareWithStatus143) {
  const fs::path out = dir_ / "out";
  const ProcessResult r =
      run_process(NSQ_BINARY, {"compare", scenario("long", 600).string(), "--out", out.string()},
                  60, signal_when(SIGTERM, [](const std::string&, double s) { return s > 1.0; }));
  EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\n" << r.output;
  EXPECT_EQ(r.status, 143) << r.output;
  EXPECT_FALSE(fs::exists(out / "comparison.json"));
  expect_only_complete_files(out);
}

TEST_F(Interrupt, SigintStopsABatchAndSaysWhatFinished) {
  // Two jobs: the short run finishes, then the signal stops the long one.
  const fs::path out = dir_ / "out";
  const ProcessResult r =
      run_process(NSQ_BINARY,
                  {"batch", scenario("short", 0.05).string(), scenario("long", 600).string(),
                   "--modes", "projected", "--jobs", "2", "--out", out.string()},
                  60, signal_when(SIGINT, [](const std::string& output, double) {
                    return output.find("short projected: ok") != std::string::npos;
                  }));
  EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\n" << r.output;
  EXPECT_EQ(r.status, 130) << r.output;
  EXPECT_NE(r.output.find("1 of 2 runs finished"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("short projected: ok"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "short" / "projected" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "long" / "projected" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "summary.csv"));  // the batch is not complete
  expect_only_complete_files(out);
}

}  // namespace
}  // namespace nsq::test
