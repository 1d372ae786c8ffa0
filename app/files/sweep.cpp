#include "app/files/sweep.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <stdexcept>

#include "app/files/file_loaders.hpp"
#include "app/files/scenario_overrides.hpp"
#include "app/files/yaml_reader.hpp"
#include "app/report/json_util.hpp"
#include "collision/convex_hull.hpp"
#include "collision/mesh.hpp"
#include "collision/scene.hpp"
#include "core/kinematics.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;
using yaml::describe;
using yaml::MapReader;

constexpr std::uintmax_t kMaxSweepBytes = 1u << 20;
constexpr int kMaxDepth = 32;
constexpr size_t kMaxVariants = 100000;
constexpr SweepParameter kAll[] = {SweepParameter::kAzimuth, SweepParameter::kElevation,
                                   SweepParameter::kSpeed,   SweepParameter::kOffset,
                                   SweepParameter::kMesh,    SweepParameter::kSize,
                                   SweepParameter::kRho0,    SweepParameter::kGain,
                                   SweepParameter::kQ0,      SweepParameter::kLink};

bool is_number_parameter(SweepParameter p) {
  return p != SweepParameter::kOffset && p != SweepParameter::kMesh && p != SweepParameter::kQ0 &&
         p != SweepParameter::kLink;
}

bool changes_obstacle(SweepParameter p) {
  return p == SweepParameter::kAzimuth || p == SweepParameter::kElevation ||
         p == SweepParameter::kSpeed || p == SweepParameter::kOffset ||
         p == SweepParameter::kMesh || p == SweepParameter::kSize || p == SweepParameter::kLink;
}

// A link target: a link name (its origin) or {link: NAME, point: [x, y, z]} (m, link frame).
SweepValue link_value(const MapReader& r, const YAML::Node& item, const std::string& key,
                      const core::Model& model) {
  SweepValue v;
  v.vector = Eigen::Vector3d::Zero();
  YAML::Node name;  // rebound with reset(): yaml-cpp's assignment would overwrite `item`
  name.reset(item);
  if (item.IsMap()) {
    MapReader m(r.file(), item, r.qualified(key));
    name.reset(m.take("link"));
    if (!name.IsDefined()) m.fail_at_key("link", "required: the link approached");
    v.vector = m.vector3("point", Eigen::Vector3d::Zero());
    m.finish();
  }
  if (!name.IsScalar()) r.fail(item, key, "expected a link name, got " + describe(item));
  const int link = model.link_index(name.Scalar());
  if (link < 0 || model.links[link].joint < 0) {
    r.fail(item, key, "expected a moving link of the robot, got '" + name.Scalar() + "'");
  }
  v.path = name.Scalar();
  v.cell = name.Scalar();
  return v;
}

// The `link` parameter: one link target or a list of them.
void read_link_range(MapReader& r, const YAML::Node& node, const Sweep& sweep, SweepRange& range) {
  const std::string key = parameter_key(range.parameter);
  if (!node.IsSequence()) {
    range.values.push_back(link_value(r, node, key, sweep.base.model));
    return;
  }
  if (node.size() == 0) r.fail(node, key, "expected a non-empty list of links");
  for (const YAML::Node& item : node)
    range.values.push_back(link_value(r, item, key, sweep.base.model));
}

fs::path resolve(const fs::path& base, const std::string& relative) {
  const fs::path path(relative);
  return path.is_absolute() ? path : (base / path).lexically_normal();
}

std::string number_cell(double x) {
  return nlohmann::json(x).dump();
}

Eigen::Vector3d direction_from(double azimuth_deg, double elevation_deg) {
  const double az = azimuth_deg * M_PI / 180.0, el = elevation_deg * M_PI / 180.0;
  return Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
}

