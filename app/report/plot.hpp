#pragma once
// Figures of runs (`nsq plot DIR`, `--plot` on run and compare): gnuplot, driven with a
// generated script, draws the time series of one run folder (DIR/timeseries.csv) or of every
// mode of a comparison (DIR/MODE/timeseries.csv) on the same axes.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace nsq::app {

/// A folder that cannot be plotted, or gnuplot missing or failing.
class PlotError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PlotOptions {
  std::string format = "png";  ///< "png" (pngcairo) or "svg"
  /// Folder for the figures and the script (plot.gp); empty: DIR/figures.
  std::filesystem::path out_dir;
  /// The gnuplot executable, looked up on PATH; the environment variable NSQ_GNUPLOT, when
  /// set, takes its place.
  std::string gnuplot = "gnuplot";
};

/// Runs `gnuplot` (an executable looked up on PATH) on `script` and waits for it. Throws
/// PlotError when it cannot be started or exits with a non-zero status.
void run_gnuplot(const std::string& gnuplot, const std::filesystem::path& script);

/// Writes the figures for the run or comparison folder `dir` and returns their paths, in the
/// order drawn: tracking (point and target along the axis), quality (Q and w), direction
/// (V_1X's components), force (applied force magnitude), basis (Fig. 3b/3d dot products) for a
/// tracking task; clearance and avoidance force when obstacles came near; quality and
/// direction of the avoidance control point otherwise. Throws PlotError when `dir` holds no
/// time series, a series has no rows, or gnuplot cannot be run or fails.
std::vector<std::filesystem::path> plot_directory(const std::filesystem::path& dir,
                                                  const PlotOptions& options = {});

}  // namespace nsq::app
