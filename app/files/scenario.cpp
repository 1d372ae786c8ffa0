#include "app/files/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "app/files/file_loaders.hpp"
#include "app/files/limits_reader.hpp"
#include "app/files/posture_reader.hpp"
#include "app/files/projector_stiffness.hpp"
#include "app/files/scenario_overrides.hpp"
#include "app/files/yaml_reader.hpp"
#include "collision/scene.hpp"
#include "core/model_perturbation.hpp"
#include "core/spatial.hpp"
#include "core/urdf_loader.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxScenarioBytes = 1u << 20;  // 1 MiB: a scenario is a few KiB
constexpr int kMaxDepth = 32;                           // nesting levels of the document
constexpr size_t kMaxObstacles = 64;                    // each is a mesh loaded and queried
constexpr double kMaxGravity = 100.0;                   // m/s^2, ten times the Earth's

using yaml::describe;
using yaml::fnv1a_hex;
using yaml::MapReader;

const auto positive = [](double x) { return x > 0; };
constexpr double kMaxObstacleSpeed = 10.0;  // m/s
const auto non_negative = [](double x) { return x >= 0; };

fs::path resolve(const fs::path& base, const std::string& relative) {
  const fs::path path(relative);
  return path.is_absolute() ? path : (base / path).lexically_normal();
}

