// The `nsq` command line.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <sstream>

#include "app/cli/batch_cli.hpp"
#include "app/cli/escape_cli.hpp"
#include "app/cli/inspect.hpp"
#include "app/cli/quality_map_cli.hpp"
#include "app/cli/view_cli.hpp"
#include "app/files/scenario.hpp"
#include "app/files/scenario_overrides.hpp"
#include "app/report/comparison_table.hpp"
#include "app/report/plot.hpp"
#include "app/sim/interrupt.hpp"
#include "app/sim/run.hpp"
#include "collision/mesh.hpp"
#include "core/urdf_loader.hpp"

namespace {

// Pairs the repeatable --obstacle, --obstacle-pose and --obstacle-scale options by order.
std::vector<nsq::app::InspectObstacle> zip_obstacles(const std::vector<std::string>& meshes,
                                                     const std::vector<std::string>& poses,
                                                     const std::vector<double>& scales) {
  using nsq::app::UsageError;
  if (poses.size() != meshes.size()) {
    throw UsageError("--obstacle-pose: expected one per --obstacle (" +
                     std::to_string(meshes.size()) + "), got " + std::to_string(poses.size()));
  }
  if (!scales.empty() && scales.size() != meshes.size()) {
    throw UsageError("--obstacle-scale: expected none or one per --obstacle (" +
                     std::to_string(meshes.size()) + "), got " + std::to_string(scales.size()));
  }
  std::vector<nsq::app::InspectObstacle> obstacles;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const double scale = scales.empty() ? 1.0 : scales[i];
    if (!(scale > 0))
      throw UsageError("--obstacle-scale: must be > 0, got " + std::to_string(scale));
    obstacles.push_back({meshes[i], poses[i], scale});
  }
  return obstacles;
}

// Parses --modes m1,m2,...: each a known mode, none repeated.
std::vector<nsq::core::AvoidanceMode> parse_modes(const std::string& text) {
  std::vector<nsq::core::AvoidanceMode> modes;
  std::stringstream stream(text);
  std::string name;
  while (std::getline(stream, name, ',')) {
    const auto mode = nsq::core::parse_avoidance_mode(name);
    if (!mode) {
      throw nsq::app::UsageError("--modes: '" + name +
                                 "' is not a mode (expected none, unprojected, projected, full)");
    }
    if (std::find(modes.begin(), modes.end(), *mode) != modes.end()) {
      throw nsq::app::UsageError("--modes: '" + name + "' is given twice");
    }
    modes.push_back(*mode);
  }
  if (modes.empty()) throw nsq::app::UsageError("--modes: expected at least one mode");
  return modes;
}

void print_figures(const std::vector<std::filesystem::path>& files) {
  for (const std::filesystem::path& file : files)
    std::cout << "wrote " << file.string() << "\n";
}

// The scenario `file` with the `--set KEY=VALUE` overrides of `sets` applied.
nsq::app::Scenario load_with_overrides(const std::string& file,
                                       const std::vector<std::string>& sets) {
  std::vector<nsq::app::ScenarioOverride> overrides;
  for (const std::string& set : sets)
    overrides.push_back(nsq::app::parse_override(set));
  return nsq::app::load_scenario(file, overrides);
}

void add_set_option(CLI::App* cmd, std::vector<std::string>& sets) {
  cmd->add_option("--set", sets,
                  "Override a scenario key before it is checked: KEY=VALUE, KEY a dotted path "
                  "(simulation.duration, obstacles.0.motion.velocity), VALUE YAML (repeatable)");
}

// What the command line gives the subcommands below, filled in by CLI11 while parsing.
struct Arguments {
  nsq::app::InspectOptions inspect;
  std::vector<std::string> obstacle_meshes, obstacle_poses;
  std::vector<double> obstacle_scales;
  std::string validate_file;
  std::vector<std::string> set;  // --set KEY=VALUE of validate, run and compare
  std::string run_file, run_mode = "projected", run_out;
  bool run_plot = false, run_view = false;
  std::string plot_format = "png";  // run --format, compare --format and plot --format
  std::string compare_file, compare_modes, compare_out;
  bool compare_plot = false, compare_view = false;
  std::string plot_dir, plot_out;
  nsq::app::QualityMapArguments quality_map;
  nsq::app::ViewArguments view;
  nsq::app::EscapeArguments escape;
};

