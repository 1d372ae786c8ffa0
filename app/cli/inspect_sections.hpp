#pragma once
// The optional sections of `nsq inspect`, each in its own file. Each adds its keys to the JSON
// document and writes its readable form to `text`.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <ostream>

#include "app/cli/inspect.hpp"
#include "core/data.hpp"
#include "core/model.hpp"

namespace nsq::app {

/// What every section sees: the model, its data after forward kinematics, mass matrix and
/// gravity at q, and the end-effector link.
struct InspectContext {
  const core::Model& model;
  core::Data& data;
  const Eigen::VectorXd& q;
  int ee;
  const InspectOptions& options;
};

/// `--point LINK [--offset] [--projector]`: "point" and "nsq" (inspect_point.cpp).
void report_point(const InspectContext& context, nlohmann::json& doc, std::ostream& text);

/// `--obstacle ...`: "distances" (inspect_distances.cpp).
void report_distances(const InspectContext& context, nlohmann::json& doc, std::ostream& text);

}  // namespace nsq::app
