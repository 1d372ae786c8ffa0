#include "app/cli/view_cli.hpp"

#include <cstdio>
#include <iostream>

#include "app/report/replay_page.hpp"

namespace nsq::app {
namespace {

// Writes the page and says what it holds; a ReplayError is reported, exit status 1.
int write_page(const std::filesystem::path& dir, const ReplayOptions& options) {
  try {
    const ReplayResult page = write_replay(dir, options);
    std::string modes;
    for (const std::string& mode : page.modes)
      modes += (modes.empty() ? "" : ", ") + mode;
    char size[32];
    std::snprintf(size, sizeof size, "%.2f MB", static_cast<double>(page.bytes) / 1e6);
    std::cout << "wrote " << page.file.string() << " (" << size << "; " << modes << "; "
              << page.frames << " frames per run"
              << (page.frames < page.samples
                      ? " of " + std::to_string(page.samples) + " logged samples"
                      : std::string(", every logged sample"))
              << ")\n";
    return 0;
  } catch (const ReplayError& error) {
    std::cerr << "nsq view: " << error.what() << "\n";
    return 1;
  }
}

}  // namespace

CLI::App* add_view_subcommand(CLI::App& cli, ViewArguments& arguments) {
  CLI::App* cmd = cli.add_subcommand(
      "view",
      "Write a self-contained HTML replay (three.js, no network) of a run or compare folder");
  cmd->add_option("dir", arguments.dir, "Output folder of nsq run or nsq compare")->required();
  cmd->add_option("--out", arguments.out, "The HTML file (default DIR/replay.html)");
  cmd->add_option("--max-frames", arguments.max_frames,
                  "Runs with more logged samples are decimated to this many frames")
      ->check(CLI::Range(2, 100000))
      ->capture_default_str();
  return cmd;
}

int run_view_subcommand(const ViewArguments& arguments) {
  ReplayOptions options;
  options.out = arguments.out;
  options.max_frames = arguments.max_frames;
  return write_page(arguments.dir, options);
}

int view_after_run(const std::filesystem::path& dir) {
  return write_page(dir, ReplayOptions{});
}

}  // namespace nsq::app
