// libFuzzer target: the scenario reader (app::load_scenario) on arbitrary bytes. The input is
// written as `scenarios/approaches/input.yaml` under a private folder whose `assets` links to
// the repository's, so that the seeds' relative paths (../../assets/...) resolve. Every input
// must either load or fail with a ScenarioError; any other exception, a crash, a hang or a
// sanitizer report is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/files/scenario.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& input_file() {
  static const fs::path file = [] {
    const fs::path root =
        fs::temp_directory_path() / ("nsq_fuzz_scenario_" + std::to_string(::getpid()));
    fs::create_directories(root / "scenarios" / "approaches");
    std::error_code error;
    fs::create_directory_symlink(fs::path(NSQ_SOURCE_DIR) / "assets", root / "assets", error);
    return root / "scenarios" / "approaches" / "input.yaml";
  }();
  return file;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  {
    std::ofstream out(input_file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    (void)nsq::app::load_scenario(input_file());
  } catch (const nsq::app::ScenarioError&) {
    // The expected outcome for a malformed file.
  }
  return 0;
}
