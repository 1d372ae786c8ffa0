#include "app/cli/inspect.hpp"

#include <cmath>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/cli/inspect_sections.hpp"
#include "app/report/json_util.hpp"
#include "collision/scene.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"

namespace nsq::app {
namespace {

std::string format_row(const Eigen::VectorXd& v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(6);
  for (int i = 0; i < v.size(); ++i)
    out << (i ? " " : "") << std::setw(11) << v[i];
  return out.str();
}

void print_matrix(std::ostream& out, const std::string& title, const Eigen::MatrixXd& m) {
  out << title << "\n";
  for (int r = 0; r < m.rows(); ++r)
    out << "  " << format_row(m.row(r).transpose()) << "\n";
}

// The model reduced to the chain to options.ee; an unknown --ee is a usage error.
core::Model load_chain(const std::string& urdf, const core::UrdfOptions& options) {
  try {
    return core::load_urdf(urdf, options);
  } catch (const core::ModelError& e) {
    if (std::string(e.what()).find("(the end effector)") != std::string::npos) {
      throw UsageError("--ee: no link named '" + *options.ee + "' in " + urdf);
    }
    throw;
  }
}

}  // namespace

Eigen::VectorXd parse_vector(const std::string& text, const std::string& what) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used])))
      ++used;
    if (used == 0 || used != item.size() || !std::isfinite(value)) {
      throw UsageError(what + ": '" + item +
                       "' is not a finite number (expected a comma-separated list)");
    }
    values.push_back(value);
  }
  if (values.empty()) throw UsageError(what + ": expected a comma-separated list of numbers");
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::map<std::string, double> parse_locks(const std::vector<std::string>& locks) {
  std::map<std::string, double> out;
  for (const std::string& lock : locks) {
    const size_t equals = lock.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw UsageError("--lock: expected JOINT=VALUE, got '" + lock + "'");
    }
    const Eigen::VectorXd value = parse_vector(lock.substr(equals + 1), "--lock " + lock);
    if (value.size() != 1) throw UsageError("--lock: expected one value in '" + lock + "'");
    out[lock.substr(0, equals)] = value[0];
  }
  return out;
}

// The text report's robot lines: joints, masses, locked joints, limits.
static void print_robot(std::ostream& out, const core::Model& model, const std::string& urdf) {
  out << "robot " << model.name << " (" << urdf << ")\n"
      << "  " << model.nq() << " movable joints, " << model.links.size() << " links, total mass "
      << std::fixed << std::setprecision(6) << model.total_mass() << " kg\n";
  if (!model.has_masses()) {
    out << "  no masses: no link has an <inertial>; A(q) and g(q) below are zero, and runs and "
           "the dynamic projector need the link masses\n";
  }
  for (const core::LockedJoint& locked : model.locked) {
    out << "  locked " << locked.name << " = " << std::setprecision(6) << locked.value
        << (locked.mimics.empty() ? "" : " (mimics " + locked.mimics + ")") << "\n";
  }
  for (const core::Joint& joint : model.joints) {
    out << "  " << std::left << std::setw(16) << joint.name << std::right << " limits ["
        << std::setprecision(4) << joint.lower << ", " << joint.upper << "]  velocity "
        << joint.velocity_limit << "  effort " << joint.effort_limit << "\n";
  }
}

void run_inspect(const InspectOptions& options, std::ostream& out) {
  // The model is the chain to --ee (or to the chain's end); other joints are locked.
  core::UrdfOptions urdf_options;
  urdf_options.ee = options.ee;
  urdf_options.locked = parse_locks(options.locks);
  const core::Model model = load_chain(options.urdf, urdf_options);
  const int n = model.nq();

  std::string joint_names;
  for (const core::Joint& joint : model.joints) {
    joint_names += (joint_names.empty() ? "" : ", ") + joint.name;
  }
  if (n <= 6) {
    throw core::ModelError(options.urdf + ": no redundancy for a 6-D primary task: " +
                           std::to_string(n) + " movable joints, at least 7 are needed");
  }
  collision::check_link_meshes(model);  // a broken mesh is an error here too
  const Eigen::VectorXd q = parse_vector(options.q, "--q");
  if (q.size() != n) {
    throw UsageError("--q: expected " + std::to_string(n) + " values, one per movable joint of " +
                     options.urdf + " (" + joint_names + "), got " + std::to_string(q.size()));
  }
  const int ee = options.ee.empty() ? model.last_link() : model.link_index(options.ee);
  if (ee < 0) throw UsageError("--ee: no link named '" + options.ee + "' in " + options.urdf);

  core::Data data(model);
  core::forward_kinematics(model, data, q);
  const Eigen::Isometry3d pose = core::link_pose(model, data, ee);
  Eigen::MatrixXd jacobian(6, n);
  core::link_jacobian(model, data, ee, jacobian);
  const Eigen::MatrixXd& mass_matrix = core::compute_mass_matrix(model, data);
  const Eigen::VectorXd& gravity = core::compute_gravity(model, data);

  nlohmann::json doc;
  doc["joints"] = nlohmann::json::array();
  for (const core::Joint& joint : model.joints)
    doc["joints"].push_back(joint.name);
  doc["total_mass"] = model.total_mass();
  doc["has_masses"] = model.has_masses();
  doc["locked"] = nlohmann::json::object();
  for (const core::LockedJoint& locked : model.locked)
    doc["locked"][locked.name] = locked.value;
  doc["q"] = vector_json(q);
  doc["ee"] = {{"frame", model.links[ee].name},
               {"position", vector_json(pose.translation())},
               {"rotation", matrix_json(pose.linear())},
               {"jacobian", matrix_json(jacobian)}};
  doc["mass_matrix"] = matrix_json(mass_matrix);
  doc["gravity"] = vector_json(gravity);

  // Optional sections; their text follows the base report.
  const InspectContext context{model, data, q, ee, options};
  std::ostringstream sections;
  if (!options.point.empty()) report_point(context, doc, sections);
  if (!options.obstacles.empty()) report_distances(context, doc, sections);

  if (options.json) {
    out << doc.dump(2) << "\n";
    return;
  }
  print_robot(out, model, options.urdf);
  out << "at q = " << format_row(q) << "\n"
      << "frame " << model.links[ee].name << "\n"
      << "  position  " << format_row(pose.translation()) << " m\n";
  print_matrix(out, "  rotation", pose.linear());
  print_matrix(out, "jacobian (rows: vx vy vz wx wy wz, world frame)", jacobian);
  print_matrix(out, "mass matrix A(q) [kg m^2]", mass_matrix);
  out << "gravity torque g(q) [N m]\n  " << format_row(gravity) << "\n" << sections.str();
}

}  // namespace nsq::app
