#include "app/files/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace nsq::app::yaml {

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string read_small_file(const std::filesystem::path& path, const std::string& kind,
                            std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  const std::string file = path.string();
  std::error_code error;
  if (!fs::exists(path, error)) throw ScenarioError(file + ": no such " + kind + " file");
  if (!fs::is_regular_file(path, error)) throw ScenarioError(file + ": not a regular file");
  if (fs::file_size(path, error) > max_bytes) {
    throw ScenarioError(file + ": larger than " + std::to_string(max_bytes) + " bytes; a " + kind +
                        " file is expected to be small");
  }
  std::ifstream stream(path, std::ios::binary);
  std::stringstream buffer;
  buffer << stream.rdbuf();
  return buffer.str();
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar: {
      constexpr size_t kShown = 60;  // a long value is cut in the message
      const std::string& text = node.Scalar();
      return "'" + (text.size() > kShown ? text.substr(0, kShown) + "...'" : text + "'");
    }
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

namespace {

// Walks the node graph with an alias-expanded value count and a depth cut-off, so that an alias
// bomb ("billion laughs") or a self-referencing anchor ends the walk instead of hanging it.
struct DepthWalk {
  long visited = 0;
  long max_values = 0;
  int max_depth = 0;
  bool too_many = false;

  int depth(const YAML::Node& node, int level) {
    if (too_many || ++visited > max_values) {
      too_many = true;
      return 0;
    }
    if (!node.IsMap() && !node.IsSequence()) return 0;
    if (level >= max_depth) return 1;  // deep enough to fail; stop descending
    int deepest = 0;
    for (const auto& item : node) {
      deepest = std::max(deepest, depth(node.IsMap() ? item.second : item, level + 1));
      if (too_many) break;
    }
    return deepest + 1;
  }
};

}  // namespace

int depth_of(const YAML::Node& node, int max_depth, long max_values) {
  DepthWalk walk;
  walk.max_values = max_values;
  walk.max_depth = max_depth;
  const int depth = walk.depth(node, 0);
  return walk.too_many ? -1 : depth;
}

TextNesting text_nesting(const std::string& content) {
  TextNesting result;
  int flow = 0;
  char quote = 0;          // the open quote, or 0
  bool line_start = true;  // still in the line's indentation and "- " indicators
  int line_level = 0;      // indentation columns plus indicators of this line
  int line = 1;
  char previous = '\n';  // the last character that is not a space, or '\n'
  for (size_t i = 0; i < content.size(); ++i) {
    const char c = content[i];
    if (c == '\n') {
      ++line;
      line_start = true;
      line_level = 0;
      previous = '\n';
      continue;
    }
    if (quote != 0) {
      if (quote == '"' && c == '\\') {
        ++i;  // an escaped character
      } else if (c == quote) {
        if (quote == '\'' && i + 1 < content.size() && content[i + 1] == '\'') {
          ++i;  // '' inside single quotes
        } else {
          quote = 0;
        }
      }
      continue;
    }
    if (line_start) {
      const bool indicator =
          (c == '-' || c == '?') && (i + 1 == content.size() || content[i + 1] == ' ' ||
                                     content[i + 1] == '\n' || content[i + 1] == '\r');
      if (c == ' ' || c == '\t' || indicator) {
        ++line_level;
        if (flow + line_level > result.levels) {
          result.levels = flow + line_level;
          result.line = line;
        }
        if (c == ' ' || c == '\t') continue;
      } else {
        line_start = false;
      }
    }
    if (c == '#' &&
        (previous == '\n' || i == 0 || content[i - 1] == ' ' || content[i - 1] == '\t')) {
      while (i + 1 < content.size() && content[i + 1] != '\n')
        ++i;  // a comment runs to the end of the line
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    // Quotes and brackets open only where a value starts, not inside a plain scalar (a[b).
    const bool value_starts = previous == '\n' || previous == ':' || previous == '-' ||
                              previous == ',' || previous == '[' || previous == '{' ||
                              previous == '?';
    if ((c == '"' || c == '\'') && value_starts) {
      quote = c;
    } else if ((c == '[' || c == '{') && value_starts) {
      ++flow;
      if (flow + line_level > result.levels) {
        result.levels = flow + line_level;
        result.line = line;
      }
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    }
    previous = c;
  }
  return result;
}

YAML::Node parse_document(const std::string& content, const std::string& file, int max_depth) {
  // yaml-cpp parses recursively: bound the nesting on the text first, so that a deep document
  // fails with a message instead of overflowing the stack.
  const TextNesting nesting = text_nesting(content);
  if (nesting.levels > kTextNestingFactor * max_depth) {
    throw ScenarioError(file + ":" + std::to_string(nesting.line) +
                        ": (document): nested or indented deeper than " +
                        std::to_string(kTextNestingFactor * max_depth) +
                        " levels (brackets, indentation columns and list dashes)");
  }
  YAML::Node root;
  try {
    root = YAML::Load(content);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  const int depth = depth_of(root, max_depth + 1, kMaxValues);
  if (depth < 0) {
    throw ScenarioError(file + ":1: (document): more than " + std::to_string(kMaxValues) +
                        " values once aliases are expanded");
  }
  if (depth > max_depth) {
    throw ScenarioError(file + ":1: (document): nested deeper than " + std::to_string(max_depth) +
                        " levels");
  }
  return root;
}

MapReader::MapReader(const std::string& file, const YAML::Node& node, std::string path)
    : file_(file), node_(node), path_(std::move(path)) {
  if (!node.IsMap()) fail(node, "", "expected a mapping of keys, got " + describe(node));
  std::set<std::string> seen;
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (!seen.insert(key).second) fail(item.first, key, "duplicate key");
    keys_[key] = item.first.Mark().line;
  }
}

void MapReader::fail(const YAML::Node& at, const std::string& key, const std::string& what) const {
  // A node without a position (an empty document) is reported at line 1.
  const int line = std::max(1, at.Mark().line >= 0 ? at.Mark().line + 1 : node_.Mark().line + 1);
  throw ScenarioError(file_ + ":" + std::to_string(line) + ": " + qualified(key) + ": " + what);
}

void MapReader::fail_at_key(const std::string& key, const std::string& what) const {
  throw ScenarioError(file_ + ":" + std::to_string(line_of(key)) + ": " + qualified(key) + ": " +
                      what);
}

std::string MapReader::qualified(const std::string& key) const {
  if (key.empty()) return path_.empty() ? "(document)" : path_;
  return path_.empty() ? key : path_ + "." + key;
}

int MapReader::line_of(const std::string& key) const {
  auto it = keys_.find(key);
  return std::max(1, (it != keys_.end() ? it->second : node_.Mark().line) + 1);
}

YAML::Node MapReader::take(const std::string& key) {
  used_.insert(key);
  return has(key) ? node_[key] : YAML::Node(YAML::NodeType::Undefined);
}

double MapReader::number(const std::string& key, double fallback,
                         const std::function<bool(double)>& valid, const std::string& expected) {
  const YAML::Node value = take(key);
  if (!value.IsDefined()) return fallback;
  return number_of(value, key, valid, expected);
}

double MapReader::number_of(const YAML::Node& value, const std::string& key,
                            const std::function<bool(double)>& valid,
                            const std::string& expected) const {
  double x = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, x) || !std::isfinite(x)) {
    fail(value, key, "expected a finite number, got " + describe(value));
  }
  if (valid && !valid(x)) fail(value, key, "expected " + expected + ", got " + value.Scalar());
  return x;
}