Eigen::Isometry3d read_pose(MapReader& reader, const std::string& key) {
  const YAML::Node value = reader.take(key);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (!value.IsDefined()) return pose;
  MapReader pose_reader(reader.file(), value, reader.qualified(key));
  pose.translation() = pose_reader.vector3("position", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = pose_reader.vector3("rpy", Eigen::Vector3d::Zero());
  pose.linear() = core::rpy_rotation(rpy.x(), rpy.y(), rpy.z());
  pose_reader.finish();
  return pose;
}

ObstacleMotion read_motion(MapReader& reader) {
  ObstacleMotion motion;
  const YAML::Node value = reader.take("motion");
  if (!value.IsDefined()) return motion;
  MapReader m(reader.file(), value, reader.qualified("motion"));
  const std::string type =
      m.choice("type", "static", {"static", "linear", "waypoints", "sinusoid"});
  if (type == "static") {
    motion.kind = MotionKind::kStatic;
  } else if (type == "linear") {
    motion.kind = MotionKind::kLinear;
    if (!m.has("velocity"))
      m.fail_at_key("velocity", "required for a linear motion (m/s, [x, y, z])");
    motion.velocity = m.vector3("velocity", Eigen::Vector3d::Zero());
    // Faster than any arm could answer within a tick of ρ_0: no physics to simulate.
    if (!(motion.velocity.norm() <= kMaxObstacleSpeed)) {
      m.fail_at_key("velocity", "a speed of at most 10 m/s");
    }
    motion.start_time = m.number("start", 0.0, non_negative, "a time >= 0 (s)");
    motion.stop_time = m.number(
        "stop", std::numeric_limits<double>::infinity(),
        [&](double t) { return t > motion.start_time; }, "a time after start (s)");
  } else if (type == "waypoints") {
    motion.kind = MotionKind::kWaypoints;
    const YAML::Node points = m.take("points");
    if (!points.IsDefined()) m.fail_at_key("points", "required: a list of {t, position}");
    if (!points.IsSequence() || points.size() == 0) {
      m.fail(points, "points",
             "expected a non-empty list of {t, position}, got " + describe(points));
    }
    for (size_t i = 0; i < points.size(); ++i) {
      MapReader p(reader.file(), points[i], m.qualified("points") + "[" + std::to_string(i) + "]");
      if (!p.has("t")) p.fail_at_key("t", "required: the waypoint's time (s)");
      const double t = p.number("t", 0.0, non_negative, "a time >= 0 (s)");
      if (!motion.times.empty() && !(t > motion.times.back())) {
        p.fail_at_key("t", "expected times in increasing order, got " + std::to_string(t) +
                               " after " + std::to_string(motion.times.back()));
      }
      if (!p.has("position")) p.fail_at_key("position", "required: [x, y, z] in m");
      const Eigen::Vector3d position = p.vector3("position", Eigen::Vector3d::Zero());
      if (!motion.times.empty() && !((position - motion.positions.back()).norm() <=
                                     kMaxObstacleSpeed * (t - motion.times.back()))) {
        p.fail_at_key("position", "a path of at most 10 m/s from the waypoint before");
      }
      motion.times.push_back(t);
      motion.positions.push_back(position);
      p.finish();
    }
  } else {
    motion.kind = MotionKind::kSinusoid;
    if (!m.has("amplitude")) m.fail_at_key("amplitude", "required for a sinusoid (m, [x, y, z])");
    motion.amplitude = m.vector3("amplitude", Eigen::Vector3d::Zero());
    motion.period = m.number("period", 1.0, positive, "a period > 0 (s)");
    if (!(2 * M_PI * motion.amplitude.norm() / motion.period <= kMaxObstacleSpeed)) {
      m.fail_at_key("amplitude", "a peak speed 2 pi |amplitude| / period of at most 10 m/s");
    }
    motion.phase = m.number("phase", 0.0);
    motion.start_time = m.number("start", 0.0, non_negative, "a time >= 0 (s)");
  }
  m.finish();
  return motion;
}

// One `expect` block: the checks `nsq check` applies to runs of the listed modes.
Expectation read_expectation(const std::string& file, const YAML::Node& node,
                             const std::string& path,
                             const std::vector<AvoidanceMode>& default_modes) {
  MapReader r(file, node, path);
  Expectation e;
  e.line = node.Mark().line + 1;
  e.modes = default_modes;
  const YAML::Node modes = r.take("modes");
  if (modes.IsDefined()) e.modes = r.mode_list(modes, "modes");
  // Absent keys are taken too, so that an unknown key's message lists every allowed one.
  const auto optional_bool = [&](const std::string& key) -> std::optional<bool> {
    r.take(key);
    if (!r.has(key)) return std::nullopt;
    return r.boolean(key, false);
  };
  const auto optional_number = [&](const std::string& key, const std::function<bool(double)>& ok,
                                   const std::string& expected) -> std::optional<double> {
    r.take(key);
    if (!r.has(key)) return std::nullopt;
    return r.number(key, 0.0, ok, expected);
  };
  e.contact = optional_bool("contact");
  e.reaches_zone = optional_bool("reaches_zone");
  e.min_clearance_above = optional_number("min_clearance_above", nullptr, "a distance (m)");
  e.ee_drift_below = optional_number("ee_drift_below", positive, "a distance > 0 (m)");
  e.ee_rot_drift_below = optional_number("ee_rot_drift_below", positive, "an angle > 0 (rad)");
  e.peak_force_below = optional_number("peak_force_below", positive, "a force > 0 (N)");
  if (const auto steps = optional_number(
          "max_saturated_steps", [](double x) { return x >= 0 && x == std::floor(x) && x < 2e9; },
          "a whole number >= 0")) {
    e.max_saturated_steps = static_cast<int>(*steps);
  }
  e.posture_error_below = optional_number("posture_error_below", positive, "an angle > 0 (rad)");
  e.recovery_time_below = optional_number("recovery_time_below", positive, "a time > 0 (s)");
  if (!e.contact && !e.reaches_zone && !e.min_clearance_above && !e.ee_drift_below &&
      !e.ee_rot_drift_below && !e.peak_force_below && !e.max_saturated_steps &&
      !e.posture_error_below && !e.recovery_time_below) {
    r.fail(node, "",
           "expected at least one check (contact, reaches_zone, min_clearance_above, "
           "ee_drift_below, ee_rot_drift_below, peak_force_below, max_saturated_steps, "
           "posture_error_below, recovery_time_below)");
  }
  r.finish();
  return e;
}

// A top-level section, read strictly; an absent one reads as an empty mapping (all defaults).
MapReader section(MapReader& top, const std::string& key) {
  const YAML::Node node = top.take(key);
  return MapReader(top.file(), node.IsDefined() ? node : YAML::Node(YAML::NodeType::Map), key);
}

// simulation: dt, duration, gravity, log_rate, joint_limits, contact_stiffness, contact_damping.
SimulationSpec read_simulation(MapReader& top) {
  MapReader r = section(top, "simulation");
  SimulationSpec sim;
  sim.dt = r.number(
      "dt", sim.dt, [](double x) { return x > 0 && x <= 0.01; }, "a step in (0, 0.01] s");
  sim.duration = r.number("duration", sim.duration, positive, "a duration > 0 (s)");
  sim.gravity = r.vector3("gravity", sim.gravity);
  if (sim.gravity.norm() > kMaxGravity) {
    r.fail_at_key("gravity", "expected a gravity of at most " + std::to_string(kMaxGravity) +
                                 " m/s^2 in magnitude");
  }
  sim.log_rate = r.number(
      "log_rate", sim.log_rate, [&](double x) { return x > 0 && x <= 1.0 / sim.dt + 1e-9; },
      "a rate in (0, 1/dt] Hz");
  sim.joint_limits = r.boolean("joint_limits", sim.joint_limits);
  sim.contact_stiffness = r.number(
      "contact_stiffness", sim.contact_stiffness, [](double x) { return x >= 0 && x <= 1e9; },
      "a stiffness in [0, 1e9] N/m (0: rigid contacts)");
  sim.contact_damping = r.number(
      "contact_damping", sim.contact_damping, [](double x) { return x >= 0 && x <= 1e7; },
      "a damping in [0, 1e7] N s/m");
  if (sim.duration / sim.dt > 1e8) r.fail_at_key("duration", "more than 1e8 steps of dt");
  r.finish();
  return sim;
}

// What the controller needs of the robot, failing at robot.ee or robot.urdf: every joint moves
// the end effector (a serial chain), more of them than the 6-D primary task uses (or there is
// no null space to avoid in), each moves some mass (or the joint-space inertia is singular: no
// torque control), and the collision meshes load (so that a broken one fails here, not in a
// run).
void check_robot(const MapReader& r, const core::Model& model, const RobotSpec& robot, int ee,
                 const FileLoaders& files) {
  const int ee_joint = model.links[ee].joint;
  const std::vector<int> none;
  const std::vector<int>& chain = ee_joint >= 0 ? model.supports[ee_joint] : none;
  for (int j = 0; j < model.nq(); ++j) {
    if (std::find(chain.begin(), chain.end(), j) == chain.end()) {
      r.fail_at_key("ee", robot.urdf + ": not a serial chain to '" + robot.ee + "': joint '" +
                              model.joints[j].name + "' does not move it");
    }
  }
  if (model.nq() <= 6) {
    r.fail_at_key("urdf", robot.urdf + ": no redundancy for the 6-D primary task: " +
                              std::to_string(model.nq()) + " joints move '" + robot.ee +
                              "', at least 7 are needed for a null space");
  }
  const std::string missing = core::missing_mass(model);
  if (!missing.empty()) r.fail_at_key("urdf", robot.urdf + ": " + missing);
  try {
    files.link_meshes(model);
  } catch (const collision::MeshError& e) {
    r.fail_at_key("urdf", e.what());
  }
}

// robot.q0 inside the joint limits; absent: the middle of each limited joint's range.
Eigen::VectorXd read_q0(MapReader& r, const core::Model& model) {
  const YAML::Node q0 = r.take("q0");
  Eigen::VectorXd q(model.nq());
  if (!q0.IsDefined()) {
    for (int i = 0; i < model.nq(); ++i) {
      const core::Joint& j = model.joints[i];
      q[i] = std::isfinite(j.lower) ? 0.5 * (j.lower + j.upper) : 0.0;
    }
    return q;
  }
  q = r.vector_of(q0, "q0", model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const core::Joint& j = model.joints[i];
    if (q[i] < j.lower || q[i] > j.upper) {
      r.fail(q0[i], "q0",
             "joint " + j.name + " = " + std::to_string(q[i]) + " is outside its limits [" +
                 std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]");
    }
  }
  return q;
}

// robot.v0 within the velocity limits; absent: at rest.
Eigen::VectorXd read_v0(MapReader& r, const core::Model& model) {
  const YAML::Node v0 = r.take("v0");
  const Eigen::VectorXd v =
      v0.IsDefined() ? r.vector_of(v0, "v0", model.nq()) : Eigen::VectorXd::Zero(model.nq()).eval();
  for (int i = 0; i < model.nq(); ++i) {
    const core::Joint& j = model.joints[i];
    if (j.velocity_limit > 0 && std::abs(v[i]) > j.velocity_limit) {
      r.fail(v0[i], "v0",
             "joint " + j.name + " = " + std::to_string(v[i]) + " exceeds its velocity limit " +
                 std::to_string(j.velocity_limit));
    }
  }
  return v;
}

// robot: urdf, ee, q0, v0. Loads the model into s.model.
// robot.locked: {JOINT: value} for joints off the chain to robot.ee (rad or m).
std::map<std::string, double> read_locked(MapReader& reader) {
  std::map<std::string, double> locked;
  const YAML::Node node = reader.take("locked");
  if (!node.IsDefined() || node.IsNull()) return locked;
  if (!node.IsMap()) reader.fail(node, "locked", "expected a mapping {JOINT: value}");
  for (const auto& entry : node) {
    const std::string joint = entry.first.as<std::string>();
    locked[joint] = reader.number_of(
        entry.second, "locked." + joint, [](double x) { return std::isfinite(x); },
        "a finite joint value (rad or m)");
  }
  return locked;
}

// robot: urdf, ee, locked, q0, v0. The model is the chain to ee; the other joints are locked
// (robot.locked or 0).
void read_robot(MapReader& top, const fs::path& base, const FileLoaders& files, Scenario& s) {
  MapReader r = section(top, "robot");
  const std::string urdf = r.text("urdf", std::string(NSQ_ASSETS_DIR) + "/panda/panda.urdf");
  s.robot.urdf = resolve(base, urdf).string();
  core::UrdfOptions urdf_options;
  urdf_options.ee = r.text("ee", "");
  urdf_options.locked = read_locked(r);
  try {
    s.model = files.urdf(s.robot.urdf, urdf_options);
  } catch (const core::ModelError& e) {
    const std::string what = e.what();
    const bool about_lock = what.find("locked joint '") != std::string::npos;
    const bool about_ee = what.find("(the end effector)") != std::string::npos;
    r.fail_at_key(about_lock ? "locked" : about_ee ? "ee" : "urdf", what);
  }
  const core::Model& model = s.model;
  s.robot.ee = model.links[model.last_link()].name;
  const int ee = model.link_index(s.robot.ee);
  check_robot(r, model, s.robot, ee, files);
  s.robot.q0 = read_q0(r, model);
  s.robot.v0 = read_v0(r, model);
  s.plant_limits = read_plant_limits(r, model);
  const core::Inertial payload = read_payload(r);
  s.controller_model = s.model;  // before the payload: the controller does not know it
  if (payload.mass > 0) s.model = core::with_payload(s.model, ee, payload);
  r.finish();
}

// The plant's reduction (its end effector, the values of its locked joints) for another
// description of the same robot, controller.urdf; mimic joints follow their masters.
core::UrdfOptions plant_chain(const Scenario& s) {
  core::UrdfOptions options;
  options.ee = s.robot.ee;
  for (const core::LockedJoint& locked : s.model.locked) {
    if (locked.mimics.empty()) options.locked[locked.name] = locked.value;
  }
  return options;
}

// controller.urdf (the controller's own model, default the plant's without its payload) and
// controller.model_error / model_error_seed (its masses and inertias off by up to that share).
void read_controller_model(MapReader& r, const fs::path& base, const FileLoaders& files,
                           Scenario& s) {
  const YAML::Node urdf = r.take("urdf");
  if (urdf.IsDefined()) {
    if (!urdf.IsScalar()) r.fail(urdf, "urdf", "expected a path, got " + describe(urdf));
    const std::string path = resolve(base, urdf.Scalar()).string();
    try {
      s.controller_model = files.urdf(path, plant_chain(s));
    } catch (const core::ModelError& e) {
      r.fail(urdf, "urdf", e.what());
    }
    const std::string missing = core::missing_mass(s.controller_model);
    if (!missing.empty()) r.fail(urdf, "urdf", path + ": " + missing);
    const core::Model& own = s.controller_model;
    bool same = own.nq() == s.model.nq() && own.link_index(s.robot.ee) >= 0;
    for (int i = 0; same && i < own.nq(); ++i)
      same = own.joints[i].name == s.model.joints[i].name;
    if (!same) {
      r.fail(urdf, "urdf",
             path +
                 ": the controller's model must have the plant's joints, in the same order, "
                 "and its end-effector link '" +
                 s.robot.ee + "'");
    }
    s.controller_kinematics_differ = true;
  }
  const double error = r.number(
      "model_error", 0.0, [](double x) { return x >= 0 && x <= 0.5; },
      "a relative mass and inertia error in [0, 0.5]");
  const double seed = r.number(
      "model_error_seed", 1, [](double x) { return x >= 0 && x < 9e15 && x == std::floor(x); },
      "an integer seed >= 0");
  if (error > 0) {
    s.controller_model =
        core::with_mass_error(s.controller_model, error, static_cast<std::uint64_t>(seed));
  }
}

// controller: kp_position, kd_position, kp_orientation, kd_orientation, projector,
// null_damping, null_inertia_damping, cancel_bias, torque_limits (default: the URDF's effort
// limits), limits, urdf, model_error, model_error_seed, posture. Gains beyond what a 1 kHz loop can
// realise (stiffness 1e6 1/s², damping 1e4 1/s) make the physics meaningless: refused.
core::ControllerOptions read_controller(MapReader& top, const fs::path& base,
                                        const FileLoaders& files, Scenario& s) {
  const core::Model& model = s.model;
  MapReader r = section(top, "controller");
  core::ControllerOptions c;
  c.gravity = s.simulation.gravity;
  const auto stiffness = [](double x) { return x > 0 && x <= 1e6; };
  const auto damping = [](double x) { return x >= 0 && x <= 1e4; };
  c.kp_position =
      r.number("kp_position", c.kp_position, stiffness, "a stiffness in (0, 1e6] (1/s^2)");
  c.kd_position = r.number("kd_position", c.kd_position, damping, "a damping in [0, 1e4] (1/s)");
  c.kp_orientation =
      r.number("kp_orientation", c.kp_orientation, stiffness, "a stiffness in (0, 1e6] (1/s^2)");
  c.kd_orientation =
      r.number("kd_orientation", c.kd_orientation, damping, "a damping in [0, 1e4] (1/s)");
  const ProjectorChoice projector = read_projector(r, model.nq());
  c.projector = projector.kind;
  c.projector_options = projector.options;
  c.null_damping =
      r.number("null_damping", c.null_damping, damping, "a damping in [0, 1e4] (N m s/rad)");
  c.null_inertia_damping =
      r.number("null_inertia_damping", c.null_inertia_damping, damping, "a rate in [0, 1e4] (1/s)");
  c.cancel_bias = r.boolean("cancel_bias", c.cancel_bias);
  const YAML::Node limits = r.take("torque_limits");
  c.torque_limits = limits.IsDefined() ? r.vector_of(limits, "torque_limits", model.nq(), positive,
                                                     "a torque limit > 0 (N m)")
                                       : model.effort_limits();
  for (int i = 0; i < model.nq(); ++i) {
    if (!(c.torque_limits[i] > 0)) {
      r.fail_at_key("torque_limits", "joint " + model.joints[i].name +
                                         " has no effort limit in the URDF; give one here");
    }
  }
  c.limits = read_controller_limits(r, s.plant_limits, s.simulation.dt);
  read_controller_model(r, base, files, s);
  c.posture = read_controller_posture(r, model, s.robot.q0);
  r.finish();
  return c;
}

// avoidance.links: moving links with collision geometry; absent: all of them.
std::vector<int> read_avoidance_links(MapReader& r, const core::Model& model,
                                      const std::string& urdf) {
  std::vector<int> indices;
  const YAML::Node links = r.take("links");
  if (!links.IsDefined()) {
    for (int i = 0; i < static_cast<int>(model.links.size()); ++i) {
      if (!model.links[i].collisions.empty() && model.links[i].joint >= 0) indices.push_back(i);
    }
    return indices;
  }
  if (!links.IsSequence() || links.size() == 0) {
    r.fail(links, "links", "expected a non-empty list of link names, got " + describe(links));
  }
  for (const YAML::Node& l : links) {
    if (!l.IsScalar()) r.fail(l, "links", "expected a link name, got " + describe(l));
    const int index = model.link_index(l.Scalar());
    if (index < 0) r.fail(l, "links", "no link named '" + l.Scalar() + "' in " + urdf);
    if (model.links[index].collisions.empty()) {
      r.fail(l, "links", "link '" + l.Scalar() + "' has no collision geometry");
    }
    if (model.links[index].joint < 0) {
      r.fail(l, "links", "link '" + l.Scalar() + "' does not move (it is on the base)");
    }
    indices.push_back(index);
  }
  return indices;
}

// avoidance: modes, gain, rho_min, rho0, priority and its distances and yield, sign_band,
// links. The field's and the priority's parameters go into s.controller.
void read_avoidance(MapReader& top, Scenario& s) {
  MapReader r = section(top, "avoidance");
  core::RepulsiveFieldOptions& field = s.controller.field;
  const YAML::Node modes = r.take("modes");
  if (modes.IsDefined()) s.avoidance.modes = r.mode_list(modes, "modes");
  field.gain = r.number(
      "gain", field.gain, [](double x) { return x > 0 && x <= 10; }, "a gain in (0, 10] (N m^2)");
  field.rho_min = r.number("rho_min", field.rho_min, positive, "a distance > 0 (m)");
  field.rho0 = r.number(
      "rho0", field.rho0, [&](double x) { return x > field.rho_min; },
      "a distance greater than rho_min = " + std::to_string(field.rho_min) + " (m)");
  core::PriorityOptions& priority = s.controller.priority;
  priority.priority = *core::parse_priority(r.choice("priority", "strict", {"strict", "safety"}));
  priority.critical_distance = r.number(
      "critical_distance", priority.critical_distance,
      [&](double x) { return x > 0 && x <= field.rho0; }, "a distance in (0, rho0] (m)");
  priority.transition = r.number(
      "transition", std::min(priority.transition, priority.critical_distance),
      [&](double x) { return x > 0 && x <= priority.critical_distance; },
      "a width in (0, critical_distance] (m)");
  priority.yield_acceleration = r.number(
      "yield_acceleration", priority.yield_acceleration, [](double x) { return x > 0 && x <= 100; },
      "an acceleration in (0, 100] (m/s^2)");
  priority.yield_bandwidth = r.number(
      "yield_bandwidth", priority.yield_bandwidth, [](double x) { return x > 0 && x <= 1000; },
      "a bandwidth in (0, 1000] (1/s)");
  priority.yield_speed = r.number(
      "yield_speed", priority.yield_speed, [](double x) { return x > 0 && x <= 10; },
      "a speed in (0, 10] (m/s)");
  priority.task_share = r.number(
      "yield_task_share", priority.task_share, [](double x) { return x >= 0 && x <= 1; },
      "a share in [0, 1] (1: the task is never scaled)");
  priority.yield_task_floor = r.number(
      "yield_task_floor", priority.yield_task_floor, [](double x) { return x >= 0 && x <= 1; },
      "a share in [0, 1] (1: the yield gets only the room the task leaves)");
  priority.per_element = r.boolean("yield_per_element", priority.per_element);
  priority.yield_joint_bounds = r.boolean("yield_joint_bounds", priority.yield_joint_bounds);
  EscapeSpec& escape = s.avoidance.escape;
  escape.enabled = r.boolean("escape", escape.enabled);
  escape.horizon = r.number(
      "escape_horizon", escape.horizon, [](double x) { return x >= 0.05 && x <= 2; },
      "a horizon in [0.05, 2] (s)");
  escape.check = r.number(
      "escape_check", escape.check,
      [&](double x) { return x >= s.simulation.dt && x <= escape.horizon; },
      "an interval in [simulation.dt, escape_horizon] (s)");
  escape.margin = r.number(
      "escape_margin", escape.margin,
      [&](double x) { return x >= 0 && x < priority.critical_distance; },
      "a clearance in [0, critical_distance) (m)");
  double& band = s.controller.projection.sign_band;
  band = r.number(
      "sign_band", band, [](double x) { return x >= 0 && x <= 1; }, "a cosine in [0, 1]");
  s.avoidance.links = read_avoidance_links(r, s.model, s.robot.urdf);
  r.finish();
}

// secondary_task (optional): link, point, axis, kind, amplitude, period, start_time, kp, kv,
// into s.controller.tracking.
void read_secondary_task(MapReader& top, Scenario& s) {
  const YAML::Node node = top.take("secondary_task");
  if (!node.IsDefined()) return;
  MapReader r(top.file(), node, "secondary_task");
  const core::Model& model = s.model;
  core::TrackingTaskOptions& task = s.controller.tracking;
  if (!r.has("link")) r.fail_at_key("link", "required: the link carrying the point");
  const std::string link = r.text("link", "");
  task.link = model.link_index(link);
  if (task.link < 0) r.fail_at_key("link", "no link named '" + link + "' in " + s.robot.urdf);
  if (model.links[task.link].joint < 0) {
    r.fail_at_key("link", "link '" + link + "' does not move (it is on the base)");
  }
  task.point = r.vector3("point", task.point);
  const std::string axis = r.choice("axis", "z", {"x", "y", "z"});
  task.axis = axis == "x"   ? Eigen::Vector3d::UnitX()
              : axis == "y" ? Eigen::Vector3d::UnitY()
                            : Eigen::Vector3d::UnitZ();
  task.profile = r.choice("kind", "step", {"step", "sine"}) == "step" ? core::TargetProfile::kStep
                                                                      : core::TargetProfile::kSine;
  task.amplitude = r.number(
      "amplitude", task.amplitude, [](double x) { return x != 0 && std::abs(x) <= 0.5; },
      "a non-zero offset with |amplitude| <= 0.5 (m)");
  task.period = r.number("period", task.period, positive, "a period > 0 (s)");
  const double duration = s.simulation.duration;
  task.start_time = r.number(
      "start_time", task.start_time, [&](double x) { return x >= 0 && x < duration; },
      "a time in [0, simulation.duration = " + std::to_string(duration) + ") (s)");
  task.kp = r.number(
      "kp", task.kp, [](double x) { return x > 0 && x <= 1e7; }, "a stiffness in (0, 1e7] (N/m)");
  task.kv = r.number(
      "kv", task.kv, [](double x) { return x >= 0 && x <= 1e5; }, "a damping in [0, 1e5] (N s/m)");
  r.finish();
}

// One obstacle: name, mesh, scale, convex, pose, motion. `names` holds the earlier obstacles'.
ObstacleSpec read_obstacle(MapReader& r, size_t index, const fs::path& base,
                           const FileLoaders& files, std::set<std::string>& names) {
  ObstacleSpec o;
  o.name = r.text("name", "obstacle" + std::to_string(index));
  if (!names.insert(o.name).second) {
    r.fail_at_key("name", "duplicate obstacle name '" + o.name + "'");
  }
  if (!r.has("mesh")) r.fail_at_key("mesh", "required: the obstacle's mesh file");
  o.mesh_path = resolve(base, r.text("mesh", "")).string();
  const YAML::Node scale = r.take("scale");
  if (scale.IsDefined()) {
    if (scale.IsScalar()) {
      o.scale = Eigen::Vector3d::Constant(r.number_of(scale, "scale", positive, "a scale > 0"));
    } else {
      o.scale = r.vector_of(scale, "scale", 3, positive, "a scale > 0");
    }
  }
  if (r.has("convex")) o.convex = r.boolean("convex", true);
  o.pose = read_pose(r, "pose");
  o.motion = read_motion(r);
  try {
    collision::MeshLoadOptions options;
    options.scale = o.scale;
    o.mesh = files.mesh(o.mesh_path, options);
  } catch (const collision::MeshError& e) {
    r.fail_at_key("mesh", e.what());
  }
  r.finish();
  return o;
}

// obstacles (optional): a list of at most kMaxObstacles, names unique.
std::vector<ObstacleSpec> read_obstacles(MapReader& top, const fs::path& base,
                                         const FileLoaders& files) {
  std::vector<ObstacleSpec> obstacles;
  const YAML::Node node = top.take("obstacles");
  if (!node.IsDefined()) return obstacles;
  if (!node.IsSequence()) {
    top.fail(node, "obstacles", "expected a list of obstacles, got " + describe(node));
  }
  if (node.size() > kMaxObstacles) {
    top.fail(node, "obstacles",
             "expected at most " + std::to_string(kMaxObstacles) + " obstacles, got " +
                 std::to_string(node.size()));
  }
  std::set<std::string> names;
  for (size_t i = 0; i < node.size(); ++i) {
    MapReader r(top.file(), node[i], "obstacles[" + std::to_string(i) + "]");
    obstacles.push_back(read_obstacle(r, i, base, files, names));
  }
  return obstacles;
}

// expect (optional): one mapping of checks, or a list of them.
std::vector<Expectation> read_expectations(MapReader& top,
                                           const std::vector<AvoidanceMode>& modes) {
  std::vector<Expectation> expect;
  const YAML::Node node = top.take("expect");
  if (!node.IsDefined()) return expect;
  if (node.IsSequence()) {
    if (node.size() == 0) top.fail(node, "expect", "expected a non-empty list of checks");
    for (size_t i = 0; i < node.size(); ++i) {
      expect.push_back(
          read_expectation(top.file(), node[i], "expect[" + std::to_string(i) + "]", modes));
    }
  } else if (node.IsMap()) {
    expect.push_back(read_expectation(top.file(), node, "expect", modes));
  } else {
    top.fail(node, "expect",
             "expected a mapping of checks or a list of them, got " + describe(node));
  }
  return expect;
}

}  // namespace

