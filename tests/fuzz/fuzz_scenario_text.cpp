// libFuzzer target: the scenario reader (app::parse_scenario) on arbitrary text, as if the
// text were the file scenarios/approaches/fuzz_input.yaml (so that the seeds' relative paths,
// ../../assets/..., resolve). Every check of the reader runs: the YAML limits, each key's type
// and range, the robot's joints and links, the obstacles, the expect blocks. The files the
// text names are loaded once per process (RememberedFiles), not once per input. Every input
// must load or fail with a ScenarioError; any other exception, a crash, a hang or a sanitizer
// report is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "app/files/file_loaders.hpp"
#include "remembered_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static nsq::fuzz::RememberedFiles remembered;
  static const nsq::app::FileLoaders files = remembered.loaders();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)nsq::app::parse_scenario(text, NSQ_SOURCE_DIR "/scenarios/approaches/fuzz_input.yaml",
                                   files);
  } catch (const nsq::app::ScenarioError&) {
    // The expected outcome for a malformed file.
  }
  return 0;
}
