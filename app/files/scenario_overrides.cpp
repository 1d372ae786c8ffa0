#include "app/files/scenario_overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace nsq::app {
namespace {

[[noreturn]] void fail(const std::string& file, const ScenarioOverride& o,
                       const std::string& what) {
  throw ScenarioError(file + ": override '" + o.key + "': " + what);
}

std::vector<std::string> key_parts(const std::string& file, const ScenarioOverride& o) {
  std::vector<std::string> parts;
  std::stringstream stream(o.key);
  std::string part;
  while (std::getline(stream, part, '.'))
    parts.push_back(part);
  if (o.key.empty() || o.key.back() == '.') parts.push_back("");
  for (const std::string& p : parts)
    if (p.empty()) fail(file, o, "expected a key path like simulation.duration (empty part)");
  return parts;
}

bool is_index(const std::string& part) {
  return std::all_of(part.begin(), part.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}

// The list entry `part` of `list`: an index within its length.
size_t list_index(const YAML::Node& list, const std::string& part, const std::string& file,
                  const ScenarioOverride& o) {
  if (!is_index(part) || part.size() > 6 || std::stoul(part) >= list.size()) {
    fail(file, o,
         "'" + part + "' is not an index of the list there (0 to " +
             std::to_string(static_cast<long>(list.size()) - 1) + ")");
  }
  return std::stoul(part);
}

YAML::Node parse_value(const std::string& file, const ScenarioOverride& o) {
  try {
    return YAML::Load(o.value);
  } catch (const YAML::Exception& error) {
    fail(file, o, "'" + o.value + "' is not a YAML value: " + error.msg);
  }
}

}  // namespace

ScenarioOverride parse_override(const std::string& text) {
  const size_t equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ScenarioError("override: expected KEY=VALUE (e.g. simulation.duration=2), got '" + text +
                        "'");
  }
  return {text.substr(0, equals), text.substr(equals + 1)};
}

void apply_overrides(YAML::Node& root, const std::vector<ScenarioOverride>& overrides,
                     const std::string& file) {
  for (const ScenarioOverride& o : overrides) {
    const std::vector<std::string> parts = key_parts(file, o);
    const YAML::Node value = parse_value(file, o);
    YAML::Node node = root;  // rebound with reset(): assignment would overwrite the node
    for (size_t i = 0; i < parts.size(); ++i) {
      const bool last = i + 1 == parts.size();
      if (node.IsSequence()) {
        const size_t index = list_index(node, parts[i], file, o);
        if (last) {
          node[index] = value;
        } else {
          YAML::Node next = node[index];
          node.reset(next);
        }
        continue;
      }
      if (!node.IsMap() && !node.IsNull()) {
        fail(file, o, "'" + parts[i] + "' descends into a value that is not a mapping or list");
      }
      if (last) {
        node[parts[i]] = value;
      } else {
        if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
        YAML::Node next = node[parts[i]];
        node.reset(next);
      }
    }
  }
}

std::string overrides_text(const std::vector<ScenarioOverride>& overrides) {
  std::string text;
  for (const ScenarioOverride& o : overrides)
    text += o.key + "=" + o.value + "\n";
  return text;
}

}  // namespace nsq::app
