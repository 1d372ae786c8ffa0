// libFuzzer target: the sweep reader (app::parse_sweep) on arbitrary text, as if the text were
// scenarios/sweeps/fuzz_input.yaml (the seeds name their base scenarios beside it), then the
// variant expansion: sweep_points for a sweep of at most kMaxExpanded variants (the reader
// admits 100 000, which would cost seconds an input here) and sweep_variant for the first
// kMaxVariants of them. Files are loaded once per process (RememberedFiles). Every input must
// load or fail with a ScenarioError; any other exception, a crash, a hang or a sanitizer
// report is a finding.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/files/file_loaders.hpp"
#include "remembered_files.hpp"

namespace {

constexpr size_t kMaxExpanded = 4096;
constexpr size_t kMaxVariants = 8;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static nsq::fuzz::RememberedFiles remembered;
  static const nsq::app::FileLoaders files = remembered.loaders();
  const std::string text(reinterpret_cast<const char*>(data), size);
  nsq::app::Sweep sweep;
  try {
    sweep = nsq::app::parse_sweep(text, NSQ_SOURCE_DIR "/scenarios/sweeps/fuzz_input.yaml", files);
  } catch (const nsq::app::ScenarioError&) {
    return 0;  // the expected outcome for a malformed file
  }
  if (nsq::app::sweep_size(sweep) > kMaxExpanded) return 0;
  const auto points = nsq::app::sweep_points(sweep);
  if (points.size() != nsq::app::sweep_size(sweep)) __builtin_trap();
  for (size_t i = 0; i < std::min(points.size(), kMaxVariants); ++i) {
    (void)nsq::app::sweep_variant(sweep, points[i], i, files);
  }
  return 0;
}