// A uniform double in [0, 1) from the top 53 bits: the same on every standard library (unlike
// std::uniform_real_distribution).
double unit_interval(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

struct NumberRule {
  std::function<bool(double)> valid;
  std::string expected;
};

NumberRule rule_for(SweepParameter p, const Scenario& base) {
  const auto positive = [](double x) { return x > 0; };
  switch (p) {
    case SweepParameter::kAzimuth:
      return {nullptr, ""};
    case SweepParameter::kElevation:
      return {[](double x) { return x >= -90 && x <= 90; }, "an elevation in [-90, 90] (deg)"};
    case SweepParameter::kSpeed:
      return {positive, "a speed > 0 (m/s)"};
    case SweepParameter::kSize:
      return {positive, "a scale factor > 0"};
    case SweepParameter::kRho0: {
      const double rho_min = base.controller.field.rho_min;
      return {[rho_min](double x) { return x > rho_min; },
              "a distance greater than the base's rho_min = " + std::to_string(rho_min) + " (m)"};
    }
    case SweepParameter::kGain:
      return {positive, "a gain > 0 (N m^2)"};
    default:
      return {nullptr, ""};
  }
}

// One entry of a vector-valued list (offset, q0), checked.
SweepValue vector_value(const MapReader& r, const YAML::Node& item, const std::string& key,
                        SweepParameter p, const Scenario& base) {
  SweepValue v;
  if (p == SweepParameter::kOffset) {
    v.vector = r.vector_of(item, key, 3);
  } else {
    const core::Model& model = base.model;
    v.vector = r.vector_of(item, key, model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      const core::Joint& j = model.joints[i];
      if (v.vector[i] < j.lower || v.vector[i] > j.upper) {
        r.fail(item[i], key,
               "joint " + j.name + " = " + std::to_string(v.vector[i]) +
                   " is outside its limits [" + std::to_string(j.lower) + ", " +
                   std::to_string(j.upper) + "]");
      }
    }
  }
  v.cell = vector_json(v.vector).dump();
  return v;
}

// A mesh parameter: one mesh file or a list of them, each loaded at the obstacle's scale.
void read_mesh_range(MapReader& r, const YAML::Node& node, const Sweep& sweep,
                     const fs::path& base_dir, const FileLoaders& files, SweepRange& range) {
  const std::string key = parameter_key(range.parameter);
  const auto one = [&](const YAML::Node& item) {
    if (!item.IsScalar()) r.fail(item, key, "expected a mesh file, got " + describe(item));
    SweepValue v;
    v.path = resolve(base_dir, item.Scalar()).string();
    v.cell = item.Scalar();
    collision::MeshLoadOptions options;
    options.scale = sweep.base.obstacles[sweep.obstacle].scale;
    try {
      files.mesh(v.path, options);
    } catch (const collision::MeshError& e) {
      r.fail(item, key, e.what());
    }
    range.values.push_back(v);
  };
  if (node.IsScalar()) {
    one(node);
  } else if (node.IsSequence() && node.size() > 0) {
    for (const YAML::Node& item : node)
      one(item);
  } else {
    r.fail(node, key, "expected a mesh file or a non-empty list of them, got " + describe(node));
  }
}

// A vector parameter (offset, q0): one list of numbers, or a list of such lists.
void read_vector_range(MapReader& r, const YAML::Node& node, const Sweep& sweep,
                       SweepRange& range) {
  const std::string key = parameter_key(range.parameter);
  if (!node.IsSequence() || node.size() == 0) {
    r.fail(node, key, "expected a list of values (each a list of numbers), got " + describe(node));
  }
  if (node[0].IsScalar()) {
    range.values.push_back(vector_value(r, node, key, range.parameter, sweep.base));  // one value
  } else {
    for (const YAML::Node& item : node)
      range.values.push_back(vector_value(r, item, key, range.parameter, sweep.base));
  }
}

// A number parameter's {from, to[, count]}: a grid's `count` evenly spaced values, or a random
// sample's interval.
void read_interval(MapReader& r, const YAML::Node& node, const NumberRule& rule, const Sweep& sweep,
                   SweepRange& range) {
  MapReader m(r.file(), node, r.qualified(parameter_key(range.parameter)));
  if (!m.has("from")) m.fail_at_key("from", "required: the first value");
  if (!m.has("to")) m.fail_at_key("to", "required: the last value");
  const double from = m.number("from", 0.0, rule.valid, rule.expected);
  const double to = m.number("to", 0.0, rule.valid, rule.expected);
  if (sweep.random) {
    if (m.has("count")) {
      m.fail_at_key("count", "a random sample draws from [from, to]; count is for a grid");
    }
    if (to < from) m.fail_at_key("to", "expected to >= from for a random interval");
    range.from = from;
    range.to = to;
  } else {
    if (!m.has("count")) m.fail_at_key("count", "required for a grid: how many values");
    const double count = m.number(
        "count", 1, [](double x) { return x >= 1 && x <= 10000 && x == std::floor(x); },
        "a whole number in [1, 10000]");
    const int n = static_cast<int>(count);
    for (int i = 0; i < n; ++i) {
      SweepValue v;
      v.number = n == 1 ? from : from + (to - from) * i / (n - 1);
      v.cell = number_cell(v.number);
      range.values.push_back(v);
    }
  }
  m.finish();
}

// A number parameter: a value, a list of values, or {from, to[, count]}.
void read_number_range(MapReader& r, const YAML::Node& node, const Sweep& sweep,
                       SweepRange& range) {
  const std::string key = parameter_key(range.parameter);
  const NumberRule rule = rule_for(range.parameter, sweep.base);
  const auto number = [&](const YAML::Node& item) {
    SweepValue v;
    v.number = r.number_of(item, key, rule.valid, rule.expected);
    v.cell = number_cell(v.number);
    return v;
  };
  if (node.IsScalar()) {
    range.values.push_back(number(node));
  } else if (node.IsSequence()) {
    if (node.size() == 0) r.fail(node, key, "expected a non-empty list of values");
    for (const YAML::Node& item : node)
      range.values.push_back(number(item));
  } else if (node.IsMap()) {
    read_interval(r, node, rule, sweep, range);
  } else {
    r.fail(node, key,
           "expected a value, a list of values or {from, to, count}, got " + describe(node));
  }
}

SweepRange read_range(MapReader& r, const YAML::Node& node, SweepParameter p, const Sweep& sweep,
                      const fs::path& base_dir, const FileLoaders& files) {
  SweepRange range;
  range.parameter = p;
  range.line = node.Mark().line + 1;
  if (p == SweepParameter::kMesh) {
    read_mesh_range(r, node, sweep, base_dir, files, range);
  } else if (p == SweepParameter::kLink) {
    read_link_range(r, node, sweep, range);
  } else if (!is_number_parameter(p)) {
    read_vector_range(r, node, sweep, range);
  } else {
    read_number_range(r, node, sweep, range);
  }
  return range;
}

// approach (optional): target, distance, travel, start, azimuth_deg, elevation_deg, speed,
// clearance.
std::optional<SweepApproach> read_approach(MapReader& top, const Scenario& base,
                                           const std::string& base_file) {
  const YAML::Node approach = top.take("approach");
  if (!approach.IsDefined()) return std::nullopt;
  if (base.obstacles.empty()) top.fail_at_key("approach", base_file + " has no obstacle");
  MapReader a(top.file(), approach, "approach");
  SweepApproach ap;
  if (!a.has("target")) {
    a.fail_at_key("target",
                  "required: the point approached, [x, y, z] m or {link: NAME, point: [x, y, z]}");
  }
  const YAML::Node target = a.take("target");
  if (target.IsMap()) {
    const SweepValue v = link_value(a, target, "target", base.model);
    ap.target_link = v.path;
    ap.target_point = v.vector;
  } else {
    ap.target = a.vector_of(target, "target", 3);
  }
  if (!a.has("distance")) a.fail_at_key("distance", "required: the start distance (m)");
  const auto positive = [](double x) { return x > 0; };
  ap.distance = a.number("distance", ap.distance, positive, "a distance > 0 (m)");
  ap.travel = a.number("travel", ap.distance, positive, "a distance > 0 (m)");
  ap.start = a.number(
      "start", 0.0, [](double x) { return x >= 0; }, "a time >= 0 (s)");
  ap.azimuth_deg = a.number("azimuth_deg", ap.azimuth_deg);
  ap.elevation_deg = a.number(
      "elevation_deg", ap.elevation_deg, [](double x) { return x >= -90 && x <= 90; },
      "an elevation in [-90, 90] (deg)");
  ap.speed = a.number("speed", ap.speed, positive, "a speed > 0 (m/s)");
  ap.clearance = a.number(
      "clearance", 0.0, [](double x) { return x >= 0 && x <= 1; }, "a distance in [0, 1] (m)");
  const YAML::Node stop = a.take("stop_before");
  if (stop.IsDefined()) {
    if (!stop.IsMap()) {
      a.fail(stop, "stop_before",
             "expected {links: [NAME, ...], distance: D (m)}, got " + describe(stop));
    }
    MapReader sb(a.file(), stop, a.qualified("stop_before"));
    const YAML::Node links = sb.take("links");
    if (!links.IsDefined())
      sb.fail_at_key("links", "required: the links the obstacle stops before");
    if (!links.IsSequence() || links.size() == 0) {
      sb.fail(links, "links", "expected a non-empty list of link names, got " + describe(links));
    }
    for (const YAML::Node& name : links) {
      const int link = name.IsScalar() ? base.model.link_index(name.Scalar()) : -1;
      if (link < 0) sb.fail(name, "links", "expected a link of the robot, got " + describe(name));
      ap.stop_links.push_back(link);
    }
    if (!sb.has("distance")) sb.fail_at_key("distance", "required: how far short it stops (m)");
    ap.stop_distance = sb.number(
        "distance", 0.0, [](double x) { return x >= 0 && x <= 1; }, "a distance in [0, 1] (m)");
    sb.finish();
  }
  a.finish();
  return ap;
}

// sample (optional): type grid | random; a random one's count and seed.
void read_sample(MapReader& top, Sweep& sweep) {
  const YAML::Node sample = top.take("sample");
  if (!sample.IsDefined()) return;
  MapReader s(top.file(), sample, "sample");
  sweep.random = s.choice("type", "grid", {"grid", "random"}) == "random";
  if (sweep.random) {
    if (!s.has("count")) s.fail_at_key("count", "required for a random sample");
    if (!s.has("seed")) s.fail_at_key("seed", "required for a random sample");
    sweep.count = static_cast<int>(s.number(
        "count", 0, [](double x) { return x >= 1 && x <= kMaxVariants && x == std::floor(x); },
        "a whole number in [1, " + std::to_string(kMaxVariants) + "]"));
    sweep.seed = static_cast<std::uint64_t>(s.number(
        "seed", 0,
        [](double x) { return x >= 0 && x <= static_cast<double>(kMaxSeed) && x == std::floor(x); },
        "a whole number >= 0"));
  }
  s.finish();
}

// Whether the base scenario gives `parameter` something to change; fails at its key if not.
void check_parameter(const MapReader& p, const YAML::Node& node, SweepParameter parameter,
                     const Sweep& sweep, const std::string& base_file) {
  const Scenario& base = sweep.base;
  if (changes_obstacle(parameter) && base.obstacles.empty()) {
    p.fail(node, parameter_key(parameter), base_file + " has no obstacle to change");
  }
  if ((parameter == SweepParameter::kAzimuth || parameter == SweepParameter::kElevation ||
       parameter == SweepParameter::kLink) &&
      !sweep.approach) {
    p.fail(node, parameter_key(parameter),
           "needs an `approach` block (the target and distance the direction refers to)");
  }
  if (parameter == SweepParameter::kSpeed && !sweep.approach) {
    const ObstacleMotion& motion = base.obstacles[sweep.obstacle].motion;
    if (motion.kind != MotionKind::kLinear || motion.velocity.norm() == 0) {
      p.fail(node, "speed",
             "needs an `approach` block, or a linear motion of obstacle '" +
                 base.obstacles[sweep.obstacle].name + "' to rescale");
    }
  }
}

// parameters (required): at least one, a grid of at most kMaxVariants variants.
void read_parameters(MapReader& top, Sweep& sweep, const std::string& base_file,
                     const fs::path& base_dir, const FileLoaders& files) {
  const YAML::Node parameters = top.take("parameters");
  if (!parameters.IsDefined()) top.fail_at_key("parameters", "required: what the sweep varies");
  MapReader p(top.file(), parameters, "parameters");
  for (SweepParameter parameter : kAll) {
    const YAML::Node node = p.take(parameter_key(parameter));
    if (!node.IsDefined()) continue;
    check_parameter(p, node, parameter, sweep, base_file);
    sweep.ranges.push_back(read_range(p, node, parameter, sweep, base_dir, files));
  }
  p.finish();
  if (sweep.ranges.empty()) {
    p.fail(parameters, "",
           "expected at least one of azimuth_deg, elevation_deg, speed, offset, "
           "mesh, size, rho0, gain, q0, link");
  }
  if (!sweep.random) {
    double size = 1;
    for (const SweepRange& range : sweep.ranges)
      size *= static_cast<double>(range.values.size());
    if (size > kMaxVariants) {
      p.fail(parameters, "",
             "the grid has " + std::to_string(static_cast<long long>(size)) +
                 " variants, more than " + std::to_string(kMaxVariants) + " (use a random sample)");
    }
  }
}

// What a sweep point changes of the obstacle.
struct ObstacleChange {
  std::optional<SweepApproach> approach;
  StartClearanceScenes* clearance_scenes = nullptr;
  std::optional<double> speed, size;
  std::optional<Eigen::Vector3d> offset;
  std::optional<std::string> mesh;
};

// Sets the point's values on the variant `s` where they are the scenario's own, and returns
// those that change the obstacle.
ObstacleChange apply_point(const Sweep& sweep, const std::vector<SweepValue>& point, Scenario& s) {
  ObstacleChange change;
  change.approach = sweep.approach;
  change.clearance_scenes = sweep.clearance_scenes.get();
  for (size_t k = 0; k < sweep.ranges.size(); ++k) {
    const SweepValue& v = point[k];
    switch (sweep.ranges[k].parameter) {
      case SweepParameter::kAzimuth:
        change.approach->azimuth_deg = v.number;
        break;
      case SweepParameter::kElevation:
        change.approach->elevation_deg = v.number;
        break;
      case SweepParameter::kSpeed:
        change.speed = v.number;
        break;
      case SweepParameter::kOffset:
        change.offset = Eigen::Vector3d(v.vector);
        break;
      case SweepParameter::kMesh:
        change.mesh = v.path;
        break;
      case SweepParameter::kSize:
        change.size = v.number;
        break;
      case SweepParameter::kRho0:
        s.controller.field.rho0 = v.number;
        break;
      case SweepParameter::kGain:
        s.controller.field.gain = v.number;
        break;
      case SweepParameter::kQ0:
        s.robot.q0 = v.vector;
        break;
      case SweepParameter::kLink:
        change.approach->target_link = v.path;
        change.approach->target_point = Eigen::Vector3d(v.vector);
        break;
    }
  }
  return change;
}

}  // namespace