CLI::App* add_inspect(CLI::App& cli, Arguments& a) {
  CLI::App* cmd = cli.add_subcommand(
      "inspect",
      "Model summary; at q: frame pose and Jacobian, A(q), g(q), null-space quality, "
      "link-obstacle distances");
  cmd->add_option("urdf", a.inspect.urdf, "Robot description (URDF)")->required();
  cmd->add_option("--q", a.inspect.q, "Joint positions Q1,...,Qn (rad, m)")->required();
  cmd->add_option("--ee", a.inspect.ee,
                  "Frame to report and primary-task frame (default: the chain's last link)");
  cmd->add_option("--lock", a.inspect.locks,
                  "Hold a joint off the chain to --ee at a value: JOINT=VALUE (rad, m; "
                  "repeatable; default 0 clamped into its limits)");
  cmd->add_flag("--json", a.inspect.json, "Write JSON instead of text");
  cmd->add_option("--point", a.inspect.point,
                  "Link carrying the secondary-task point: reports its Jacobian and the "
                  "null-space quality under the --ee frame's 6-D task");
  cmd->add_option("--offset", a.inspect.offset, "The point in the link's frame x,y,z (m)")
      ->capture_default_str();
  cmd->add_option("--projector", a.inspect.projector, "Null-space projector")
      ->check(CLI::IsMember({"kinematic", "dynamic", "stiffness"}))
      ->capture_default_str();
  cmd->add_option("--stiffness", a.inspect.stiffness,
                  "Joint stiffness K_q of --projector stiffness: k1,...,kn (N m/rad, the "
                  "diagonal) or n*n values row by row");
  cmd->add_option("--obstacle", a.obstacle_meshes, "Obstacle mesh file (repeatable)");
  cmd->add_option("--obstacle-pose", a.obstacle_poses,
                  "Obstacle pose x,y,z[,roll,pitch,yaw] in the base frame, m and rad "
                  "(one per --obstacle)");
  cmd->add_option("--obstacle-scale", a.obstacle_scales,
                  "Uniform obstacle mesh scale (none, or one per --obstacle)");
  return cmd;
}

int run_inspect(Arguments& a) {
  a.inspect.obstacles = zip_obstacles(a.obstacle_meshes, a.obstacle_poses, a.obstacle_scales);
  nsq::app::run_inspect(a.inspect, std::cout);
  return 0;
}

CLI::App* add_validate(CLI::App& cli, Arguments& a) {
  CLI::App* cmd =
      cli.add_subcommand("validate", "Read and check a scenario file without running it");
  cmd->add_option("file", a.validate_file, "Scenario file (YAML)")->required();
  add_set_option(cmd, a.set);
  return cmd;
}

int run_validate(Arguments& a) {
  const nsq::app::Scenario scenario = load_with_overrides(a.validate_file, a.set);
  std::string modes;
  for (nsq::app::AvoidanceMode mode : scenario.avoidance.modes) {
    modes += (modes.empty() ? "" : ", ") + std::string(nsq::core::mode_name(mode));
  }
  std::cout << a.validate_file << ": valid scenario '" << scenario.name
            << "': " << scenario.model.name << " with " << scenario.model.nq() << " joints, "
            << scenario.obstacles.size() << " obstacles, " << scenario.simulation.duration
            << " s at dt " << scenario.simulation.dt << " s, modes " << modes;
  const nsq::core::TrackingTaskOptions& task = scenario.controller.tracking;
  if (task.enabled()) {
    const char* axis = task.axis.x() != 0 ? "x" : task.axis.y() != 0 ? "y" : "z";
    std::cout << ", secondary task: " << scenario.model.links[task.link].name << " point, "
              << nsq::core::profile_name(task.profile) << " of " << task.amplitude << " m along "
              << axis;
  }
  std::cout << "\n";
  return 0;
}

