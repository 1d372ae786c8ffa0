#include "app/cli/quality_map_cli.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/cli/inspect.hpp"  // UsageError, parse_vector
#include "app/files/projector_stiffness.hpp"
#include "app/report/plot.hpp"
#include "app/report/quality_map.hpp"
#include "core/urdf_loader.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ','))
    items.push_back(item);
  return items;
}

// A joint by its URDF name or its 1-based index among the movable joints.
int joint_index(const core::Model& model, const std::string& name) {
  for (int i = 0; i < model.nq(); ++i) {
    if (model.joints[i].name == name) return i;
  }
  // An index has at most three digits (kMaxDof is 16), which keeps std::stoi in range.
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  if (!name.empty() && name.size() < 4 && std::all_of(name.begin(), name.end(), digit)) {
    const int index = std::stoi(name);
    if (index >= 1 && index <= model.nq()) return index - 1;
  }
  std::string names;
  for (const core::Joint& joint : model.joints)
    names += (names.empty() ? "" : ", ") + joint.name;
  throw UsageError("--joints: '" + name + "' is neither a movable joint (" + names +
                   ") nor an index 1.." + std::to_string(model.nq()));
}

// The sweep of one joint: --range-X "lo,hi", or the joint's limits.
Eigen::Vector2d joint_range(const core::Model& model, int joint, const std::string& text,
                            const std::string& option) {
  if (text.empty()) {
    const core::Joint& j = model.joints[joint];
    if (!(j.lower < j.upper) || !std::isfinite(j.lower) || !std::isfinite(j.upper)) {
      throw UsageError(option + ": joint " + j.name + " has no finite limits; give lo,hi");
    }
    return {j.lower, j.upper};
  }
  const Eigen::VectorXd range = parse_vector(text, option);
  if (range.size() != 2 || !(range[0] < range[1])) {
    throw UsageError(option + ": expected lo,hi with lo < hi (rad or m), got '" + text + "'");
  }
  return range;
}

std::vector<core::ProjectorKind> parse_projectors(const std::string& text, bool has_stiffness) {
  std::vector<core::ProjectorKind> kinds;
  if (text.empty()) {
    kinds = {core::ProjectorKind::kKinematic, core::ProjectorKind::kDynamic};
    if (has_stiffness) kinds.push_back(core::ProjectorKind::kStiffness);
    return kinds;
  }
  for (const std::string& name : split(text)) {
    const std::optional<core::ProjectorKind> kind = core::parse_projector_kind(name);
    if (!kind) {
      throw UsageError("--projectors: '" + name +
                       "' is not a projector (expected kinematic, dynamic, stiffness)");
    }
    if (std::find(kinds.begin(), kinds.end(), *kind) != kinds.end())
      throw UsageError("--projectors: '" + name + "' is given twice");
    if (*kind == core::ProjectorKind::kStiffness && !has_stiffness)
      throw UsageError("--projectors stiffness: expected the joint stiffness in --stiffness");
    kinds.push_back(*kind);
  }
  return kinds;
}

void print_summary(const std::vector<QualityMap>& maps, const std::array<std::string, 2>& names) {
  std::cout << std::setprecision(6);
  for (const QualityMap& map : maps) {
    Eigen::Index i = 0, j = 0;
    const double top = map.quality.maxCoeff(&i, &j);
    std::cout << core::projector_name(map.kind) << ": Q from " << map.quality.minCoeff() << " to "
              << top << " (max at " << names[0] << " " << map.axis_a[i] << ", " << names[1] << " "
              << map.axis_b[j] << "), mean " << map.quality.mean() << "\n";
  }
  for (const QualityMapDifference& d : compare_quality_maps(maps)) {
    std::cout << core::projector_name(d.first) << " vs " << core::projector_name(d.second)
              << ": largest |dQ| " << d.largest << " at " << names[0] << " " << d.a << ", "
              << names[1] << " " << d.b << " (Q " << d.value_first << " vs " << d.value_second
              << "), mean |dQ| " << d.mean << "\n";
  }
}