class StartClearanceScenes {
 public:
  /// The scene of the arm and obstacle `o`'s convex hull (never farther than the mesh).
  std::shared_ptr<const collision::Scene> scene(const core::Model& model, const ObstacleSpec& o) {
    std::ostringstream key;
    key << o.mesh_path << ' ' << o.scale.transpose();
    const std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<const collision::Scene>& scene = scenes_[key.str()];
    if (!scene) {
      scene = std::make_shared<const collision::Scene>(
          model, std::vector{collision::Shape::from_mesh(collision::convex_hull_mesh(o.mesh))});
    }
    return scene;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const collision::Scene>> scenes_;
};

namespace {

// m: the smallest distance from obstacle `o` (its hull) at `position` to any link of the arm at
// the variant's q0.
class StartClearance {
 public:
  StartClearance(const Scenario& s, StartClearanceScenes& scenes, const ObstacleSpec& o)
      : scene_(scenes.scene(s.model, o)), data_(*scene_), pose_(o.pose) {
    core::Data kinematics(s.model);
    core::forward_kinematics(s.model, kinematics, s.robot.q0);
    for (int l = 0; l < static_cast<int>(s.model.links.size()); ++l)
      links_.push_back(core::link_pose(s.model, kinematics, l));
  }
  /// To every link, or (`only` not empty) to those links alone.
  double at(const Eigen::Vector3d& position, const std::vector<int>& only = {}) {
    pose_.translation() = position;
    collision::QueryOptions options;
    options.cutoff = std::numeric_limits<double>::infinity();
    collision::compute_distances(*scene_, data_, links_, {pose_}, options);
    double nearest = std::numeric_limits<double>::infinity();
    for (const collision::LinkObstacleDistance& pair : data_.nearest) {
      if (only.empty() || std::find(only.begin(), only.end(), pair.link) != only.end())
        nearest = std::min(nearest, pair.distance);
    }
    return nearest;
  }

