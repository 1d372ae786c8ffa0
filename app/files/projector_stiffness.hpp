#pragma once
// The joint stiffness K_q of the stiffness-consistent projector as users write it: in a
// scenario (`controller.projector_stiffness`) and on the command line (`--stiffness`), either
// the diagonal (one stiffness per joint) or the full n×n matrix. Both are checked to be a valid
// projector weight (symmetric positive definite) before anything runs.

#include <yaml-cpp/yaml.h>

#include <string>

#include "app/files/yaml_reader.hpp"
#include "core/bounded_matrix.hpp"
#include "core/nullspace_projector.hpp"

namespace nsq::app {

/// K_q from the value of `key`: a list of n stiffnesses > 0 (N·m/rad, the diagonal) or a list
/// of n rows of n numbers (the full matrix, symmetric positive definite). Errors are
/// ScenarioErrors `FILE:LINE: path.key: expected ...`. Precondition: 1 ≤ n ≤ core::kMaxDof.
core::JointMatrix read_projector_stiffness(const yaml::MapReader& reader, const YAML::Node& value,
                                           const std::string& key, int n);

/// A scenario's null-space projector: its kind and the options it is built with.
struct ProjectorChoice {
  core::ProjectorKind kind = core::ProjectorKind::kDynamic;
  core::ProjectorOptions options;  ///< K_q in options.stiffness when the key is given
};

/// The controller block's `projector` (kinematic | dynamic | stiffness, default dynamic) and
/// `projector_stiffness` (read_projector_stiffness; required with the stiffness kind, read and
/// checked with the others too) keys, taken from `controller`, the block's reader. n as there.
ProjectorChoice read_projector(yaml::MapReader& controller, int n);

/// K_q from command-line text "k1,...,kn" (the diagonal) or n·n numbers, row by row (the full
/// matrix). Errors are UsageErrors naming `option`. Precondition: 1 ≤ n ≤ core::kMaxDof.
core::JointMatrix parse_projector_stiffness(const std::string& text, int n,
                                            const std::string& option);

}  // namespace nsq::app
