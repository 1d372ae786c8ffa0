// summary.csv: the columns are summary.json's keys without the wall-clock ones, and what
// to_csv writes parse_csv reads back cell for cell (quotes, commas, line breaks).

#include "app/report/summary_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace nsq::app {
namespace {

TEST(SummaryTable, ColumnsAreTheSummaryKeysFlattenedWithoutWallClock) {
  const std::vector<std::string> columns = summary_columns();
  const auto has = [&](const std::string& c) {
    return std::find(columns.begin(), columns.end(), c) != columns.end();
  };
  for (const char* key : {"scenario", "mode", "min_clearance_m", "peak_force_N", "force_impulse_Ns",
                          "ee_pos_drift_max_m", "contact_steps", "scenario_file", "scenario_hash",
                          "nsq_version", "parameters.rho0", "parameters.gain", "parameters.q0"}) {
    EXPECT_TRUE(has(key)) << key;
  }
  EXPECT_FALSE(has("parameters"));
  EXPECT_FALSE(has("wall_time_s"));
  EXPECT_FALSE(has("realtime_factor"));
  EXPECT_EQ(summary_cells(RunSummary{}, Scenario{}).size(), columns.size());
}

TEST(SummaryTable, CsvRoundTripsQuotesCommasAndLineBreaks) {
  SummaryTable table;
  table.columns = {"run", "text", "list"};
  table.rows = {{"0", "plain", "[1,2,3]"}, {"1", "say \"hi\"", ""}, {"2", "two\nlines", "a,b"}};
  const std::string csv = to_csv(table);
  EXPECT_NE(csv.find("\"[1,2,3]\""), std::string::npos);
  EXPECT_NE(csv.find("\"say \"\"hi\"\"\""), std::string::npos);
  const SummaryTable back = parse_csv(csv, "t.csv");
  EXPECT_EQ(back.columns, table.columns);
  EXPECT_EQ(back.rows, table.rows);
  EXPECT_EQ(to_csv(back), csv);
  EXPECT_EQ(back.cell(2, "list"), "a,b");
  EXPECT_EQ(back.cell(2, "missing"), "");
}

TEST(SummaryTable, RaggedRowsAndOpenQuotesAreErrorsNamingTheFile) {
  EXPECT_THROW(parse_csv("a,b\n1\n", "ragged.csv"), std::runtime_error);
  try {
    parse_csv("a,b\n1,\"open\n", "open.csv");
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("open.csv:2: unterminated quote"), std::string::npos)
        << error.what();
  }
}

TEST(SummaryTable, NumbersReadBackExactly) {
  EXPECT_EQ(*cell_number("0.05194233142711563"), 0.05194233142711563);
  EXPECT_EQ(*cell_number("-3.176797839175864e-05"), -3.176797839175864e-05);
  EXPECT_FALSE(cell_number("").has_value());
  EXPECT_FALSE(cell_number("panda_link4").has_value());
}

TEST(SummaryTable, ReadableTableHasOneLinePerRow) {
  SummaryTable table;
  table.columns = {"scenario", "mode", "status", "min_clearance_m", "peak_force_N"};
  table.rows = {{"a", "projected", "ok", "0.0709", "2.9"}, {"b", "", "invalid", "", ""}};
  const std::string text = readable_table(table);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 3);
  EXPECT_NE(text.find("70.90"), std::string::npos) << text;
  EXPECT_NE(text.find("invalid"), std::string::npos);
}

}  // namespace
}  // namespace nsq::app
