// libFuzzer target: the URDF loader (core::load_urdf_string) on arbitrary bytes, with relative
// mesh paths resolving from assets/panda (the seeds' meshes). Every input must either load or
// fail with a ModelError; any other exception, a crash, a hang or a sanitizer report is a
// finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/urdf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    (void)nsq::core::load_urdf_string(xml, "fuzz.urdf", NSQ_SOURCE_DIR "/assets/panda");
  } catch (const nsq::core::ModelError&) {
    // The expected outcome for a malformed description.
  }
  return 0;
}