// The map's options from the command line, checked against `model`.
QualityMapOptions quality_map_options(const core::Model& model, const QualityMapArguments& a) {
  const int n = model.nq();
  if (n <= 6 || n > core::kMaxDof) {
    throw core::ModelError(a.urdf + ": a quality map needs 7 to " + std::to_string(core::kMaxDof) +
                           " movable joints for a 6-D primary task, the model has " +
                           std::to_string(n));
  }
  QualityMapOptions options;
  options.q = parse_vector(a.q, "--q");
  if (options.q.size() != n) {
    throw UsageError("--q: expected " + std::to_string(n) + " values, one per movable joint, got " +
                     std::to_string(options.q.size()));
  }
  options.link = model.link_index(a.point);
  if (options.link < 0) throw UsageError("--point: no link named '" + a.point + "' in " + a.urdf);
  const Eigen::VectorXd offset = parse_vector(a.offset, "--offset");
  if (offset.size() != 3) throw UsageError("--offset: expected 3 values x,y,z (m)");
  options.offset = offset;
  options.ee = a.ee.empty() ? model.last_link() : model.link_index(a.ee);
  if (options.ee < 0) throw UsageError("--ee: no link named '" + a.ee + "' in " + a.urdf);
  const std::vector<std::string> joints = split(a.joints);
  if (joints.size() != 2)
    throw UsageError("--joints: expected two joints A,B, got '" + a.joints + "'");
  options.joints = {joint_index(model, joints[0]), joint_index(model, joints[1])};
  if (options.joints[0] == options.joints[1])
    throw UsageError("--joints: expected two different joints, got '" + a.joints + "'");
  options.ranges = {joint_range(model, options.joints[0], a.range_a, "--range-a"),
                    joint_range(model, options.joints[1], a.range_b, "--range-b")};
  options.steps = a.steps;
  options.projectors = parse_projectors(a.projectors, !a.stiffness.empty());
  if (!a.stiffness.empty()) {
    options.projector_options.stiffness = parse_projector_stiffness(a.stiffness, n, "--stiffness");
  }
  return options;
}

}  // namespace

CLI::App* add_quality_map_command(CLI::App& cli, QualityMapArguments& a) {
  CLI::App* cmd = cli.add_subcommand(
      "quality-map",
      "Q, sigma and w of a point on a link over a grid of two joint angles (the others fixed) "
      "under each null-space projector: CSV and a heat map per projector");
  cmd->add_option("urdf", a.urdf, "Robot description (URDF)")->required();
  cmd->add_option("--q", a.q, "The pose Q1,...,Qn (rad, m); the swept joints vary")->required();
  cmd->add_option("--point", a.point, "Link carrying the point")->required();
  cmd->add_option("--offset", a.offset, "The point in the link's frame x,y,z (m)")
      ->capture_default_str();
  cmd->add_option("--ee", a.ee, "Primary-task frame (default: the chain's last link)");
  cmd->add_option("--joints", a.joints, "The two swept joints A,B: names or 1-based indices")
      ->required();
  cmd->add_option("--range-a", a.range_a, "Range lo,hi of joint A (default: its limits)");
  cmd->add_option("--range-b", a.range_b, "Range lo,hi of joint B (default: its limits)");
  cmd->add_option("--steps", a.steps, "Grid points per joint, bounds included")
      ->check(CLI::Range(2, 1001))
      ->capture_default_str();
  cmd->add_option("--projectors", a.projectors,
                  "Projectors to map, from kinematic,dynamic,stiffness (default: "
                  "kinematic,dynamic, and stiffness when --stiffness is given)");
  cmd->add_option("--stiffness", a.stiffness,
                  "Joint stiffness K_q of the stiffness projector: k1,...,kn (N m/rad, the "
                  "diagonal) or n*n values row by row");
  cmd->add_option("--out", a.out, "Output folder")->capture_default_str();
  cmd->add_option("--format", a.format, "Figure format")
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();
  cmd->add_flag("--no-plot", a.no_plot, "Write the CSV files only");
  return cmd;
}

int run_quality_map_command(const QualityMapArguments& a) {
  const core::Model model = core::load_urdf(a.urdf);
  const QualityMapOptions options = quality_map_options(model, a);
  const std::vector<QualityMap> maps = compute_quality_maps(model, options);
  const std::array<std::string, 2> names = {model.joints[options.joints[0]].name,
                                            model.joints[options.joints[1]].name};
  const fs::path out = a.out;
  fs::create_directories(out);
  for (const QualityMap& map : maps) {
    const fs::path csv =
        out / (std::string("quality_map_") + core::projector_name(map.kind) + ".csv");
    write_quality_map_csv(map, names, csv);
    std::cout << "wrote " << csv.string() << "\n";
  }
  print_summary(maps, names);
  if (!a.no_plot) {
    std::string gnuplot = "gnuplot";
    if (const char* override_path = std::getenv("NSQ_GNUPLOT")) gnuplot = override_path;
    const Eigen::Vector2d pose(options.q[options.joints[0]], options.q[options.joints[1]]);
    for (const fs::path& figure :
         plot_quality_maps(maps, names, a.point, pose, out, a.format, gnuplot)) {
      std::cout << "wrote " << figure.string() << "\n";
    }
  }
  return 0;
}

}  // namespace nsq::app
