#pragma once
// What the plant tells on the controller (DESIGN.md §10): every tick, Bullet's joint positions,
// velocities and accelerations and the commanded torque's rate are checked against the robot's
// limits, and the first limit a real Panda would have stopped on is kept as the run's reflex.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "core/model.hpp"

namespace nsq::app {

/// The limits the plant checks; an empty vector is not checked (its ratio stays unset).
struct PlantLimits {
  Eigen::VectorXd lower, upper;  ///< rad, position limits (the URDF's)
  Eigen::VectorXd velocity;      ///< rad/s (the URDF's)
  Eigen::VectorXd acceleration;  ///< rad/s² (PANDA.md §1.3 or robot.limits.acceleration)
  Eigen::VectorXd torque_rate;   ///< N·m/s (1000 for the Panda's FCI, robot.limits.torque_rate)
};

/// The Panda's acceleration limits, rad/s² (PANDA.md §1.3, franka docs'
/// control-parameters-joint-panda.csv); empty unless `model` is a Panda (joints panda_joint1–7).
Eigen::VectorXd panda_acceleration_limits(const core::Model& model);

/// A limit a real arm would have stopped on (libfranka's joint_position_limits_violation,
/// joint_velocity_violation and controller_torque_discontinuity under torque control).
struct Reflex {
  std::string limit;  ///< "position", "velocity" or "torque_rate"
  std::string joint;  ///< the joint's name
  double time_s = 0.0;
  double value = 0.0;  ///< the measured value (rad, rad/s or N·m/s)
  double bound = 0.0;  ///< the limit it broke
};

class LimitMonitor {
 public:
  /// `tau_start` is the torque before the first tick (the robot's own gravity compensation).
  LimitMonitor(const core::Model& model, PlantLimits limits, double dt,
               const Eigen::VectorXd& tau_start);

  /// One tick at time t: the state Bullet reported at its start (q, q̇) and the torque
  /// commanded in it. Accelerations are the change of q̇ over the step before.
  void observe(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
               const Eigen::VectorXd& tau);

  /// Largest |q̇_i| / q̇_max,i over joints and ticks (unset without velocity limits).
  std::optional<double> max_speed_ratio() const { return speed_; }
  std::optional<double> max_accel_ratio() const { return accel_; }
  std::optional<double> max_torque_rate_ratio() const { return rate_; }
  /// Ticks in which some position, velocity or torque-rate limit was broken.
  long violation_steps() const { return violations_; }
  const std::optional<Reflex>& reflex() const { return reflex_; }

 private:
  void check(double t, const char* limit, int joint, double value, double bound, bool& broken);

  const core::Model& model_;
  PlantLimits limits_;
  double dt_;
  Eigen::VectorXd v_previous_, tau_previous_;
  bool first_ = true;
  std::optional<double> speed_, accel_, rate_;
  long violations_ = 0;
  std::optional<Reflex> reflex_;
};

}  // namespace nsq::app