 private:
  std::shared_ptr<const collision::Scene> scene_;
  collision::SceneData data_;
  Eigen::Isometry3d pose_;
  std::vector<Eigen::Isometry3d> links_;
};

// m: how much farther out along `direction` than `start` the obstacle must start to be at least
// `clearance` from every link at q0 (0 when it already is), in steps of 5 mm.
double start_offset(const Scenario& s, const ObstacleSpec& o, StartClearance& distance,
                    const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                    double clearance) {
  constexpr double kStep = 0.005, kMaxOffset = 2.0;
  double offset = 0.0;
  while (distance.at(start + offset * direction) < clearance) {
    offset += kStep;
    if (offset > kMaxOffset) {
      throw std::runtime_error(
          s.name + ": obstacle '" + o.name + "' comes within " + std::to_string(clearance) +
          " m of the arm along the whole approach line (2 m beyond its start)");
    }
  }
  return offset;
}

// m: how far along `direction` from `start` the obstacle may travel, at most `travel`, before
// its hull first comes within `approach.stop_distance` of one of `approach.stop_links` at q0:
// stepped in 2.5 mm, then bisected to 0.1 mm (0 where it starts nearer).
double travel_before_stop(StartClearance& distance, const SweepApproach& approach,
                          const Eigen::Vector3d& start, const Eigen::Vector3d& direction,
                          double travel) {
  const auto clear = [&](double t) {
    return distance.at(start + t * direction, approach.stop_links) >= approach.stop_distance;
  };
  if (!clear(0.0)) return 0.0;
  constexpr double kStep = 0.0025, kTolerance = 1e-4;
  double reached = 0.0;
  while (reached < travel) {
    const double next = std::min(travel, reached + kStep);
    if (!clear(next)) {
      double stopped = next;
      while (stopped - reached > kTolerance) {
        const double mid = 0.5 * (reached + stopped);
        (clear(mid) ? reached : stopped) = mid;
      }
      return reached;
    }
    reached = next;
  }
  return travel;
}

// The obstacle's mesh and motion after `change`: an approach replaces the motion by a straight
// line towards its target; otherwise an offset shifts the path and a speed rescales it.
void change_obstacle(const ObstacleChange& change, const Scenario& s, const FileLoaders& files,
                     ObstacleSpec& o) {
  if (change.mesh || change.size) {
    if (change.mesh) o.mesh_path = *change.mesh;
    if (change.size) o.scale *= *change.size;
    collision::MeshLoadOptions options;
    options.scale = o.scale;
    o.mesh = files.mesh(o.mesh_path, options);
  }
  if (const std::optional<SweepApproach>& approach = change.approach) {
    const Eigen::Vector3d d = direction_from(approach->azimuth_deg, approach->elevation_deg);
    const double v = change.speed.value_or(approach->speed);
    Eigen::Vector3d target = approach->target;
    if (!approach->target_link.empty()) {  // the link's point where the variant's arm starts
      core::Data kinematics(s.model);
      core::forward_kinematics(s.model, kinematics, s.robot.q0);
      const int link = s.model.link_index(approach->target_link);
      target = core::link_pose(s.model, kinematics, link) * approach->target_point;
    }
    o.pose.translation() =
        target + change.offset.value_or(Eigen::Vector3d::Zero()) + approach->distance * d;
    // One measure of the hull against the arm at q0 serves the start's clearance and the stop.
    std::optional<StartClearance> distance;
    if (approach->clearance > 0 || !approach->stop_links.empty())
      distance.emplace(s, *change.clearance_scenes, o);
    const double extra =
        approach->clearance > 0
            ? start_offset(s, o, *distance, o.pose.translation(), d, approach->clearance)
            : 0.0;
    o.pose.translation() += extra * d;
    double travel = approach->travel + extra;
    if (!approach->stop_links.empty())
      travel = travel_before_stop(*distance, *approach, o.pose.translation(), -d, travel);
    o.motion = ObstacleMotion{};
    o.motion.kind = MotionKind::kLinear;
    o.motion.velocity = -v * d;
    o.motion.start_time = approach->start;
    o.motion.stop_time = approach->start + travel / v;
    return;
  }
  if (change.offset) {
    o.pose.translation() += *change.offset;
    for (Eigen::Vector3d& p : o.motion.positions)
      p += *change.offset;
  }
  if (change.speed) {
    const double old_speed = o.motion.velocity.norm();
    o.motion.velocity *= *change.speed / old_speed;
    if (std::isfinite(o.motion.stop_time)) {
      o.motion.stop_time = o.motion.start_time +
                           (o.motion.stop_time - o.motion.start_time) * old_speed / *change.speed;
    }
  }
}

}  // namespace

const char* parameter_key(SweepParameter parameter) {
  switch (parameter) {
    case SweepParameter::kAzimuth:
      return "azimuth_deg";
    case SweepParameter::kElevation:
      return "elevation_deg";
    case SweepParameter::kSpeed:
      return "speed";
    case SweepParameter::kOffset:
      return "offset";
    case SweepParameter::kMesh:
      return "mesh";
    case SweepParameter::kSize:
      return "size";
    case SweepParameter::kRho0:
      return "rho0";
    case SweepParameter::kGain:
      return "gain";
    case SweepParameter::kQ0:
      return "q0";
    case SweepParameter::kLink:
      return "link";
  }
  return "?";
}

Sweep load_sweep(const fs::path& path) {
  return parse_sweep(yaml::read_small_file(path, "sweep", kMaxSweepBytes), path, FileLoaders{});
}

Sweep load_sweep(const fs::path& path, const std::vector<ScenarioOverride>& base_overrides) {
  return parse_sweep(yaml::read_small_file(path, "sweep", kMaxSweepBytes), path, FileLoaders{},
                     base_overrides);
}

Sweep parse_sweep(const std::string& content, const fs::path& path, const FileLoaders& files) {
  return parse_sweep(content, path, files, {});
}

Sweep parse_sweep(const std::string& content, const fs::path& path, const FileLoaders& files,
                  const std::vector<ScenarioOverride>& base_overrides) {
  const std::string file = path.string();
  const YAML::Node root = yaml::parse_document(content, file, kMaxDepth);
  const fs::path base_dir = fs::absolute(path).parent_path();

  Sweep sweep;
  sweep.file = file;
  sweep.content_hash = yaml::fnv1a_hex(content + overrides_text(base_overrides));
  MapReader top(file, root, "");
  sweep.name = top.text("name", path.stem().string());
  if (sweep.name.empty()) top.fail_at_key("name", "expected a non-empty name");
  sweep.description = top.text("description", "");

  if (!top.has("scenario")) top.fail_at_key("scenario", "required: the base scenario file");
  // As given, relative to the sweep file's folder as given (not made absolute): summary.csv
  // holds it, and the same sweep run from clones at different paths gives the same bytes.
  const std::string base_file = resolve(path.parent_path(), top.text("scenario", "")).string();
  try {
    sweep.base = load_scenario(base_file, base_overrides, files);
  } catch (const ScenarioError& e) {
    top.fail_at_key("scenario", e.what());
  }
  const Scenario& base = sweep.base;

  sweep.modes = base.avoidance.modes;
  const YAML::Node modes = top.take("modes");
  if (modes.IsDefined()) sweep.modes = top.mode_list(modes, "modes");

  if (top.has("obstacle")) {
    const std::string name = top.text("obstacle", "");
    sweep.obstacle = -1;
    for (size_t i = 0; i < base.obstacles.size(); ++i) {
      if (base.obstacles[i].name == name) sweep.obstacle = static_cast<int>(i);
    }
    if (sweep.obstacle < 0) {
      top.fail_at_key("obstacle", "no obstacle named '" + name + "' in " + base_file);
    }
  }
  if (top.has("priority")) {
    sweep.priority = core::parse_priority(top.choice("priority", "strict", {"strict", "safety"}));
  }
  sweep.approach = read_approach(top, base, base_file);
  sweep.clearance_scenes = std::make_shared<StartClearanceScenes>();
  read_sample(top, sweep);
  read_parameters(top, sweep, base_file, base_dir, files);
  top.finish();
  return sweep;
}

size_t sweep_size(const Sweep& sweep) {
  if (sweep.random) return static_cast<size_t>(sweep.count);
  size_t size = 1;
  for (const SweepRange& range : sweep.ranges)
    size *= range.values.size();
  return size;
}

std::vector<std::vector<SweepValue>> sweep_points(const Sweep& sweep) {
  const size_t size = sweep_size(sweep);
  std::vector<std::vector<SweepValue>> points(size, std::vector<SweepValue>(sweep.ranges.size()));
  if (!sweep.random) {
    for (size_t i = 0; i < size; ++i) {
      size_t rest = i;
      for (size_t k = sweep.ranges.size(); k-- > 0;) {
        const std::vector<SweepValue>& values = sweep.ranges[k].values;
        points[i][k] = values[rest % values.size()];
        rest /= values.size();
      }
    }
    return points;
  }
  for (size_t k = 0; k < sweep.ranges.size(); ++k) {
    const SweepRange& range = sweep.ranges[k];
    std::seed_seq seeds{static_cast<std::uint32_t>(sweep.seed & 0xffffffffu),
                        static_cast<std::uint32_t>(sweep.seed >> 32),
                        static_cast<std::uint32_t>(range.parameter)};
    std::mt19937_64 rng(seeds);
    for (size_t i = 0; i < size; ++i) {
      const double u = unit_interval(rng);
      if (range.from) {
        SweepValue v;
        v.number = *range.from + (*range.to - *range.from) * u;
        v.cell = number_cell(v.number);
        points[i][k] = v;
      } else {
        const size_t n = range.values.size();
        points[i][k] = range.values[std::min(n - 1, static_cast<size_t>(u * n))];
      }
    }
  }
  return points;
}

Scenario sweep_variant(const Sweep& sweep, const std::vector<SweepValue>& point, size_t index) {
  return sweep_variant(sweep, point, index, FileLoaders{});
}

Scenario sweep_variant(const Sweep& sweep, const std::vector<SweepValue>& point, size_t index,
                       const FileLoaders& files) {
  Scenario s = sweep.base;
  const size_t total = sweep_size(sweep);
  const int width = std::max<int>(4, static_cast<int>(std::to_string(total - 1).size()));
  std::string number = std::to_string(index);
  number.insert(0, static_cast<size_t>(std::max(0, width - static_cast<int>(number.size()))), '0');
  s.name = sweep.name + "_" + number;
  s.avoidance.modes = sweep.modes;
  s.expect.clear();
  if (sweep.priority) s.controller.priority.priority = *sweep.priority;
  const ObstacleChange change = apply_point(sweep, point, s);
  if (!s.obstacles.empty())
    change_obstacle(change, s, files, s.obstacles[static_cast<size_t>(sweep.obstacle)]);
  return s;
}

std::vector<std::string> sweep_columns(const Sweep& sweep) {
  std::vector<std::string> columns;
  for (const SweepRange& range : sweep.ranges)
    columns.push_back(std::string("sweep.") + parameter_key(range.parameter));
  if (sweep.approach) columns.push_back("sweep.travel_m");
  return columns;
}

std::vector<std::string> sweep_cells(const Sweep& sweep, const std::vector<SweepValue>& point,
                                     const Scenario& variant) {
  std::vector<std::string> cells;
  for (const SweepValue& v : point)
    cells.push_back(v.cell);
  if (sweep.approach && !variant.obstacles.empty()) {
    const ObstacleMotion& motion = variant.obstacles[static_cast<size_t>(sweep.obstacle)].motion;
    cells.push_back(number_cell((motion.stop_time - motion.start_time) * motion.velocity.norm()));
  }
  return cells;
}

}  // namespace nsq::app
