#pragma once
// The scenario keys of the null-space posture task (issue 20, paper eq. 5): controller.posture.
// scenarios/README.md documents each key.

#include <Eigen/Core>

#include "app/files/yaml_reader.hpp"
#include "core/model.hpp"
#include "core/posture_task.hpp"

namespace nsq::app {

/// controller.posture: {target: [n] rad (default robot.q0), kp: N·m/rad, kv: N·m·s/rad, form:
/// paper | projected_pd}. Absent (or `false`): no posture task. The target must lie within the
/// joint limits.
core::PostureTaskOptions read_controller_posture(yaml::MapReader& controller,
                                                 const core::Model& model,
                                                 const Eigen::VectorXd& q0);

}  // namespace nsq::app
