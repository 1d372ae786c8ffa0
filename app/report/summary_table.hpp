#pragma once
// A table of run summaries, one row per run: the batch's and sweep's summary.csv. Columns are
// the summary.json keys (nested ones flattened as `parameters.dt`), without the wall-clock
// ones, so that the file is the same bytes whichever machine, job count or shard produced it.

#include <optional>
#include <string>
#include <vector>

#include "app/sim/run.hpp"

namespace nsq::app {

/// Cells as text; numbers in the shortest form that reads back to the same double.
struct SummaryTable {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;

  /// Index of a column, or -1.
  int column(const std::string& name) const;
  /// The cell of `row` under `name`; empty when the column does not exist.
  const std::string& cell(size_t row, const std::string& name) const;
};

/// summary.json's keys, flattened, without wall-clock measurements (wall_time_s,
/// realtime_factor): deterministic columns for a CSV.
std::vector<std::string> summary_columns();

/// The values of summary_json(summary, scenario) under summary_columns(), as cells.
std::vector<std::string> summary_cells(const RunSummary& summary, const Scenario& scenario);

/// RFC 4180 CSV: a header, then the rows; a cell is quoted when it holds a comma, a quote or a
/// line break.
std::string to_csv(const SummaryTable& table);

/// Reads what to_csv wrote (any RFC 4180 CSV with a header line). Throws std::runtime_error
/// naming `file` and the line when rows are ragged or a quote is unterminated.
SummaryTable parse_csv(const std::string& text, const std::string& file);

/// A cell as a number; nullopt when empty or not a number.
std::optional<double> cell_number(const std::string& cell);

/// A readable fixed-width table of the rows: scenario, mode, status and the main metrics.
std::string readable_table(const SummaryTable& table);

}  // namespace nsq::app
