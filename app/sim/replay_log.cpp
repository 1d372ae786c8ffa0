#include "app/sim/replay_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "app/sim/closed_loop.hpp"
#include "app/sim/csv_number.hpp"
#include "app/sim/run.hpp"
#include "collision/mesh.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"

namespace nsq::app {
namespace {

namespace fs = std::filesystem;

void put(std::string& row, double value) {
  append_csv_number(row, value);
}

void put(std::string& row, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i)
    put(row, v[i]);
}

// Position, then the unit quaternion x, y, z, w.
void put(std::string& row, const Eigen::Isometry3d& pose) {
  put(row, Eigen::Vector3d(pose.translation()));
  const Eigen::Quaterniond r(pose.rotation());
  put(row, r.x());
  put(row, r.y());
  put(row, r.z());
  put(row, r.w());
}

void add_columns(std::string& header, const std::string& prefix, const char* const* suffixes,
                 int count) {
  for (int i = 0; i < count; ++i)
    header += "," + prefix + "." + suffixes[i];
}

const char* const kPose[] = {"x", "y", "z", "qx", "qy", "qz", "qw"};
const char* const kPoint[] = {"x", "y", "z"};

// Rounded to 10 µm (or 1e-5 of a unit quaternion): the page draws, it does not measure.
double rounded(double value) {
  return std::round(value * 1e5) / 1e5;
}

nlohmann::json pose_json(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond r(pose.rotation());
  const Eigen::Vector3d p = pose.translation();
  return {rounded(p.x()), rounded(p.y()), rounded(p.z()), rounded(r.x()),
          rounded(r.y()), rounded(r.z()), rounded(r.w())};
}

nlohmann::json mesh_json(const collision::TriangleMesh& mesh) {
  nlohmann::json vertices = nlohmann::json::array(), triangles = nlohmann::json::array();
  for (const Eigen::Vector3d& v : mesh.vertices)
    for (int i = 0; i < 3; ++i)
      vertices.push_back(rounded(v[i]));
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int i = 0; i < 3; ++i)
      triangles.push_back(t[i]);
  return {{"vertices", vertices}, {"triangles", triangles}};
}

// One collision element in its link's frame: a mesh (scaled) or a URDF primitive.
nlohmann::json element_json(const core::CollisionGeometry& element) {
  using Kind = core::CollisionGeometry::Kind;
  nlohmann::json out = {{"origin", pose_json(element.origin)}};
  switch (element.kind) {
    case Kind::kMesh: {
      collision::MeshLoadOptions options;
      options.scale = element.mesh_scale;
      out["kind"] = "mesh";
      out.update(mesh_json(collision::load_mesh(element.mesh_path, options)));
      break;
    }
    case Kind::kBox:
      out["kind"] = "box";
      out["size"] = {element.box_size.x(), element.box_size.y(), element.box_size.z()};
      break;
    case Kind::kCylinder:
      out["kind"] = "cylinder";
      out["radius"] = element.radius;
      out["length"] = element.length;
      break;
    case Kind::kSphere:
      out["kind"] = "sphere";
      out["radius"] = element.radius;
      break;
  }
  return out;
}

}  // namespace

ReplayLog::ReplayLog(const Scenario& scenario, const ClosedLoop& loop, long samples)
    : scenario_(scenario),
      loop_(loop),
      ee_(scenario.model.link_index(scenario.robot.ee)),
      static_poses_(scenario.obstacles.size()),
      j_s_(3, scenario.model.nq()) {
  const collision::Scene& scene = loop.scene();
  // A static obstacle stays where the loop placed it (ClosedLoop::tick moves only the others).
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    if (scenario.obstacles[o].motion.kind == MotionKind::kStatic)
      put(static_poses_[o], loop.obstacle_poses()[o]);
  }
  std::string header = "t";
  for (int slot = 0; slot < scene.link_count(); ++slot)
    add_columns(header, "link." + scenario.model.links[scene.link(slot)].name, kPose, 7);
  for (const ObstacleSpec& obstacle : scenario.obstacles)
    add_columns(header, "obstacle." + obstacle.name, kPose, 7);
  add_columns(header, "ee", kPoint, 3);
  add_columns(header, "target", kPoint, 3);
  header += ",nearest_obstacle,control_link,control_obstacle";
  add_columns(header, "control_point", kPoint, 3);
  add_columns(header, "obstacle_point", kPoint, 3);
  header += ",rank,sigma1,sigma2,sigma3";
  for (const char* axis : {"axis1", "axis2", "axis3"})
    add_columns(header, axis, kPoint, 3);
  header += ",contacts";
  for (int c = 1; c <= kReplayContactPoints; ++c)
    add_columns(header, "contact" + std::to_string(c), kPoint, 3);
  header += "\n";
  // At most 17 characters a number (",%.9g") and the newline.
  const size_t row_bound = 17 * (std::count(header.begin(), header.end(), ',') + 1) + 1;
  csv_.reserve(header.size() + static_cast<size_t>(std::max(0L, samples)) * row_bound);
  csv_ = header;
}