const char* to_string(MotionKind kind) {
  switch (kind) {
    case MotionKind::kStatic:
      return "static";
    case MotionKind::kLinear:
      return "linear";
    case MotionKind::kWaypoints:
      return "waypoints";
    case MotionKind::kSinusoid:
      return "sinusoid";
  }
  return "?";
}

Eigen::Vector3d ObstacleMotion::position(double t, const Eigen::Vector3d& initial) const {
  switch (kind) {
    case MotionKind::kStatic:
      return initial;
    case MotionKind::kLinear: {
      const double moving = std::clamp(t, start_time, stop_time) - start_time;
      return initial + velocity * moving;
    }
    case MotionKind::kWaypoints: {
      if (t <= times.front()) return positions.front();
      for (size_t i = 1; i < times.size(); ++i) {
        if (t <= times[i]) {
          const double s = (t - times[i - 1]) / (times[i] - times[i - 1]);
          return positions[i - 1] + s * (positions[i] - positions[i - 1]);
        }
      }
      return positions.back();
    }
    case MotionKind::kSinusoid: {
      if (t < start_time) return initial + amplitude * std::sin(phase);
      return initial + amplitude * std::sin(2 * M_PI * (t - start_time) / period + phase);
    }
  }
  return initial;
}

namespace {

// parse_scenario with overrides applied to the document (scenario_overrides.hpp).
Scenario parse_with_overrides(const std::string& content, const std::filesystem::path& path,
                              const FileLoaders& files,
                              const std::vector<ScenarioOverride>& overrides) {
  const std::string file = path.string();
  YAML::Node root = yaml::parse_document(content, file, kMaxDepth);
  apply_overrides(root, overrides, file);
  const fs::path base = fs::absolute(path).parent_path();

  Scenario s;
  s.file = file;
  s.content_hash = fnv1a_hex(content + overrides_text(overrides));
  MapReader top(file, root, "");
  s.name = top.text("name", path.stem().string());
  if (s.name.empty()) top.fail_at_key("name", "expected a non-empty name");
  s.description = top.text("description", "");
  // The sections in the order their checks depend on each other: the simulation's durations
  // bound the motions and the task's start, the robot's links are what the rest names.
  s.simulation = read_simulation(top);
  read_robot(top, base, files, s);
  s.controller = read_controller(top, base, files, s);
  read_avoidance(top, s);
  read_secondary_task(top, s);
  s.obstacles = read_obstacles(top, base, files);
  s.expect = read_expectations(top, s.avoidance.modes);
  top.finish();
  return s;
}

}  // namespace

Scenario parse_scenario(const std::string& content, const std::filesystem::path& path,
                        const FileLoaders& files) {
  return parse_with_overrides(content, path, files, {});
}

Scenario load_scenario(const std::filesystem::path& path, const FileLoaders& files) {
  return parse_scenario(yaml::read_small_file(path, "scenario", kMaxScenarioBytes), path, files);
}

Scenario load_scenario(const std::filesystem::path& path,
                       const std::vector<ScenarioOverride>& overrides, const FileLoaders& files) {
  return parse_with_overrides(yaml::read_small_file(path, "scenario", kMaxScenarioBytes), path,
                              files, overrides);
}

Scenario load_scenario(const std::filesystem::path& path) {
  return load_scenario(path, FileLoaders{});
}

}  // namespace nsq::app