CLI::App* add_run(CLI::App& cli, Arguments& a) {
  CLI::App* cmd = cli.add_subcommand("run", "Run a scenario headless in one avoidance mode");
  cmd->add_option("file", a.run_file, "Scenario file (YAML)")->required();
  cmd->add_option("--mode", a.run_mode, "Avoidance mode")
      ->check(CLI::IsMember({"none", "unprojected", "projected", "full"}))
      ->capture_default_str();
  cmd->add_option("--out", a.run_out,
                  "Output folder (default out/<scenario name>); writes MODE/timeseries.csv "
                  "and MODE/summary.json");
  add_set_option(cmd, a.set);
  cmd->add_flag("--plot", a.run_plot, "Also write figures (as nsq plot) into OUT/MODE/figures");
  cmd->add_flag("--view", a.run_view, "Also write OUT/MODE/replay.html (as nsq view)");
  cmd->add_option("--format", a.plot_format, "Figure format for --plot")
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();
  return cmd;
}

int run_run(Arguments& a) {
  const nsq::app::Scenario scenario = load_with_overrides(a.run_file, a.set);
  const std::filesystem::path out = a.run_out.empty() ? "out/" + scenario.name : a.run_out;
  const nsq::core::AvoidanceMode mode = *nsq::core::parse_avoidance_mode(a.run_mode);
  nsq::app::RunOptions options;
  options.out_dir = out / nsq::core::mode_name(mode);
  const nsq::app::RunSummary summary = nsq::app::run_scenario(scenario, mode, options);
  std::cout << nsq::app::comparison_table({summary}) << "wrote " << options.out_dir.string()
            << "/{timeseries.csv,summary.json}\n";
  if (a.run_plot) {
    print_figures(nsq::app::plot_directory(options.out_dir, {a.plot_format, {}, "gnuplot"}));
  }
  return a.run_view ? nsq::app::view_after_run(options.out_dir) : 0;
}

CLI::App* add_compare(CLI::App& cli, Arguments& a) {
  CLI::App* cmd =
      cli.add_subcommand("compare", "Run a scenario in several modes and print them side by side");
  cmd->add_option("file", a.compare_file, "Scenario file (YAML)")->required();
  cmd->add_option("--modes", a.compare_modes,
                  "Comma-separated modes (default: the scenario's avoidance.modes, "
                  "unprojected,projected unless it says otherwise)");
  cmd->add_option("--out", a.compare_out,
                  "Output folder (default out/<scenario name>); writes comparison.json "
                  "and MODE/{timeseries.csv,summary.json}");
  add_set_option(cmd, a.set);
  cmd->add_flag("--plot", a.compare_plot,
                "Also write figures (as nsq plot) into OUT/figures, modes on the same axes");
  cmd->add_flag("--view", a.compare_view, "Also write OUT/replay.html (as nsq view)");
  cmd->add_option("--format", a.plot_format, "Figure format for --plot")
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();
  return cmd;
}

int run_compare(Arguments& a) {
  const nsq::app::Scenario scenario = load_with_overrides(a.compare_file, a.set);
  const std::filesystem::path out = a.compare_out.empty() ? "out/" + scenario.name : a.compare_out;
  std::vector<nsq::core::AvoidanceMode> modes = scenario.avoidance.modes;
  if (!a.compare_modes.empty()) modes = parse_modes(a.compare_modes);
  const std::vector<nsq::app::RunSummary> summaries = nsq::app::compare_modes(scenario, modes, out);
  std::cout << nsq::app::comparison_table(summaries) << "wrote " << out.string()
            << "/comparison.json\n";
  if (a.compare_plot) print_figures(nsq::app::plot_directory(out, {a.plot_format, {}, "gnuplot"}));
  return a.compare_view ? nsq::app::view_after_run(out) : 0;
}

