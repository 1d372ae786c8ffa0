// `nsq inspect --point LINK [--offset x,y,z] [--projector kinematic|dynamic|stiffness
// [--stiffness K]]`: the secondary-task point's position and Jacobian, and its null-space
// quality under the --ee frame's full 6-D pose task (paper eq. 3–13, 17–19; singularity types
// of §2.2).

#include <iomanip>
#include <optional>
#include <sstream>
#include <string>

#include "app/cli/inspect_sections.hpp"
#include "app/files/projector_stiffness.hpp"
#include "app/report/json_util.hpp"
#include "core/bounded_matrix.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"
#include "core/nullspace_projector.hpp"
#include "core/singularity.hpp"

namespace nsq::app {
namespace {

std::string format_values(const Eigen::Ref<const Eigen::VectorXd>& values) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(6);
  for (Eigen::Index i = 0; i < values.size(); ++i)
    out << (i ? " " : "") << std::setw(11) << values(i);
  return out.str();
}

void print_rows(std::ostream& out, const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    out << "    " << format_values(m.row(r).transpose()) << "\n";
}

// The options this section reads, checked; errors name the option.
struct PointOptions {
  int link = -1;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  core::ProjectorKind projector = core::ProjectorKind::kKinematic;
  core::ProjectorOptions projector_options;  ///< K_q of the stiffness kind
};

PointOptions parse_point_options(const InspectContext& context) {
  const InspectOptions& options = context.options;
  PointOptions parsed;
  parsed.link = context.model.link_index(options.point);
  if (parsed.link < 0) {
    throw UsageError("--point: no link named '" + options.point + "' in " + options.urdf);
  }
  const Eigen::VectorXd offset = parse_vector(options.offset, "--offset");
  if (offset.size() != 3) {
    throw UsageError("--offset: expected 3 values x,y,z (m, in the link's frame), got " +
                     std::to_string(offset.size()));
  }
  parsed.offset = offset;
  const std::optional<core::ProjectorKind> kind = core::parse_projector_kind(options.projector);
  if (!kind) {
    throw UsageError("--projector: expected 'kinematic', 'dynamic' or 'stiffness', got '" +
                     options.projector + "'");
  }
  parsed.projector = *kind;
  if (parsed.projector == core::ProjectorKind::kDynamic) {
    const std::string missing = core::missing_mass(context.model);
    if (!missing.empty()) {
      throw UsageError("--projector dynamic: " + context.model.source + ": " + missing);
    }
  }
  const int n = context.model.nq();
  if (n < 1 || n > core::kMaxDof) {
    throw UsageError("--point: the null-space report needs 1 to " + std::to_string(core::kMaxDof) +
                     " movable joints, the model has " + std::to_string(n));
  }
  if (parsed.projector == core::ProjectorKind::kStiffness) {
    if (options.stiffness.empty())
      throw UsageError("--projector stiffness: expected the joint stiffness in --stiffness");
    parsed.projector_options.stiffness =
        parse_projector_stiffness(options.stiffness, n, "--stiffness");
  } else if (!options.stiffness.empty()) {
    throw UsageError("--stiffness: only used with --projector stiffness");
  }
  return parsed;
}

}  // namespace

void report_point(const InspectContext& context, nlohmann::json& doc, std::ostream& text) {
  const core::Model& model = context.model;
  core::Data& data = context.data;
  const PointOptions options = parse_point_options(context);
  const int n = model.nq();

  // The secondary task (the point) and the primary task (the --ee frame's 6-D pose).
  const Eigen::Vector3d position = core::link_pose(model, data, options.link) * options.offset;
  core::TaskJacobian j_s(3, n);
  core::point_jacobian(model, data, options.link, options.offset, j_s);
  core::TaskJacobian j_p(6, n);
  core::link_jacobian(model, data, context.ee, j_p);
  const Eigen::MatrixXd& mass_matrix = core::compute_mass_matrix(model, data);

  const core::NullSpaceProjector projector =
      core::nullspace_projector(options.projector, j_p, mass_matrix, options.projector_options);
  const core::NullSpaceQuality quality = core::null_space_quality(projector, j_s);
  const core::SingularityReport singularity = core::classify_singularity(projector, quality, j_s);
  const core::BasisAlignment& alignment = singularity.alignment;
  const Eigen::MatrixXd directions = quality.directions.transpose();  // k rows of 3

  doc["point"] = {{"link", model.links[options.link].name},
                  {"offset", vector_json(options.offset)},
                  {"position", vector_json(position)},
                  {"jacobian", matrix_json(j_s)}};
  nlohmann::json alignment_rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < alignment.dot_products.rows(); ++r)
    alignment_rows.push_back(vector_json(alignment.dot_products.row(r)));
  nlohmann::json direction_rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < directions.rows(); ++r)
    direction_rows.push_back(vector_json(directions.row(r)));
  doc["nsq"] = {{"projector", core::projector_name(projector.kind)},
                {"rank", quality.rank},
                {"sigma", vector_json(quality.sigma)},
                {"directions", direction_rows},
                {"quality", quality.quality},
                {"manipulability", quality.manipulability},
                {"singularity", core::singularity_name(singularity.type)},
                {"basis_alignment", alignment_rows}};
  if (options.projector == core::ProjectorKind::kStiffness)
    doc["nsq"]["stiffness"] = matrix_json(options.projector_options.stiffness);

  text << "point " << model.links[options.link].name << " + offset ("
       << format_values(options.offset) << ") m in its frame\n"
       << "  position  " << format_values(position) << " m\n"
       << "  jacobian (rows: vx vy vz, world frame)\n";
  print_rows(text, j_s);
  text << "null-space quality: primary task " << model.links[context.ee].name << " 6-D pose, "
       << core::projector_name(projector.kind) << " projector\n"
       << "  rank k = " << quality.rank << " (eq. 9: min(n - m_P, m_S) with n = " << n
       << ", m_P = " << projector.task_dimension << ", m_S = 3; J_P's numerical rank "
       << projector.task_rank << ")\n"
       << "  sigma     " << format_values(quality.sigma) << "\n";
  for (Eigen::Index i = 0; i < directions.rows(); ++i) {
    text << "  direction " << i + 1 << " " << format_values(directions.row(i).transpose()) << "\n";
  }
  text << std::fixed << std::setprecision(6) << "  quality Q        " << quality.quality
       << "\n  manipulability w " << quality.manipulability << "\n  singularity      "
       << core::singularity_name(singularity.type) << " (sigma_k(J_N) " << singularity.null_sigma
       << ", sigma_k(J_S) " << singularity.secondary_sigma << ")\n"
       << "  basis alignment |z_i . v_j| (rows: null(J_P) basis; columns: J_S's right singular "
          "vectors, decreasing sigma)\n";
  print_rows(text, alignment.dot_products);
}

}  // namespace nsq::app
