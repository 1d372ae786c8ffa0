#pragma once
// A scenario: one experiment read from a YAML file (scenarios/README.md documents every key),
// fully validated and with defaults filled in, so that a run never meets a bad value.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/sim/limit_monitor.hpp"
#include "collision/mesh.hpp"
#include "core/avoidance_controller.hpp"
#include "core/model.hpp"

namespace nsq::app {

/// A scenario file that cannot be run. The message reads `FILE:LINE: key: what was expected`.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using core::AvoidanceMode;

enum class MotionKind { kStatic, kLinear, kWaypoints, kSinusoid };

const char* to_string(MotionKind kind);

/// How an obstacle moves; positions add to the obstacle's initial pose, orientation is kept.
struct ObstacleMotion {
  MotionKind kind = MotionKind::kStatic;
  double start_time = 0.0;  ///< s: linear and sinusoid motions begin here
  double stop_time = std::numeric_limits<double>::infinity();  ///< s: linear motion ends here
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          ///< linear: m/s, base frame
  std::vector<double> times;                            ///< waypoints: s, strictly increasing
  std::vector<Eigen::Vector3d> positions;               ///< waypoints: m, base frame (absolute)
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  ///< sinusoid: m, base frame
  double period = 1.0;                                  ///< sinusoid: s
  double phase = 0.0;                                   ///< sinusoid: rad

  /// Position of the obstacle at time t (s) given its initial position.
  Eigen::Vector3d position(double t, const Eigen::Vector3d& initial) const;
};

struct ObstacleSpec {
  std::string name;
  std::string mesh_path;                                   ///< absolute
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();         ///< per axis
  collision::TriangleMesh mesh;                            ///< loaded and scaled
  std::optional<bool> convex;                              ///< nullopt: decided from the mesh
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< initial pose, base frame
  ObstacleMotion motion;
};

struct RobotSpec {
  std::string urdf;    ///< absolute path
  std::string ee;      ///< end-effector link (primary-task frame)
  Eigen::VectorXd q0;  ///< initial joint positions, rad
  Eigen::VectorXd v0;  ///< initial joint velocities, rad/s
};

struct SimulationSpec {
  double dt = 1e-3;                                        ///< s, control and simulation step
  double duration = 5.0;                                   ///< s
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< m/s², base frame
  double log_rate = 100.0;   ///< Hz, time-series samples per second (≤ 1/dt)
  bool joint_limits = true;  ///< Bullet enforces the URDF position limits
  /// Arm–obstacle contacts as a spring and damper (N/m, N·s/m; stiffness 0: rigid), so that an
  /// obstacle the arm cannot escape pushes it instead of throwing it (WorldOptions).
  double contact_stiffness = 5e3;
  double contact_damping = 500.0;
};

/// Safety priority's planned escape (escape_supervisor.hpp): avoidance.escape and its keys.
struct EscapeSpec {
  bool enabled = true;    ///< under safety priority (strict never plans)
  double horizon = 0.5;   ///< s: the reactive law's prediction and the planned motion
  double check = 0.01;    ///< s between predictions while a link is near
  double margin = 0.005;  ///< m: a prediction below this clearance calls for a plan
};

struct AvoidanceSpec {
  std::vector<AvoidanceMode> modes{AvoidanceMode::kUnprojected, AvoidanceMode::kProjected};
  std::vector<int> links;  ///< model link indices the field acts on (all moving with geometry)
  EscapeSpec escape;
};

/// What runs of the scenario must show (`expect:`), checked by `nsq check`. Each block applies
/// to its modes; a field left unset is not checked.
struct Expectation {
  std::vector<AvoidanceMode> modes;           ///< default: the scenario's avoidance.modes
  std::optional<bool> contact;                ///< true: the obstacle touches the arm; false: never
  std::optional<bool> reaches_zone;           ///< true: a link comes within ρ_0; false: none does
  std::optional<double> min_clearance_above;  ///< m, the run's smallest clearance exceeds this
  std::optional<double> ee_drift_below;       ///< m, largest end-effector position error below
  std::optional<double> ee_rot_drift_below;   ///< rad, largest orientation error below
  std::optional<double> peak_force_below;     ///< N, largest applied avoidance force below
  std::optional<int> max_saturated_steps;     ///< steps with a clamped torque, at most
  /// rad, every joint ends closer than this to the posture q_d (posture_error_final_rad)
  std::optional<double> posture_error_below;
  /// s, recovery_time_s is set and below this (with a posture task: back within 1° of q_d)
  std::optional<double> recovery_time_below;
  int line = 0;  ///< line of the block in the file
};

struct Scenario {
  std::string file;  ///< the scenario file as given
  std::string name;  ///< defaults to the file's stem
  std::string description;
  std::string content_hash;  ///< FNV-1a 64 of the file's bytes, hex
  core::Model model;         ///< the plant: the robot from robot.urdf, with robot.payload
  /// The controller's own model: controller.urdf (default robot.urdf), with
  /// controller.model_error; the same joints as the plant's, in the same order.
  core::Model controller_model;
  /// True when the controller's kinematics may differ from the plant's (controller.urdf given):
  /// the distance sensor then places the links with the plant's.
  bool controller_kinematics_differ = false;
  RobotSpec robot;
  SimulationSpec simulation;
  /// The controller's gains, projector, limits and avoidance field; `mode` is set per run.
  core::ControllerOptions controller;
  AvoidanceSpec avoidance;
  std::vector<ObstacleSpec> obstacles;
  std::vector<Expectation> expect;  ///< empty: the file states no expectations
  PlantLimits plant_limits;         ///< what the plant checks (robot.limits; URDF, PANDA.md)
};

/// Reads and validates a scenario file: unknown keys, wrong types, out-of-range values,
/// missing or unusable URDF and mesh files are ScenarioErrors `FILE:LINE: key: expected`.
/// Paths in the file are relative to the file's folder.
Scenario load_scenario(const std::filesystem::path& file);

}  // namespace nsq::app
