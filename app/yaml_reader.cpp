#include "app/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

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

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

int depth_of(const YAML::Node& node) {
  int deepest = 0;
  if (node.IsMap()) {
    for (const auto& item : node)
      deepest = std::max(deepest, depth_of(item.second));
  } else if (node.IsSequence()) {
    for (const auto& item : node)
      deepest = std::max(deepest, depth_of(item));
  } else {
    return 0;
  }
  return deepest + 1;
}

YAML::Node parse_document(const std::string& content, const std::string& file, int max_depth) {
  YAML::Node root;
  try {
    root = YAML::Load(content);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  if (depth_of(root) > max_depth) {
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
  const int line = at.Mark().line >= 0 ? at.Mark().line + 1 : node_.Mark().line + 1;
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
  return (it != keys_.end() ? it->second : node_.Mark().line) + 1;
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