CLI::App* add_plot(CLI::App& cli, Arguments& a) {
  CLI::App* cmd = cli.add_subcommand(
      "plot",
      "Draw figures (gnuplot) of a run or compare output folder: every mode on the same axes");
  cmd->add_option("dir", a.plot_dir, "Output folder of nsq run or nsq compare")->required();
  cmd->add_option("--format", a.plot_format, "Figure format")
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();
  cmd->add_option("--out", a.plot_out, "Folder for the figures (default DIR/figures)");
  return cmd;
}

int run_plot(Arguments& a) {
  print_figures(nsq::app::plot_directory(a.plot_dir, {a.plot_format, a.plot_out, "gnuplot"}));
  return 0;
}

CLI::App* add_quality_map(CLI::App& cli, Arguments& a) {
  return nsq::app::add_quality_map_command(cli, a.quality_map);
}

int run_quality_map(Arguments& a) {
  return nsq::app::run_quality_map_command(a.quality_map);
}

// `nsq view` (view_cli.hpp); `--view` on run and compare is theirs, above.
CLI::App* add_view(CLI::App& cli, Arguments& a) {
  return nsq::app::add_view_subcommand(cli, a.view);
}

int run_view(Arguments& a) {
  return nsq::app::run_view_subcommand(a.view);
}

// `nsq escape` (escape_cli.hpp).
CLI::App* add_escape(CLI::App& cli, Arguments& a) {
  return nsq::app::add_escape_command(cli, a.escape);
}

int run_escape(Arguments& a) {
  return nsq::app::run_escape_command(a.escape);
}

// A subcommand: the function that registers it and its options, and the one that runs it.
struct Subcommand {
  CLI::App* (*add)(CLI::App& cli, Arguments& arguments);
  int (*run)(Arguments& arguments);
};

// The subcommands of this file, in the order `nsq --help` lists them (a table); batch, sweep,
// merge and check follow (batch_cli.hpp).
constexpr Subcommand kSubcommands[] = {
    {add_inspect, run_inspect}, {add_validate, run_validate}, {add_run, run_run},
    {add_compare, run_compare}, {add_plot, run_plot},         {add_quality_map, run_quality_map},
    {add_view, run_view},       {add_escape, run_escape},
};

// Runs `command`, turning each kind of error into its message on stderr and its exit status:
// 2 for a bad file or command line, 1 for a failure, 128 + signal when interrupted.
int run_reporting_errors(const std::function<int()>& command) {
  try {
    return command();
  } catch (const nsq::app::Interrupted& error) {
    std::cerr << "nsq: " << error.what()
              << ": stopped; an unfinished run writes nothing (no partial files)\n";
    return error.exit_status();
  } catch (const nsq::app::ScenarioError& error) {
    std::cerr << "nsq: " << error.what() << "\n";
    return 2;
  } catch (const nsq::app::PlotError& error) {
    std::cerr << "nsq: plot: " << error.what() << "\n";
    return 1;
  } catch (const nsq::app::UsageError& error) {
    std::cerr << "nsq: " << error.what() << "\n";
    return 2;
  } catch (const nsq::core::ModelError& error) {
    std::cerr << "nsq: " << error.what() << "\n";
    return 1;
  } catch (const nsq::collision::MeshError& error) {
    std::cerr << "nsq: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "nsq: error: " << error.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"nsq: null-space-quality obstacle avoidance for redundant arms"};
  cli.set_version_flag("--version", std::string("nsq ") + NSQ_VERSION);
  cli.require_subcommand(1);
  Arguments arguments;
  std::vector<CLI::App*> commands;
  for (const Subcommand& subcommand : kSubcommands)
    commands.push_back(subcommand.add(cli, arguments));
  const nsq::app::BatchCommands batch_commands(cli);  // batch, sweep, merge, check

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version exit 0; every command-line mistake is a usage error, exit 2.
    return cli.exit(error) == 0 ? 0 : 2;
  }

  nsq::app::install_interrupt_handlers();
  return run_reporting_errors([&] {
    if (const std::optional<int> status = batch_commands.run()) return *status;
    for (size_t i = 0; i < commands.size(); ++i) {
      if (*commands[i]) return kSubcommands[i].run(arguments);
    }
    return 0;
  });
}
