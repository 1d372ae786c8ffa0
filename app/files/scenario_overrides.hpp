#pragma once
// Overrides of a scenario's keys, applied to the document before the reader validates it, so
// that an overridden value is checked as if the file held it (`nsq run --set KEY=VALUE`, the
// Python module's `load_scenario(path, overrides)`).

#include <filesystem>
#include <string>
#include <vector>

#include "app/files/file_loaders.hpp"
#include "app/files/scenario.hpp"

namespace YAML {
class Node;
}

namespace nsq::app {

/// One override: a key path and a YAML value. The path's parts are separated by dots; a part
/// of digits indexes a list (`obstacles.0.motion.velocity`). Mappings missing on the way are
/// created; a list index must exist.
struct ScenarioOverride {
  std::string key;    ///< e.g. "simulation.duration"
  std::string value;  ///< YAML text, e.g. "2.5", "[0, -0.05, 0]", "kinematic"
};

/// Parses `KEY=VALUE`; throws ScenarioError naming the text otherwise.
ScenarioOverride parse_override(const std::string& text);

/// Sets every override in `root` (the scenario document of `file`, a mapping), in order.
/// Throws ScenarioError `FILE: override 'KEY': what` for an empty key or part, a value that is
/// not YAML, a part that indexes a list out of its range or descends into a scalar.
void apply_overrides(YAML::Node& root, const std::vector<ScenarioOverride>& overrides,
                     const std::string& file);

/// The text appended to the file's bytes for the content hash: one line `KEY=VALUE` per
/// override (empty without overrides, so that the hash is the file's).
std::string overrides_text(const std::vector<ScenarioOverride>& overrides);

/// load_scenario with `overrides` applied to the file's document before it is read; the
/// content hash is FNV-1a of the file's bytes followed by overrides_text(overrides).
Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<ScenarioOverride>& overrides,
                       const FileLoaders& files = {});

}  // namespace nsq::app