bool MapReader::boolean(const std::string& key, bool fallback) {
  const YAML::Node value = take(key);
  if (!value.IsDefined()) return fallback;
  bool b = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, b)) {
    fail(value, key, "expected true or false, got " + describe(value));
  }
  return b;
}

std::string MapReader::text(const std::string& key, const std::string& fallback) {
  const YAML::Node value = take(key);
  if (!value.IsDefined()) return fallback;
  if (!value.IsScalar()) fail(value, key, "expected a string, got " + describe(value));
  return value.Scalar();
}

std::string MapReader::choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& allowed) {
  const YAML::Node value = take(key);
  if (!value.IsDefined()) return fallback;
  return choice_of(value, key, allowed);
}

std::string MapReader::choice_of(const YAML::Node& value, const std::string& key,
                                 const std::vector<std::string>& allowed) const {
  std::string list;
  for (const std::string& a : allowed)
    list += (list.empty() ? "" : ", ") + a;
  if (!value.IsScalar()) fail(value, key, "expected one of " + list + ", got " + describe(value));
  for (const std::string& a : allowed) {
    if (value.Scalar() == a) return a;
  }
  fail(value, key, "expected one of " + list + ", got '" + value.Scalar() + "'");
}

Eigen::VectorXd MapReader::vector_of(const YAML::Node& value, const std::string& key, int size,
                                     const std::function<bool(double)>& valid,
                                     const std::string& expected) const {
  const std::string count = size < 0 ? "numbers" : std::to_string(size) + " numbers";
  if (!value.IsSequence())
    fail(value, key, "expected a list of " + count + ", got " + describe(value));
  if ((size >= 0 && static_cast<int>(value.size()) != size) || value.size() == 0) {
    fail(value, key,
         "expected a list of " + count + ", got " + std::to_string(value.size()) + " items");
  }
  Eigen::VectorXd v(value.size());
  for (size_t i = 0; i < value.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = number_of(value[i], key, valid, expected);
  }
  return v;
}

Eigen::Vector3d MapReader::vector3(const std::string& key, const Eigen::Vector3d& fallback) {
  const YAML::Node value = take(key);
  if (!value.IsDefined()) return fallback;
  return vector_of(value, key, 3);
}

std::vector<AvoidanceMode> MapReader::mode_list(const YAML::Node& value,
                                                const std::string& key) const {
  if (!value.IsSequence() || value.size() == 0) {
    fail(value, key, "expected a non-empty list of modes, got " + describe(value));
  }
  std::vector<AvoidanceMode> modes;
  for (const YAML::Node& m : value) {
    const AvoidanceMode mode = *core::parse_avoidance_mode(
        choice_of(m, key, {"none", "unprojected", "projected", "full"}));
    if (std::find(modes.begin(), modes.end(), mode) != modes.end()) {
      fail(m, key, std::string("duplicate mode ") + core::mode_name(mode));
    }
    modes.push_back(mode);
  }
  return modes;
}

void MapReader::finish() const {
  for (const auto& item : node_) {
    const std::string key = item.first.Scalar();
    if (used_.count(key) == 0) {
      std::string allowed;
      for (const std::string& u : used_)
        allowed += (allowed.empty() ? "" : ", ") + u;
      fail(item.first, key, "unknown key (expected one of: " + allowed + ")");
    }
  }
}

}  // namespace nsq::app::yaml
