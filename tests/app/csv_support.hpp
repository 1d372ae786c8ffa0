#pragma once
// CSV columns for the app tests, read with the project's own RFC 4180 reader (parse_csv, the one
// `nsq merge` reads summary.csv with), so that quoted cells (summary.csv's q0 lists) stay whole.

#include <string>
#include <vector>

#include "app/report/summary_table.hpp"

namespace nsq::test {

/// The cells of one column of a CSV text (its first line the header), by name, in row order;
/// none where no column has that name.
inline std::vector<std::string> csv_column(const std::string& text, const std::string& name) {
  const app::SummaryTable table = app::parse_csv(text, "(csv text)");
  std::vector<std::string> cells;
  if (table.column(name) < 0) return cells;
  for (size_t row = 0; row < table.rows.size(); ++row)
    cells.push_back(table.cell(row, name));
  return cells;
}

}  // namespace nsq::test
