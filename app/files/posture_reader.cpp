#include "app/files/posture_reader.hpp"

#include <string>

namespace nsq::app {

core::PostureTaskOptions read_controller_posture(yaml::MapReader& controller,
                                                 const core::Model& model,
                                                 const Eigen::VectorXd& q0) {
  core::PostureTaskOptions posture;
  const YAML::Node node = controller.take("posture");
  if (!node.IsDefined()) return posture;
  if (node.IsScalar() && (node.Scalar() == "false" || node.Scalar() == "off")) return posture;
  if (!node.IsMap()) {
    controller.fail(
        node, "posture",
        "expected a mapping {target, kp, kv, form} or false, got " + yaml::describe(node));
  }
  yaml::MapReader r(controller.file(), node, controller.qualified("posture"));
  posture.form = *core::parse_posture_form(r.choice("form", "paper", {"paper", "projected_pd"}));
  // Gains a 1 kHz loop and the Panda's 87 N·m can realise; beyond them the physics means nothing.
  posture.kp = r.number(
      "kp", posture.kp, [](double x) { return x > 0 && x <= 1e4; },
      "a stiffness in (0, 1e4] (N m/rad)");
  posture.kv = r.number(
      "kv", posture.kv, [](double x) { return x >= 0 && x <= 1e3; },
      "a damping in [0, 1e3] (N m s/rad)");
  const YAML::Node target = r.take("target");
  posture.target = q0;
  if (target.IsDefined()) {
    posture.target = r.vector_of(target, "target", model.nq());
    for (int i = 0; i < model.nq(); ++i) {
      const core::Joint& j = model.joints[i];
      if (posture.target[i] < j.lower || posture.target[i] > j.upper) {
        r.fail(target[i], "target",
               "joint " + j.name + " = " + std::to_string(posture.target[i]) +
                   " is outside its limits [" + std::to_string(j.lower) + ", " +
                   std::to_string(j.upper) + "]");
      }
    }
  }
  r.finish();
  return posture;
}

}  // namespace nsq::app
