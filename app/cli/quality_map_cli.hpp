#pragma once
// The `nsq quality-map` subcommand (README "Quality maps"): Q, σ and w of a point on a link over
// a grid of two joint angles under each null-space projector, as CSV and heat maps. Part of the
// nsq executable, not of the library.

#include <CLI/CLI.hpp>
#include <string>

namespace nsq::app {

/// The subcommand's options as given on the command line, filled in by CLI11 while parsing.
struct QualityMapArguments {
  std::string urdf, q, point, offset = "0,0,0", ee, joints, range_a, range_b;
  std::string projectors, stiffness, out = "out/quality-map", format = "png";
  int steps = 61;
  bool no_plot = false;
};

/// Adds the subcommand and its options to `cli`, writing them into `arguments` (which must
/// outlive the parsing), and returns it.
CLI::App* add_quality_map_command(CLI::App& cli, QualityMapArguments& arguments);

/// Runs the subcommand and returns its exit status. Bad options are UsageErrors, a bad robot
/// description a ModelError, a failing gnuplot a PlotError, all thrown to the caller.
int run_quality_map_command(const QualityMapArguments& arguments);

}  // namespace nsq::app
