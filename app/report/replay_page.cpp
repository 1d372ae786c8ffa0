#include "app/report/replay_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/sim/replay_log.hpp"
#include "app/sim/run.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Where the placeholder sits in the page template (app/viewer/src/page.html).
constexpr const char* kDataPlaceholder = "/*NSQ_REPLAY_DATA*/";
// The order modes are shown in when a folder does not say (nsq's own order).
const char* const kModeOrder[] = {"none", "unprojected", "projected", "full"};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReplayError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

json read_json(const fs::path& path) {
  try {
    return json::parse(read_text(path));
  } catch (const json::exception& error) {
    throw ReplayError(path.string() + ": not valid JSON: " + error.what());
  }
}

// A CSV file of numbers with a header row.
struct Table {
  fs::path file;
  std::map<std::string, size_t> columns;
  std::vector<std::vector<double>> rows;

  size_t column(const std::string& name) const {
    const auto found = columns.find(name);
    if (found == columns.end()) {
      throw ReplayError(file.string() + ": no column '" + name +
                        "' (written by an older nsq? re-run the scenario)");
    }
    return found->second;
  }
  double at(size_t row, const std::string& name) const { return rows[row][column(name)]; }
};

Table read_table(const fs::path& path) {
  Table table{path, {}, {}};
  std::istringstream in(read_text(path));
  std::string line, cell;
  if (!std::getline(in, line)) throw ReplayError(path.string() + ": empty, expected a header");
  std::istringstream header(line);
  while (std::getline(header, cell, ','))
    table.columns.emplace(cell, table.columns.size());
  for (long number = 2; std::getline(in, line); ++number) {
    std::vector<double> row;
    row.reserve(table.columns.size());
    const char* p = line.c_str();
    while (*p != '\0') {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p || (*end != ',' && *end != '\0')) {
        throw ReplayError(path.string() + ":" + std::to_string(number) + ": expected numbers");
      }
      p = *end == ',' ? end + 1 : end;
    }
    if (row.size() != table.columns.size()) {
      throw ReplayError(path.string() + ":" + std::to_string(number) + ": expected " +
                        std::to_string(table.columns.size()) + " values, got " +
                        std::to_string(row.size()));
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

// The run folders of DIR, each with its mode's name, in the order to show them.
std::vector<fs::path> find_runs(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw ReplayError(dir.string() + ": not a folder");
  std::vector<fs::path> runs;
  if (fs::exists(dir / "comparison.json")) {
    // Ordered: the modes in the order compare ran them.
    const nlohmann::ordered_json comparison =
        nlohmann::ordered_json::parse(read_text(dir / "comparison.json"), nullptr, false);
    if (comparison.is_discarded())
      throw ReplayError((dir / "comparison.json").string() + ": not valid JSON");
    if (!comparison.contains("modes") || !comparison["modes"].is_object()) {
      throw ReplayError((dir / "comparison.json").string() + ": expected a 'modes' object");
    }
    for (const auto& entry : comparison["modes"].items())
      runs.push_back(dir / entry.key());
  } else if (fs::exists(dir / "timeseries.csv")) {
    runs.push_back(dir);
  } else {
    for (const char* mode : kModeOrder) {
      if (fs::exists(dir / mode / "timeseries.csv")) runs.push_back(dir / mode);
    }
  }
  if (runs.empty()) {
    throw ReplayError(dir.string() +
                      ": no time series: expected timeseries.csv here or in MODE/ folders "
                      "(the output of nsq run or nsq compare)");
  }
  return runs;
}

// A run's files, checked: a time series with samples, and the replay log of this nsq.
struct RunFiles {
  json summary, geometry;
  Table series, poses;
};

RunFiles read_run(const fs::path& run) {
  for (const char* file : {"timeseries.csv", "summary.json"}) {
    if (!fs::exists(run / file))
      throw ReplayError((run / file).string() + ": missing (no time series in this folder)");
  }
  RunFiles files;
  files.summary = read_json(run / "summary.json");
  const std::string version = files.summary.value("nsq_version", std::string("unknown"));
  for (const char* file : {"poses.csv", "geometry.json"}) {
    if (!fs::exists(run / file)) {
      throw ReplayError((run / file).string() + ": missing: the run was written by nsq " + version +
                        ", which did not log the link and obstacle poses the replay needs; "
                        "re-run the scenario with this nsq");
    }
  }
  files.geometry = read_json(run / "geometry.json");
  if (files.geometry.value("replay_format", 0) != kReplayFormat) {
    throw ReplayError((run / "geometry.json").string() + ": replay_format " +
                      files.geometry.value("replay_format", json(nullptr)).dump() + ", expected " +
                      std::to_string(kReplayFormat) + "; re-run the scenario");
  }
  files.series = read_table(run / "timeseries.csv");
  files.poses = read_table(run / "poses.csv");
  if (files.series.rows.empty())
    throw ReplayError((run / "timeseries.csv").string() + ": no samples");
  if (files.poses.rows.size() != files.series.rows.size()) {
    throw ReplayError(
        (run / "poses.csv").string() + ": " + std::to_string(files.poses.rows.size()) +
        " samples, but timeseries.csv has " + std::to_string(files.series.rows.size()));
  }
  return files;
}

// The samples to embed: all of them, or max_frames spread evenly from the first to the last
// (the nearest sample to each of max_frames equally spaced times).
std::vector<size_t> frame_indices(size_t samples, int max_frames) {
  const size_t frames = std::min(samples, static_cast<size_t>(std::max(2, max_frames)));
  std::vector<size_t> indices(frames);
  for (size_t i = 0; i < frames; ++i) {
    indices[i] = frames == 1 ? 0
                             : static_cast<size_t>(std::llround(static_cast<double>(i) *
                                                                static_cast<double>(samples - 1) /
                                                                static_cast<double>(frames - 1)));
  }
  return indices;
}

// Rounded for drawing (the page does not measure): 1e-5 of the value's unit.
json number(double value) {
  if (!std::isfinite(value)) return nullptr;
  return std::round(value * 1e5) / 1e5;
}

// The values of `names` at the given rows, one after the other.
json columns(const Table& table, const std::vector<size_t>& rows,
             const std::vector<std::string>& names) {
  std::vector<size_t> index;
  for (const std::string& name : names)
    index.push_back(table.column(name));
  json out = json::array();
  for (size_t row : rows)
    for (size_t c : index)
      out.push_back(number(table.rows[row][c]));
  return out;
}

std::vector<std::string> with_suffixes(const std::string& prefix,
                                       std::initializer_list<const char*> suffixes) {
  std::vector<std::string> names;
  for (const char* suffix : suffixes)
    names.push_back(prefix + "." + suffix);
  return names;
}

std::vector<std::string> pose_columns(const std::string& prefix) {
  return with_suffixes(prefix, {"x", "y", "z", "qx", "qy", "qz", "qw"});
}

std::vector<std::string> point_columns(const std::string& prefix) {
  return with_suffixes(prefix, {"x", "y", "z"});
}

// The per-frame body poses: links then obstacles, as geometry.json lists them.
json body_tracks(const RunFiles& run, const std::vector<size_t>& rows) {
  std::vector<std::string> links, obstacles;
  for (const json& link : run.geometry["links"]) {
    for (const std::string& name : pose_columns("link." + link["name"].get<std::string>()))
      links.push_back(name);
  }
  for (const json& obstacle : run.geometry["obstacles"]) {
    for (const std::string& name : pose_columns("obstacle." + obstacle["name"].get<std::string>()))
      obstacles.push_back(name);
  }
  return {{"links", columns(run.poses, rows, links)},
          {"obstacles", columns(run.poses, rows, obstacles)}};
}

// Everything the page draws of one run, frame by frame (flat arrays, row-major per frame).
json run_tracks(const RunFiles& run, const std::vector<size_t>& rows) {
  const Table& s = run.series;
  const Table& p = run.poses;
  json tracks = body_tracks(run, rows);
  tracks["t"] = columns(s, rows, {"t"});
  tracks["clearance"] = columns(s, rows, {"clearance"});
  tracks["raw_force"] = columns(s, rows, {"raw_fx", "raw_fy", "raw_fz"});
  tracks["applied_force"] = columns(s, rows, {"applied_fx", "applied_fy", "applied_fz"});
  tracks["quality"] = columns(s, rows, {"quality"});
  tracks["angle_deg"] = columns(s, rows, {"angle_deg"});
  tracks["ee"] = columns(p, rows, point_columns("ee"));
  tracks["target"] = columns(p, rows, point_columns("target"));
  tracks["nearest_obstacle"] = columns(p, rows, {"nearest_obstacle"});
  tracks["control_link"] = columns(p, rows, {"control_link"});
  tracks["control_point"] = columns(p, rows, point_columns("control_point"));
  tracks["obstacle_point"] = columns(p, rows, point_columns("obstacle_point"));
  tracks["rank"] = columns(p, rows, {"rank"});
  tracks["sigma"] = columns(p, rows, {"sigma1", "sigma2", "sigma3"});
  std::vector<std::string> axes, contacts;
  for (const char* axis : {"axis1", "axis2", "axis3"}) {
    for (const std::string& name : point_columns(axis))
      axes.push_back(name);
  }
  for (int c = 1; c <= kReplayContactPoints; ++c) {
    for (const std::string& name : point_columns("contact" + std::to_string(c)))
      contacts.push_back(name);
  }
  tracks["axes"] = columns(p, rows, axes);
  tracks["contacts"] = columns(p, rows, {"contacts"});
  tracks["contact_points"] = columns(p, rows, contacts);
  return tracks;
}

// The figures shown beside the replay (README "Metrics").
json summary_figures(const json& summary) {
  json figures = json::object();
  for (const char* key :
       {"min_clearance_m", "time_in_zone_s", "peak_force_N", "force_impulse_Ns",
        "ee_pos_drift_max_m", "ee_rot_drift_max_rad", "contact_steps", "saturated_steps",
        "min_quality", "avoidance_start_angle_deg", "first_contact_link", "duration_s"}) {
    figures[key] = summary.value(key, json(nullptr));
  }
  return figures;
}

fs::path template_path(const ReplayOptions& options) {
  if (!options.page_template.empty()) return options.page_template;
  if (const char* env = std::getenv("NSQ_VIEWER_TEMPLATE")) return env;
#ifdef NSQ_VIEWER_TEMPLATE
  return NSQ_VIEWER_TEMPLATE;
#else
  throw ReplayError(
      "the replay page was not built with this nsq: it needs node and npm when nsq is "
      "configured, with NSQ_BUILD_VIEWER=ON (Debian: apt-get install nodejs npm; then configure "
      "again and build the target nsq_viewer), or NSQ_VIEWER_TEMPLATE naming a built "
      "replay_template.html");
#endif
}

std::string page_template(const ReplayOptions& options) {
  const fs::path path = template_path(options);
  if (!fs::exists(path)) {
    throw ReplayError(path.string() +
                      ": the replay page template is missing: build it with "
                      "`cmake --build BUILD --target nsq_viewer` (needs node and npm)");
  }
  return read_text(path);
}

// The page's data: scenario, decimation, geometry and every run's tracks.
json page_data(const std::vector<fs::path>& runs, const ReplayOptions& options,
               ReplayResult& result) {
  json data;
  data["replay_format"] = kReplayFormat;
  data["runs"] = json::array();
  for (const fs::path& run : runs) {
    const RunFiles files = read_run(run);
    const size_t samples = files.series.rows.size();
    const std::vector<size_t> rows = frame_indices(samples, options.max_frames);
    if (data["runs"].empty()) {
      data["scenario"] = files.summary.value("scenario", run.filename().string());
      data["scenario_file"] = files.summary.value("scenario_file", std::string());
      data["nsq_version"] = files.summary.value("nsq_version", std::string());
      data["geometry"] = files.geometry;
    }
    const std::string mode = files.summary.value("mode", run.filename().string());
    data["runs"].push_back({{"mode", mode},
                            {"summary", summary_figures(files.summary)},
                            {"samples", samples},
                            {"frames", rows.size()},
                            {"tracks", run_tracks(files, rows)}});
    result.modes.push_back(mode);
    result.samples = std::max<long>(result.samples, static_cast<long>(samples));
    result.frames = std::max(result.frames, static_cast<int>(rows.size()));
  }
  data["max_frames"] = options.max_frames;
  return data;
}

}  // namespace

ReplayResult write_replay(const fs::path& dir, const ReplayOptions& options) {
  ReplayResult result;
  const json data = page_data(find_runs(dir), options, result);
  std::string page = page_template(options);
  const size_t at = page.find(kDataPlaceholder);
  if (at == std::string::npos) {
    throw ReplayError(template_path(options).string() + ": no " + kDataPlaceholder +
                      " placeholder: not a replay page template");
  }
  // '<' escaped so that no string in the data can close the script element it sits in.
  std::string text = data.dump();
  std::string escaped;
  escaped.reserve(text.size());
  for (char c : text)
    escaped += c == '<' ? std::string("\\u003c") : std::string(1, c);
  page.replace(at, std::string(kDataPlaceholder).size(), escaped);
  result.file = options.out.empty() ? dir / "replay.html" : options.out;
  if (result.file.has_parent_path()) fs::create_directories(result.file.parent_path());
  write_file_atomically(result.file, page);
  result.bytes = fs::file_size(result.file);
  return result;
}

}  // namespace nsq::app
