// Sweep statistics on a hand-made set of runs whose answers can be counted by hand.

#include "app/report/sweep_stats.hpp"

#include <gtest/gtest.h>

namespace nsq::app {
namespace {

RunMetrics run(const std::string& variant, const std::string& mode, double clearance, double force,
               double impulse, bool reached = true) {
  RunMetrics m;
  m.variant = variant;
  m.mode = mode;
  m.reached_zone = reached;
  m.min_clearance_m = clearance;
  m.peak_force_N = force;
  m.force_impulse_Ns = impulse;
  m.ee_pos_drift_max_m = 1e-4;
  return m;
}

// Five variants:
//   a: projected better on all three      b: projected worse on all three
//   c: equal (ties)                         d: the field never acted (left out)
//   e: the unprojected run failed (no pair); f: unprojected penetrated (no clearance ratio)
std::vector<RunMetrics> hand_made() {
  std::vector<RunMetrics> runs = {
      run("a", "unprojected", 0.05, 10.0, 4.0),      run("a", "projected", 0.07, 5.0, 2.0),
      run("b", "unprojected", 0.06, 4.0, 1.0),       run("b", "projected", 0.03, 8.0, 3.0),
      run("c", "unprojected", 0.04, 2.0, 1.0),       run("c", "projected", 0.04, 2.0, 1.0),
      run("d", "unprojected", 0.2, 0.0, 0.0, false), run("d", "projected", 0.2, 0.0, 0.0, false),
      run("e", "unprojected", 0.0, 0.0, 0.0),        run("e", "projected", 0.05, 3.0, 1.0),
      run("f", "unprojected", -0.001, 50.0, 8.0),    run("f", "projected", 0.01, 25.0, 4.0),
  };
  runs[8].ok = false;
  runs[11].contact_steps = 0;
  runs[10].contact_steps = 12;
  return runs;
}

TEST(DescribeValues, MeanMedianMinMax) {
  const Statistic odd = describe_values({3, 1, 2});
  EXPECT_EQ(odd.n, 3);
  EXPECT_DOUBLE_EQ(odd.mean, 2.0);
  EXPECT_DOUBLE_EQ(odd.median, 2.0);
  EXPECT_DOUBLE_EQ(odd.min, 1.0);
  EXPECT_DOUBLE_EQ(odd.max, 3.0);
  EXPECT_DOUBLE_EQ(describe_values({4, 1, 3, 2}).median, 2.5);
  EXPECT_EQ(describe_values({}).n, 0);
}

TEST(PairedComparison, CountsWinsTiesAndLossesOverActivePairs) {
  const PairedComparison c = compare_paired(hand_made(), "projected", "unprojected");
  EXPECT_EQ(c.pairs, 5);         // a, b, c, d, f (e failed)
  EXPECT_EQ(c.active_pairs, 4);  // d never entered rho0
  // Clearance (larger wins): a and f win, b loses, c ties.
  EXPECT_EQ(c.min_clearance_m.wins, 2);
  EXPECT_EQ(c.min_clearance_m.losses, 1);
  EXPECT_EQ(c.min_clearance_m.ties, 1);
  EXPECT_DOUBLE_EQ(c.min_clearance_m.win_rate, 0.5);
  // Ratios where both are positive: a 1.4, b 0.5, c 1.0 (f's baseline is negative): median 1.0.
  EXPECT_EQ(c.min_clearance_m.ratio_count, 3);
  EXPECT_DOUBLE_EQ(c.min_clearance_m.median_ratio, 1.0);
  // Peak force (smaller wins): a and f win, b loses, c ties; ratios 0.5, 2, 1, 0.5: median 0.75.
  EXPECT_EQ(c.peak_force_N.wins, 2);
  EXPECT_EQ(c.peak_force_N.losses, 1);
  EXPECT_EQ(c.peak_force_N.ties, 1);
  EXPECT_EQ(c.peak_force_N.ratio_count, 4);
  EXPECT_DOUBLE_EQ(c.peak_force_N.median_ratio, 0.75);
  // Impulse: ratios 0.5, 3, 1, 0.5: median 0.75.
  EXPECT_DOUBLE_EQ(c.force_impulse_Ns.median_ratio, 0.75);
  EXPECT_DOUBLE_EQ(c.force_impulse_Ns.win_rate, 0.5);
}

TEST(AggregateByMode, SummarisesEachModeInOrderOfAppearance) {
  const std::vector<ModeAggregate> a = aggregate_by_mode(hand_made());
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].mode, "unprojected");
  EXPECT_EQ(a[0].runs, 6);
  EXPECT_EQ(a[0].failed, 1);
  EXPECT_EQ(a[0].contact_runs, 1);
  EXPECT_EQ(a[0].min_clearance_m.n, 5);
  EXPECT_DOUBLE_EQ(a[0].min_clearance_m.min, -0.001);
  EXPECT_DOUBLE_EQ(a[0].peak_force_N.max, 50.0);
  EXPECT_EQ(a[1].mode, "projected");
  EXPECT_EQ(a[1].runs, 6);
  EXPECT_DOUBLE_EQ(a[1].min_clearance_m.median, 0.045);  // 0.01 0.03 0.04 0.05 0.07 0.2
}

