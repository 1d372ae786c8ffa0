#include "app/report/summary_table.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>

namespace nsq::app {
namespace {

// Measurements of the machine, not of the run: left out of the table so that it is
// reproducible byte for byte (they stay in each run's summary.json).
const std::set<std::string>& wall_clock_keys() {
  static const std::set<std::string> keys = {"wall_time_s", "realtime_factor"};
  return keys;
}

std::string json_cell(const nlohmann::ordered_json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

// Depth-first over nested objects: `parent.child` keys, leaves as cells.
void flatten(const nlohmann::ordered_json& doc, const std::string& prefix,
             std::vector<std::string>* keys, std::vector<std::string>* cells) {
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    if (prefix.empty() && wall_clock_keys().count(it.key()) > 0) continue;
    const std::string key = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it.value().is_object()) {
      flatten(it.value(), key, keys, cells);
    } else {
      if (keys != nullptr) keys->push_back(key);
      if (cells != nullptr) cells->push_back(json_cell(it.value()));
    }
  }
}

std::string quoted(const std::string& cell) {
  if (cell.find_first_of(",\"\r\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// summary.json's `reflex` is null or an object; a table has the same columns either way.
nlohmann::ordered_json table_view(nlohmann::ordered_json doc) {
  if (doc["reflex"].is_null()) {
    doc["reflex"] = {{"limit", nullptr},
                     {"joint", nullptr},
                     {"time_s", nullptr},
                     {"value", nullptr},
                     {"bound", nullptr}};
  }
  return doc;
}

}  // namespace

int SummaryTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

const std::string& SummaryTable::cell(size_t row, const std::string& name) const {
  static const std::string empty;
  const int c = column(name);
  if (c < 0 || row >= rows.size() || static_cast<size_t>(c) >= rows[row].size()) return empty;
  return rows[row][static_cast<size_t>(c)];
}

std::vector<std::string> summary_columns() {
  std::vector<std::string> keys;
  flatten(table_view(summary_json(RunSummary{}, Scenario{})), "", &keys, nullptr);
  return keys;
}

std::vector<std::string> summary_cells(const RunSummary& summary, const Scenario& scenario) {
  std::vector<std::string> cells;
  flatten(table_view(summary_json(summary, scenario)), "", nullptr, &cells);
  return cells;
}

std::string to_csv(const SummaryTable& table) {
  std::string out;
  const auto line = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) out += ',';
      out += quoted(cells[i]);
    }
    out += '\n';
  };
  line(table.columns);
  for (const auto& row : table.rows)
    line(row);
  return out;
}

SummaryTable parse_csv(const std::string& text, const std::string& file) {
  std::vector<std::vector<std::string>> records;
  std::vector<std::string> record;
  std::string cell;
  bool in_quotes = false, cell_started = false;
  int line = 1, record_line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
      continue;
    }
    if (c == '"' && !cell_started) {
      in_quotes = cell_started = true;
    } else if (c == ',') {
      record.push_back(std::move(cell));
      cell.clear();
      cell_started = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      record.push_back(std::move(cell));
      cell.clear();
      cell_started = false;
      records.push_back(std::move(record));
      record.clear();
      record_line = ++line;
    } else {
      cell += c;
      cell_started = true;
    }
  }
  if (in_quotes) {
    throw std::runtime_error(file + ":" + std::to_string(record_line) + ": unterminated quote");
  }
  if (cell_started || !record.empty()) {
    record.push_back(std::move(cell));
    records.push_back(std::move(record));
  }
  if (records.empty()) throw std::runtime_error(file + ": empty, expected a header line");
  SummaryTable table;
  table.columns = std::move(records.front());
  for (size_t r = 1; r < records.size(); ++r) {
    if (records[r].size() != table.columns.size()) {
      throw std::runtime_error(file + ": row " + std::to_string(r) + " has " +
                               std::to_string(records[r].size()) + " cells, the header " +
                               std::to_string(table.columns.size()));
    }
    table.rows.push_back(std::move(records[r]));
  }
  return table;
}

std::optional<double> cell_number(const std::string& cell) {
  if (cell.empty()) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size()) return std::nullopt;
  return x;
}

std::string readable_table(const SummaryTable& table) {
  struct Column {
    const char* title;
    std::string key;
    double scale;
    const char* format;
  };
  const std::vector<Column> metrics = {
      {"min clear [mm]", "min_clearance_m", 1e3, "%.2f"},
      {"peak F [N]", "peak_force_N", 1.0, "%.3f"},
      {"impulse [N s]", "force_impulse_Ns", 1.0, "%.4f"},
      {"ee drift [mm]", "ee_pos_drift_max_m", 1e3, "%.4f"},
      {"contacts", "contact_steps", 1.0, "%.0f"},
      {"angle [deg]", "avoidance_start_angle_deg", 1.0, "%.1f"},
  };
  size_t name_width = 8;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    name_width = std::max(name_width, table.cell(r, "scenario").size());
  }
  std::string out;
  char text[256];
  std::snprintf(text, sizeof text, "%-*s  %-11s  %-7s", static_cast<int>(name_width), "scenario",
                "mode", "status");
  out += text;
  for (const Column& m : metrics) {
    std::snprintf(text, sizeof text, "  %14s", m.title);
    out += text;
  }
  out += "\n";
  for (size_t r = 0; r < table.rows.size(); ++r) {
    std::snprintf(text, sizeof text, "%-*s  %-11s  %-7s", static_cast<int>(name_width),
                  table.cell(r, "scenario").c_str(), table.cell(r, "mode").c_str(),
                  table.cell(r, "status").c_str());
    out += text;
    for (const Column& m : metrics) {
      const std::optional<double> x = cell_number(table.cell(r, m.key));
      std::string value = "-";
      if (x) {
        std::snprintf(text, sizeof text, m.format, m.scale * *x);
        value = text;
      }
      std::snprintf(text, sizeof text, "  %14s", value.c_str());
      out += text;
    }
    out += "\n";
  }
  return out;
}

}  // namespace nsq::app
