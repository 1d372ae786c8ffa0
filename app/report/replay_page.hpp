#pragma once
// `nsq view`: one self-contained HTML replay of a run or compare folder. The page (three.js and
// the viewer, bundled by the build from app/viewer/) gets the runs' poses, forces, ellipsoids
// and summaries embedded as JSON; it loads nothing at view time.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace nsq::app {

/// The folder lacks what the page needs, or the page itself was not built. The message names
/// the file and what was expected.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ReplayOptions {
  std::filesystem::path out;  ///< the HTML file; empty: DIR/replay.html
  /// Longer runs are decimated to this many frames, spread evenly from the first sample to the
  /// last.
  int max_frames = 1000;
  /// The page template; empty: $NSQ_VIEWER_TEMPLATE, else the one the build made.
  std::filesystem::path page_template;
};

struct ReplayResult {
  std::filesystem::path file;      ///< the HTML written
  std::vector<std::string> modes;  ///< in the page's order
  long samples = 0;                ///< logged samples of the longest run
  int frames = 0;                  ///< frames embedded per run (≤ max_frames)
  std::uintmax_t bytes = 0;        ///< size of the file
};

/// Writes the replay page of DIR: a compare folder (comparison.json and MODE/ folders), a run
/// folder (timeseries.csv, poses.csv, geometry.json, summary.json), or a folder whose
/// sub-folders are runs (`nsq run` writes out/NAME/MODE). Throws ReplayError for a folder
/// without a time series, one written by an nsq without the replay log, or a page template
/// that was not built (saying what is missing).
ReplayResult write_replay(const std::filesystem::path& dir, const ReplayOptions& options = {});

}  // namespace nsq::app
