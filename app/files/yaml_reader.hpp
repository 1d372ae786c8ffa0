#pragma once
// Strict reading of YAML mappings for the tool's input files (scenarios, sweeps): every key
// must be known and used once, every value is checked for type and range, and every error
// reads `FILE:LINE: path.key: what was expected (got ...)`. Internal to app/ (yaml-cpp types).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"  // ScenarioError

namespace nsq::app::yaml {

/// FNV-1a 64 of `bytes`, as 16 hex digits.
std::string fnv1a_hex(const std::string& bytes);

/// "nothing", "'scalar'", "a list", "a mapping": what a value is, for error messages.
std::string describe(const YAML::Node& node);

/// The bytes of a small input file; `kind` names it in errors ("scenario", "sweep"): a missing
/// file, not a regular file, or one larger than `max_bytes` is a ScenarioError naming the file.
std::string read_small_file(const std::filesystem::path& path, const std::string& kind,
                            std::uintmax_t max_bytes);

/// Values (scalars, lists, mappings) a document may hold, counted with aliases expanded.
constexpr long kMaxValues = 200000;
/// The text-level nesting bound is this many times the document's `max_depth`: indentation
/// columns count as levels there, so the bound is looser than the parsed depth.
constexpr int kTextNestingFactor = 8;

/// Nesting levels of a document (a scalar is 0), counting at most `max_depth` levels; −1 when
/// the walk meets more than `max_values` values (aliases expanded: an alias bomb, a cycle).
int depth_of(const YAML::Node& node, int max_depth, long max_values);

/// An upper bound on a YAML text's nesting, found without parsing it: on each line, the
/// indentation columns and leading "- "/"? " indicators plus the open flow brackets ([ {)
/// outside quotes and comments. `line` (1-based) is where the bound is reached.
struct TextNesting {
  int levels = 0;
  int line = 1;
};
TextNesting text_nesting(const std::string& content);

/// Parses `content` (the text of `file`), failing with `FILE:LINE: ...` messages when its text
/// nests deeper than kTextNestingFactor · `max_depth` (checked before yaml-cpp, which recurses,
/// sees it), when it is not valid YAML, when it holds more than kMaxValues values with aliases
/// expanded, or when it is nested deeper than `max_depth` levels.
YAML::Node parse_document(const std::string& content, const std::string& file, int max_depth);

/// Reads one YAML mapping strictly: every key must be consumed, and each value is checked for
/// type and range. Errors are ScenarioErrors `FILE:LINE: path.key: what was expected (got ...)`.
class MapReader {
 public:
  /// `path` is the mapping's key path in the document ("" at the top level).
  MapReader(const std::string& file, const YAML::Node& node, std::string path);

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& what) const;
  /// Fails at the line of `key`, or of the mapping when the key is absent.
  [[noreturn]] void fail_at_key(const std::string& key, const std::string& what) const;

  /// `path.key`, or the path alone for an empty key.
  std::string qualified(const std::string& key) const;
  bool has(const std::string& key) const { return keys_.count(key) > 0; }
  /// Line (1-based) of `key`, or of the mapping when absent.
  int line_of(const std::string& key) const;

  /// The value under `key`, marked as used; an undefined node when absent.
  YAML::Node take(const std::string& key);

  double number(const std::string& key, double fallback,
                const std::function<bool(double)>& valid = nullptr,
                const std::string& expected = "");
  double number_of(const YAML::Node& value, const std::string& key,
                   const std::function<bool(double)>& valid, const std::string& expected) const;
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback,
                     const std::vector<std::string>& allowed);
  std::string choice_of(const YAML::Node& value, const std::string& key,
                        const std::vector<std::string>& allowed) const;
  /// A list of `size` numbers (size < 0: any length ≥ 1).
  Eigen::VectorXd vector_of(const YAML::Node& value, const std::string& key, int size,
                            const std::function<bool(double)>& valid = nullptr,
                            const std::string& expected = "") const;
  Eigen::Vector3d vector3(const std::string& key, const Eigen::Vector3d& fallback);
  /// A non-empty list of avoidance mode names, none repeated.
  std::vector<AvoidanceMode> mode_list(const YAML::Node& value, const std::string& key) const;

  /// Rejects keys that were never taken, naming the allowed ones.
  void finish() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }

 private:
  std::string file_;
  YAML::Node node_;
  std::string path_;
  std::map<std::string, int> keys_;
  std::set<std::string> used_;
};

}  // namespace nsq::app::yaml
