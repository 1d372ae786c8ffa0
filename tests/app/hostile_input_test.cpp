// Hostile input through the real `nsq` binary: every malformed scenario, URDF and mesh file
// must make `nsq validate`, `nsq run` and `nsq inspect` exit non-zero within 60 s, by exit()
// and not by a signal, with a message naming the offending file, and leave nothing under the
// output folder. The frozen cases live in tests/data/{scenarios,urdf,mesh}/bad/ (a first-line
// `expect:` comment, where present, is a part of the message); the cases too large or too
// regular to keep as files are generated here.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace nsq::test {
namespace {

namespace fs = std::filesystem;

// s, per command: each takes well under a second alone, but ctest -j and other sessions on a
// two-core machine have stretched one past 10 s.
constexpr double kTimeLimit = 60.0;

class HostileInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The process id keeps two runs of the suite (two build folders) out of each other's way.
    dir_ = fs::path(::testing::TempDir()) /
           (std::string("nsq_hostile_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& content) const {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }

  /// A scenario whose robot is `urdf` (absolute path).
  fs::path scenario_with_urdf(const std::string& urdf) const {
    return write("robot_" + fs::path(urdf).stem().string() + ".yaml",
                 "robot:\n  urdf: \"" + urdf + "\"\nsimulation: {duration: 0.05}\n");
  }
  /// A scenario with one obstacle of mesh `mesh` (absolute path).
  fs::path scenario_with_mesh(const std::string& mesh) const {
    return write("mesh_" + fs::path(mesh).filename().string() + ".yaml",
                 "simulation: {duration: 0.05}\nobstacles:\n  - mesh: \"" + mesh +
                     "\"\n    pose: {position: [0.5, 0.3, 0.5]}\n");
  }

  /// Runs nsq with `arguments` and checks that it failed cleanly, naming `named`, and wrote
  /// nothing under `out` (when given).
  void expect_clean_failure(const std::vector<std::string>& arguments, const std::string& named,
                            const std::string& expected = "", const fs::path& out = {}) const {
    std::string command;
    for (const std::string& a : arguments)
      command += " " + a;
    SCOPED_TRACE("nsq" + command);
    const ProcessResult r = run_process(NSQ_BINARY, arguments, kTimeLimit);
    EXPECT_FALSE(r.timed_out) << "still running after " << kTimeLimit << " s";
    EXPECT_TRUE(r.exited) << "ended by signal " << r.signal << "\n" << r.output;
    EXPECT_NE(r.status, 0) << r.output;
    EXPECT_LT(r.seconds, kTimeLimit);
    EXPECT_NE(r.output.find(named), std::string::npos) << "does not name " << named << ":\n"
                                                       << r.output;
    if (!expected.empty()) {
      EXPECT_NE(r.output.find(expected), std::string::npos) << "expected '" << expected << "' in:\n"
                                                            << r.output;
    }
    if (!out.empty()) {
      EXPECT_TRUE(files_under(out.string()).empty()) << "wrote under " << out;
    }
  }

  /// validate and run of a scenario file.
  void expect_scenario_fails(const fs::path& scenario, const std::string& named,
                             const std::string& expected = "") const {
    expect_clean_failure({"validate", scenario.string()}, named, expected);
    const fs::path out = dir_ / ("out_" + scenario.stem().string());
    expect_clean_failure({"run", scenario.string(), "--out", out.string()}, named, expected, out);
  }

  fs::path dir_;
};

// The `expect:` part of a frozen file's first lines ("# expect: ..." or "<!-- expect: ... -->").
std::string expected_message(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (int i = 0; i < 2 && std::getline(in, line); ++i) {
    const size_t at = line.find("expect: ");
    if (at == std::string::npos) continue;
    std::string text = line.substr(at + 8);
    const size_t end = text.find(" -->");
    return end == std::string::npos ? text : text.substr(0, end);
  }
  return "";
}

std::vector<fs::path> files_in(const std::string& relative) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(source_path(relative)))
    files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

const std::string kPandaQ = "0,-0.785,0,-2.356,0,1.571,0.785";

TEST_F(HostileInput, EveryBadScenarioFailsCleanly) {
  const std::vector<fs::path> files = files_in("tests/data/scenarios/bad");
  ASSERT_GE(files.size(), 20u);
  for (const fs::path& file : files) {
    expect_scenario_fails(file, file.string(), expected_message(file));
  }
}

TEST_F(HostileInput, EveryBadUrdfFailsCleanlyInInspectValidateAndRun) {
  const std::vector<fs::path> files = files_in("tests/data/urdf/bad");
  ASSERT_GE(files.size(), 20u);
  for (const fs::path& file : files) {
    const std::string expected = expected_message(file);
    expect_clean_failure({"inspect", file.string(), "--q", kPandaQ}, file.string(), expected);
    expect_scenario_fails(scenario_with_urdf(file.string()), file.string(), expected);
  }
}

TEST_F(HostileInput, EveryBadMeshFailsCleanlyInInspectValidateAndRun) {
  const std::vector<fs::path> files = files_in("tests/data/mesh/bad");
  ASSERT_GE(files.size(), 10u);
  for (const fs::path& file : files) {
    const std::string expected = expected_message(file);
    expect_clean_failure({"inspect", panda_urdf(), "--q", kPandaQ, "--obstacle", file.string(),
                          "--obstacle-pose", "0.5,0.3,0.5"},
                         file.string(), expected);
    expect_scenario_fails(scenario_with_mesh(file.string()), file.string(), expected);
  }
}

// Documents that yaml-cpp would parse recursively (a stack overflow at this depth), aliases that
// expand exponentially or refer to themselves, and files beyond the size limit.
TEST_F(HostileInput, GeneratedHostileScenariosFailCleanly) {
  const int deep = 10000;
  struct Case {
    std::string name, content, expected;
  };
  std::vector<Case> cases;
  cases.push_back({"deep_flow.yaml",
                   "description: " + std::string(deep, '[') + "1" + std::string(deep, ']') + "\n",
                   "nested or indented deeper"});
  {
    std::string dashes = "obstacles:\n";
    for (int i = 0; i < deep; ++i)
      dashes += "- ";
    cases.push_back({"deep_dashes.yaml", dashes + "x\n", "nested or indented deeper"});
  }
  {
    std::string indented;
    for (int i = 0; i < 400; ++i)
      indented += std::string(i, ' ') + "k" + std::to_string(i) + ":\n";
    cases.push_back({"deep_indentation.yaml", indented + std::string(400, ' ') + "x: 1\n",
                     "nested or indented deeper"});
  }
  {
    // "Billion laughs": nine levels of ten aliases each.
    std::string bomb = "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
    for (int level = 1; level <= 9; ++level) {
      const std::string previous = "*a" + std::to_string(level - 1);
      bomb += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
      for (int i = 0; i < 10; ++i)
        bomb += (i ? ", " : "") + previous;
      bomb += "]\n";
    }
    cases.push_back({"billion_laughs.yaml", bomb + "description: *a9\n", "aliases are expanded"});
  }
  cases.push_back({"self_alias.yaml", "robot: &r\n  q0: *r\n", ""});
  cases.push_back({"too_large.yaml", "description: \"" + std::string((1u << 20) + 10, 'x') + "\"\n",
                   "larger than"});
  cases.push_back({"empty.yaml", "", "expected a mapping"});
  cases.push_back({"only_comment.yaml", "# nothing\n", "expected a mapping"});
  {
    std::string garbage;
    for (int i = 0; i < 5000; ++i)
      garbage += static_cast<char>((i * 131 + 17) % 256);
    cases.push_back({"binary_garbage.yaml", garbage, ""});
  }
  cases.push_back({"not_utf8.yaml", "name: \"\xff\xfe\xc3\x28\"\nsimulation: {dt: \xff}\n", ""});
  cases.push_back({"tab_indented.yaml", "simulation:\n\tdt: 0.001\n", ""});
  cases.push_back({"nan_dt.yaml", "simulation: {dt: .nan}\n", "expected a finite number"});
  cases.push_back({"inf_duration.yaml", "simulation: {duration: .inf}\n", "finite number"});
  {
    std::string huge = "robot:\n  q0: [";
    for (int i = 0; i < 100000; ++i)
      huge += (i ? ",0" : "0");
    cases.push_back({"huge_array.yaml", huge + "]\n", "expected a list of 7 numbers"});
  }
  {
    std::string many = "obstacles:\n";
    for (int i = 0; i < 1000; ++i)
      many += "  - {mesh: " + source_path("assets/obstacles/sphere.obj") + "}\n";
    cases.push_back({"many_obstacles.yaml", many, "at most"});
  }
  cases.push_back({"dt_zero.yaml", "simulation: {dt: 0}\n", "a step in (0, 0.01]"});
  cases.push_back({"rho0_equal_rho_min.yaml", "avoidance: {rho0: 0.01, rho_min: 0.01}\n",
                   "greater than rho_min"});
  cases.push_back({"yield_task_floor.yaml",
                   "avoidance: {priority: safety, yield_task_floor: 1.5}\n",
                   "avoidance.yield_task_floor: expected a share in [0, 1]"});
  cases.push_back({"yield_joint_bounds.yaml",
                   "avoidance: {priority: safety, yield_joint_bounds: 2}\n",
                   "avoidance.yield_joint_bounds: expected true or false"});
  cases.push_back({"escape_horizon.yaml", "avoidance: {priority: safety, escape_horizon: 1e308}\n",
                   "avoidance.escape_horizon: expected a horizon in [0.05, 2] (s)"});
  cases.push_back(
      {"escape_check.yaml",
       "avoidance: {priority: safety, escape_horizon: 0.2, escape_check: 0.5}\n",
       "avoidance.escape_check: expected an interval in [simulation.dt, escape_horizon]"});
  cases.push_back({"escape_margin.yaml", "avoidance: {priority: safety, escape_margin: 0.04}\n",
                   "avoidance.escape_margin: expected a clearance in [0, critical_distance)"});
  cases.push_back({"escape.yaml", "avoidance: {priority: safety, escape: plan}\n",
                   "avoidance.escape: expected true or false"});
  cases.push_back({"override_motors.yaml", "controller: {limits: {override_motors: both}}\n",
                   "controller.limits.override_motors: expected one of all, own, got 'both'"});
  cases.push_back({"directory.yaml", "", ""});
  for (const Case& c : cases) {
    fs::path path = write(c.name, c.content);
    if (c.name == "directory.yaml") {
      fs::remove(path);
      fs::create_directories(path);
    }
    expect_scenario_fails(path, path.string(), c.expected);
  }
  expect_scenario_fails(dir_ / "missing.yaml", (dir_ / "missing.yaml").string(), "no such");
}

TEST_F(HostileInput, GeneratedHostileUrdfsAndMeshesFailCleanly) {
  // A file beyond the size limit (sparse: costs no disk) is refused before it is read.
  const fs::path huge_urdf = write("huge.urdf", "<robot name=\"r\">");
  fs::resize_file(huge_urdf, 64ull << 20);
  expect_clean_failure({"inspect", huge_urdf.string(), "--q", kPandaQ}, huge_urdf.string(),
                       "more than the limit");
  const fs::path huge_mesh = write("huge.stl", "solid x\n");
  fs::resize_file(huge_mesh, 300ull << 20);  // over the 256 MiB limit
  expect_scenario_fails(scenario_with_mesh(huge_mesh.string()), huge_mesh.string(),
                        "more than the limit");

  // A binary STL with one triangle more than the limit of 10^6 (its triangles all zero: the
  // file is sparse and costs no disk); the count is refused before anything else is checked.
  {
    const fs::path many = write("many_triangles.stl", std::string(80, 'b'));
    {
      std::ofstream out(many, std::ios::binary | std::ios::app);
      const std::uint32_t count = 1000001;
      out.write(reinterpret_cast<const char*>(&count), 4);
    }
    fs::resize_file(many, 84 + 50ull * 1000001);
    expect_scenario_fails(scenario_with_mesh(many.string()), many.string(),
                          "triangles, more than the limit of 1000000");
  }

  // XML nested 100 000 elements deep.
  std::string deep = "<?xml version=\"1.0\"?><robot name=\"r\">";
  for (int i = 0; i < 100000; ++i)
    deep += "<a>";
  const fs::path deep_urdf = write("deep.urdf", deep + "</robot>");
  expect_clean_failure({"inspect", deep_urdf.string(), "--q", kPandaQ}, deep_urdf.string());
  expect_scenario_fails(scenario_with_urdf(deep_urdf.string()), deep_urdf.string());

  // A directory where a file is expected.
  const fs::path folder = dir_ / "folder.urdf";
  fs::create_directories(folder);
  expect_clean_failure({"inspect", folder.string(), "--q", kPandaQ}, folder.string());
}

}  // namespace
}  // namespace nsq::test
