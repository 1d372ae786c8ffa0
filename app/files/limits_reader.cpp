#include "app/files/limits_reader.hpp"

#include <limits>

namespace nsq::app {
namespace {

// A number in (lo, hi], or `false` (returns nullopt).
std::optional<double> number_or_off(MapReader& r, const std::string& key, double fallback,
                                    double lo, double hi, const std::string& expected) {
  const YAML::Node node = r.take(key);
  if (!node.IsDefined()) return fallback;
  if (node.IsScalar() && (node.Scalar() == "false" || node.Scalar() == "off")) return std::nullopt;
  return r.number_of(
      node, key, [&](double x) { return x > lo && x <= hi; },
      expected + ", or false to switch it off");
}

}  // namespace

PlantLimits read_plant_limits(MapReader& robot, const core::Model& model) {
  PlantLimits limits;
  limits.lower = model.lower_limits();
  limits.upper = model.upper_limits();
  limits.velocity = model.velocity_limits();
  limits.acceleration = panda_acceleration_limits(model);
  limits.torque_rate = Eigen::VectorXd::Constant(model.nq(), 1000.0);
  const YAML::Node node = robot.take("limits");
  if (!node.IsDefined()) return limits;
  MapReader r(robot.file(), node, robot.qualified("limits"));
  const auto bounded = [](double x) { return x > 0 && x <= 1e6; };
  const YAML::Node acceleration = r.take("acceleration");
  if (acceleration.IsDefined()) {
    limits.acceleration = r.vector_of(acceleration, "acceleration", model.nq(), bounded,
                                      "an acceleration limit in (0, 1e6] rad/s^2");
  }
  const YAML::Node rate = r.take("torque_rate");
  if (rate.IsDefined()) {
    limits.torque_rate =
        rate.IsSequence()
            ? r.vector_of(rate, "torque_rate", model.nq(), bounded, "a rate in (0, 1e6] N m/s")
            : Eigen::VectorXd::Constant(model.nq(), r.number_of(rate, "torque_rate", bounded,
                                                                "a rate in (0, 1e6] N m/s"));
  }
  r.finish();
  return limits;
}

core::Inertial read_payload(MapReader& robot) {
  core::Inertial payload;
  const YAML::Node node = robot.take("payload");
  if (!node.IsDefined()) return payload;
  MapReader r(robot.file(), node, robot.qualified("payload"));
  payload.mass = r.number(
      "mass", 0.0, [](double x) { return x >= 0 && x <= 100; }, "a mass in [0, 100] kg");
  payload.com = r.vector3("com", Eigen::Vector3d::Zero());
  if (!(payload.com.norm() <= 1.0)) r.fail_at_key("com", "a point within 1 m of the frame (m)");
  const YAML::Node inertia = r.take("inertia");
  if (inertia.IsDefined()) {
    const Eigen::VectorXd diagonal = r.vector_of(
        inertia, "inertia", 3, [](double x) { return x >= 0 && x <= 10; },
        "principal moments in [0, 10] kg m^2");
    payload.inertia = diagonal.asDiagonal();
  }
  r.finish();
  return payload;
}

core::JointLimitOptions read_controller_limits(MapReader& controller, const PlantLimits& plant,
                                               double dt) {
  core::JointLimitOptions limits;
  limits.lower = plant.lower;
  limits.upper = plant.upper;
  limits.velocity = plant.velocity;
  limits.acceleration = plant.acceleration;
  const YAML::Node node = controller.take("limits");
  MapReader r(controller.file(), node.IsDefined() ? node : YAML::Node(YAML::NodeType::Map),
              controller.qualified("limits"));
  const std::optional<double> velocity =
      number_or_off(r, "velocity", limits.velocity_fraction, 0.0, 1.0,
                    "a fraction of the velocity limit in (0, 1]");
  if (velocity) {
    limits.velocity_fraction = *velocity;
  } else {
    limits.velocity.resize(0);
  }
  const std::optional<double> acceleration =
      number_or_off(r, "acceleration", limits.acceleration_fraction, 0.0, 1.0,
                    "a fraction of the acceleration limit in (0, 1]");
  if (acceleration) {
    limits.acceleration_fraction = *acceleration;
  } else {
    limits.acceleration.resize(0);
  }
  const std::optional<double> position = number_or_off(r, "position", limits.position_margin,
                                                       -1e-300, 0.5, "a margin in [0, 0.5] rad");
  if (position) {
    limits.position_margin = *position;
  } else {
    limits.lower.resize(0);
    limits.upper.resize(0);
  }
  limits.torque_rate = number_or_off(r, "torque_rate", limits.torque_rate, 0.0, 1e6,
                                     "a torque rate in (0, 1e6] N m/s")
                           .value_or(0.0);
  limits.external_torque_filter = number_or_off(r, "external_torque", limits.external_torque_filter,
                                                0.0, 1.0, "a filter time constant in (0, 1] s")
                                      .value_or(0.0);
  limits.override_fraction = number_or_off(r, "override", limits.override_fraction, 0.0, 1.0,
                                           "a fraction of the velocity limit in (0, 1]")
                                 .value_or(0.0);
  limits.override_all_motors =
      r.choice("override_motors", limits.override_all_motors ? "all" : "own", {"all", "own"}) ==
      "all";
  limits.recovery_share = r.number(
      "recovery_share", limits.recovery_share, [](double x) { return x >= 0 && x <= 1; },
      "a share in [0, 1] (1: the recovering task is never scaled)");
  limits.horizon = r.number(
      "horizon", std::max(limits.horizon, dt), [&](double x) { return x >= dt && x <= 1.0; },
      "a look-ahead in [dt, 1] s");
  r.finish();
  return limits;
}

}  // namespace nsq::app
