#pragma once
// The scenario keys of the robot's limits and of the mechanisms that keep them (issue 14):
// robot.limits and robot.payload (the plant), controller.limits (the null space's bounds).
// scenarios/README.md documents each key.

#include "app/files/yaml_reader.hpp"
#include "app/sim/limit_monitor.hpp"
#include "core/avoidance_controller.hpp"
#include "core/model.hpp"

namespace nsq::app {

using yaml::MapReader;

/// robot.limits: {acceleration: [n] rad/s², torque_rate: number or [n] N·m/s}. Defaults: the
/// Panda's accelerations (PANDA.md §1.3) for a Panda, none otherwise; 1000 N·m/s (the FCI's).
/// Positions and velocities are the URDF's.
PlantLimits read_plant_limits(MapReader& robot, const core::Model& model);

/// robot.payload: {mass: kg, com: [x, y, z] m in the end effector's frame, inertia: [ixx, iyy,
/// izz] kg·m² about the COM}; a mass of 0 (the default) is no payload.
core::Inertial read_payload(MapReader& robot);

/// controller.limits: {velocity: fraction, acceleration: fraction, position: margin rad,
/// torque_rate: N·m/s, horizon: s}; `false` switches one off. The bounds come from `plant`.
core::JointLimitOptions read_controller_limits(MapReader& controller, const PlantLimits& plant,
                                               double dt);

}  // namespace nsq::app