void ReplayLog::record(double t) {
  const core::ControllerData& control = loop_.control();
  const collision::Scene& scene = loop_.scene();
  char time[32];
  csv_.append(time, std::to_chars(time, time + sizeof time, t, std::chars_format::fixed, 6).ptr);
  for (int slot = 0; slot < scene.link_count(); ++slot)
    put(csv_, loop_.link_poses()[scene.link(slot)]);
  for (size_t o = 0; o < static_poses_.size(); ++o) {
    if (static_poses_[o].empty()) {
      put(csv_, loop_.obstacle_poses()[o]);
    } else {
      csv_ += static_poses_[o];
    }
  }
  put(csv_, Eigen::Vector3d(loop_.link_poses()[ee_].translation()));
  put(csv_, Eigen::Vector3d(control.target.translation()));

  // The obstacle nearest to any link (the ρ_0 shell is drawn around it).
  const collision::LinkObstacleDistance* nearest = nullptr;
  for (const collision::LinkObstacleDistance& pair : loop_.scene_data().pairs) {
    if (pair.computed && (nearest == nullptr || pair.distance < nearest->distance)) nearest = &pair;
  }
  put(csv_, static_cast<double>(nearest ? nearest->obstacle : -1));

  // The control point: the active pair with the smallest distance (as in the time series), and
  // the ellipsoid of eq. 13 there, under the projector the tick used.
  const core::LinkAvoidance* active = nullptr;
  for (const core::LinkAvoidance& a : control.active) {
    if (active == nullptr || a.distance < active->distance) active = &a;
  }
  const Eigen::Vector3d missing = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d obstacle_point = missing;
  core::NullSpaceQuality quality;
  if (active != nullptr) {
    for (const core::LinkProximity& p : loop_.proximities()) {
      if (p.link == active->link && p.obstacle == active->obstacle) obstacle_point = p.p_obstacle;
    }
    core::world_point_jacobian(scenario_.model, control.dynamics, active->link, active->point,
                               j_s_);
    quality = core::null_space_quality(control.projector, j_s_);
  }
  put(csv_, static_cast<double>(active ? active->link : -1));
  put(csv_, static_cast<double>(active ? active->obstacle : -1));
  put(csv_, active ? active->point : missing);
  put(csv_, obstacle_point);
  put(csv_, static_cast<double>(quality.rank));
  for (int i = 0; i < 3; ++i)
    put(csv_, i < quality.rank ? quality.sigma[i] : 0.0);
  for (int i = 0; i < 3; ++i) {
    const bool axis = i < quality.rank && quality.axes.rows() == 3;
    put(csv_, axis ? Eigen::Vector3d(quality.axes.col(i)) : Eigen::Vector3d::Zero());
  }

  const std::vector<Contact>& contacts = loop_.contacts();
  put(csv_, static_cast<double>(contacts.size()));
  for (size_t c = 0; c < static_cast<size_t>(kReplayContactPoints); ++c)
    put(csv_, c < contacts.size() ? contacts[c].p_link : missing);
  csv_ += '\n';
}

void ReplayLog::write(const fs::path& dir) const {
  const core::Model& model = scenario_.model;
  const collision::Scene& scene = loop_.scene();
  nlohmann::json geometry;
  geometry["replay_format"] = kReplayFormat;
  geometry["robot"] = model.name;
  geometry["ee"] = scenario_.robot.ee;
  geometry["rho0"] = scenario_.controller.field.rho0;
  geometry["links"] = nlohmann::json::array();
  for (int slot = 0; slot < scene.link_count(); ++slot) {
    const core::Link& link = model.links[scene.link(slot)];
    nlohmann::json elements = nlohmann::json::array();
    for (const core::CollisionGeometry& element : link.collisions)
      elements.push_back(element_json(element));
    geometry["links"].push_back(
        {{"name", link.name}, {"index", scene.link(slot)}, {"elements", elements}});
  }
  geometry["obstacles"] = nlohmann::json::array();
  for (const ObstacleSpec& obstacle : scenario_.obstacles) {
    nlohmann::json entry = mesh_json(obstacle.mesh);
    entry["name"] = obstacle.name;
    geometry["obstacles"].push_back(entry);
  }
  write_file_atomically(dir / "poses.csv", csv_);
  write_file_atomically(dir / "geometry.json", geometry.dump() + "\n");
}

}  // namespace nsq::app