TEST(SweepReports, CsvAndMarkdownCarryTheNumbers) {
  const std::vector<RunMetrics> runs = hand_made();
  const PairedComparison c = compare_paired(runs, "projected", "unprojected");
  const std::string paired = paired_csv(c);
  EXPECT_NE(paired.find("projected,unprojected,min_clearance_m,5,4,2,1,1,0.5,3,1\n"),
            std::string::npos)
      << paired;
  const std::string markdown = sweep_markdown("hand", aggregate_by_mode(runs), c);
  EXPECT_NE(markdown.find("# hand"), std::string::npos);
  EXPECT_NE(markdown.find("| min clearance | larger | 2 | 1 | 1 | 50.0 % | 1.000 (3) |"),
            std::string::npos)
      << markdown;
  EXPECT_NE(aggregate_csv(aggregate_by_mode(runs)).find("unprojected,6,1,1,5,"), std::string::npos);
}

// The closest each run came to a singularity of the held task: min / median of min_task_sigma
// per mode, and the runs below kNearSingular (0.02) with how many of them reflexed; "n/a" for a
// table written before the column existed.
TEST(SweepReports, CountTheRunsNearASingularity) {
  std::vector<RunMetrics> runs = hand_made();
  const double sigma[] = {0.3, 0.01, 0.2, 0.005, 0.15, 0.1, 0.4, 0.4, 0.0, 0.019, 0.25, 0.3};
  for (size_t i = 0; i < runs.size(); ++i)
    runs[i].min_task_sigma = sigma[i];
  runs[3].reflex = true;   // projected, b: below 0.02, reflexed
  runs[10].reflex = true;  // unprojected, f: far from it
  const std::vector<ModeAggregate> a = aggregate_by_mode(runs);
  // unprojected: a 0.3, b 0.2, c 0.15, d 0.4, f 0.25 (e failed): min 0.15, median 0.25, none near.
  EXPECT_EQ(a[0].task_sigma.n, 5);
  EXPECT_DOUBLE_EQ(a[0].task_sigma.min, 0.15);
  EXPECT_DOUBLE_EQ(a[0].task_sigma.median, 0.25);
  EXPECT_EQ(a[0].near_singular_runs, 0);
  // projected: 0.01, 0.005, 0.1, 0.4, 0.019, 0.3: three near, one of them with a reflex.
  EXPECT_DOUBLE_EQ(a[1].task_sigma.min, 0.005);
  EXPECT_DOUBLE_EQ(a[1].task_sigma.median, 0.0595);  // between 0.019 and 0.1
  EXPECT_EQ(a[1].near_singular_runs, 3);
  EXPECT_EQ(a[1].near_singular_reflex_runs, 1);
  const PairedComparison c = compare_paired(runs, "projected", "unprojected");
  const std::string markdown = sweep_markdown("hand", a, c);
  EXPECT_NE(markdown.find("| 0.0050 / 0.0595 | 3 / 1 |\n"), std::string::npos) << markdown;
  EXPECT_NE(aggregate_csv(a).find(",0.005,"), std::string::npos) << aggregate_csv(a);
  const std::string old = sweep_markdown("hand", aggregate_by_mode(hand_made()), c);
  EXPECT_NE(old.find("| n/a | n/a |"), std::string::npos) << old;
}

// Runs that followed a planned escape (summary.csv's `escapes`) are counted per mode, in the
// markdown beside the yields and last in aggregate.csv's row; a table without the column counts
// none.
TEST(SweepReports, CountTheRunsThatEscaped) {
  SummaryTable t;
  t.columns = {"status", "scenario", "mode", "min_clearance_m", "escapes", "task_yield_time_s"};
  t.rows = {{"ok", "v0", "projected", "0.05", "1", "0.8"},
            {"ok", "v1", "projected", "0.02", "0", "0.3"},
            {"ok", "v0", "unprojected", "0.04", "0", "0"}};
  const std::vector<RunMetrics> m = metrics_from_table(t);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_TRUE(m[0].escaped);
  EXPECT_FALSE(m[1].escaped);
  const std::vector<ModeAggregate> a = aggregate_by_mode(m);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].escape_runs, 1);
  EXPECT_EQ(a[0].yield_runs, 2);
  EXPECT_EQ(a[1].escape_runs, 0);
  const std::string markdown =
      sweep_markdown("hand", a, compare_paired(m, "projected", "unprojected"));
  EXPECT_NE(markdown.find("| projected | 2 | 0 | 0 | 2 | 1 | "), std::string::npos) << markdown;
  const std::string csv = aggregate_csv(a);
  EXPECT_NE(csv.find(",escape_runs\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1\nunprojected,"), std::string::npos) << csv;
  EXPECT_FALSE(metrics_from_table(SummaryTable{{"status", "scenario", "mode"}, {{"ok", "v", "p"}}})
                   .front()
                   .escaped);
}

TEST(MetricsFromTable, ReadsTheSummaryColumns) {
  SummaryTable t;
  t.columns = {"status",
               "scenario",
               "mode",
               "min_clearance_m",
               "peak_force_N",
               "force_impulse_Ns",
               "ee_pos_drift_max_m",
               "contact_steps",
               "avoidance_start_time_s"};
  t.rows = {{"ok", "v0", "projected", "0.05", "3", "1.5", "0.0001", "0", "0.8"},
            {"failed", "v0", "unprojected", "", "", "", "", "", ""}};
  const std::vector<RunMetrics> m = metrics_from_table(t);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_TRUE(m[0].ok);
  EXPECT_TRUE(m[0].reached_zone);
  EXPECT_DOUBLE_EQ(m[0].force_impulse_Ns, 1.5);
  EXPECT_FALSE(m[1].ok);
}

}  // namespace
}  // namespace nsq::app
