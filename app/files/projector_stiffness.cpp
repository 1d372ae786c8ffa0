#include "app/files/projector_stiffness.hpp"

#include "app/cli/inspect.hpp"  // UsageError, parse_vector
#include "core/nullspace_projector.hpp"

namespace nsq::app {
namespace {

// What is wrong with a full matrix K that is not a projector weight; empty when it is one.
std::string weight_problem(const core::JointMatrix& k) {
  if (core::is_projector_weight(k)) return "";
  if (!core::is_projector_weight(0.5 * (k + k.transpose()))) return "it is not positive definite";
  return "it is not symmetric";
}

std::string size_text(int n) {
  return std::to_string(n) + "x" + std::to_string(n);
}

}  // namespace

core::JointMatrix read_projector_stiffness(const yaml::MapReader& reader, const YAML::Node& value,
                                           const std::string& key, int n) {
  const std::string expected = "expected a list of " + std::to_string(n) +
                               " joint stiffnesses > 0 (N m/rad) or a " + size_text(n) +
                               " symmetric positive-definite matrix (a list of " +
                               std::to_string(n) + " rows)";
  if (!value.IsSequence()) reader.fail(value, key, expected + ", got " + yaml::describe(value));
  if (static_cast<int>(value.size()) != n) {
    reader.fail(value, key, expected + ", got " + std::to_string(value.size()) + " items");
  }
  const auto positive = [](double x) { return x > 0; };
  if (!value[0].IsSequence()) {
    const Eigen::VectorXd diagonal =
        reader.vector_of(value, key, n, positive, "a joint stiffness > 0 (N m/rad)");
    return core::JointMatrix(diagonal.asDiagonal());
  }
  core::JointMatrix k(n, n);
  for (int r = 0; r < n; ++r) {
    if (!value[r].IsSequence()) {
      reader.fail(value[r], key,
                  "row " + std::to_string(r + 1) + ": expected a list of " + std::to_string(n) +
                      " numbers, got " + yaml::describe(value[r]));
    }
    k.row(r) = reader.vector_of(value[r], key, n).transpose();
  }
  const std::string problem = weight_problem(k);
  if (!problem.empty()) {
    reader.fail_at_key(
        key, "expected a " + size_text(n) + " symmetric positive-definite matrix, but " + problem);
  }
  return k;
}

ProjectorChoice read_projector(yaml::MapReader& controller, int n) {
  ProjectorChoice choice;
  choice.kind = *core::parse_projector_kind(
      controller.choice("projector", "dynamic", {"kinematic", "dynamic", "stiffness"}));
  const YAML::Node stiffness = controller.take("projector_stiffness");
  if (stiffness.IsDefined()) {
    choice.options.stiffness =
        read_projector_stiffness(controller, stiffness, "projector_stiffness", n);
  } else if (choice.kind == core::ProjectorKind::kStiffness) {
    controller.fail_at_key("projector_stiffness",
                           "expected the joint stiffness K_q (required with projector: stiffness)");
  }
  return choice;
}

core::JointMatrix parse_projector_stiffness(const std::string& text, int n,
                                            const std::string& option) {
  const Eigen::VectorXd values = parse_vector(text, option);
  const std::string expected = option + ": expected " + std::to_string(n) +
                               " joint stiffnesses k1,...,kn > 0 (N m/rad) or " +
                               std::to_string(n * n) + " values of a " + size_text(n) +
                               " symmetric positive-definite matrix, row by row";
  core::JointMatrix k(n, n);
  if (values.size() == n) {
    if (!(values.array() > 0).all()) {
      throw UsageError(expected + "; got a stiffness <= 0 in '" + text + "'");
    }
    k = values.asDiagonal();
    return k;
  }
  if (values.size() != n * n) {
    throw UsageError(expected + ", got " + std::to_string(values.size()) + " values");
  }
  for (int r = 0; r < n; ++r)
    k.row(r) = values.segment(r * n, n).transpose();
  const std::string problem = weight_problem(k);
  if (!problem.empty()) throw UsageError(expected + "; " + problem);
  return k;
}

}  // namespace nsq::app
