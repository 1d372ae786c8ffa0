#pragma once
// `nsq view DIR [--out FILE] [--max-frames N]`, and `--view` on `run` and `compare`: the
// browser replay of a run or compare folder (README "Replay in the browser"). Part of the nsq
// executable, not of the library; main.cpp lists `view` in its table of subcommands.

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

namespace nsq::app {

/// What `nsq view` reads from the command line, filled in by CLI11 while parsing.
struct ViewArguments {
  std::string dir;
  std::string out;
  int max_frames = 1000;
};

/// Adds the `view` subcommand and its options; `arguments` must outlive the parsing.
CLI::App* add_view_subcommand(CLI::App& cli, ViewArguments& arguments);

/// Runs `nsq view`: writes the page and says what it holds. Returns the exit status: 0, or 1
/// when the page cannot be made.
int run_view_subcommand(const ViewArguments& arguments);

/// After `run --view` or `compare --view` wrote `dir`: its replay page (DIR/replay.html).
/// Returns the exit status: 0, or 1 when the page cannot be made (the run's files stay).
int view_after_run(const std::filesystem::path& dir);

}  // namespace nsq::app
