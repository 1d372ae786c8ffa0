// `nsq inspect --obstacle MESH --obstacle-pose x,y,z[,roll,pitch,yaw] [--obstacle-scale s]`:
// the signed distance, witness points and normal between every link with collision geometry
// and every obstacle, whatever the distance (collision::Scene with an infinite cutoff).

#include <Eigen/Geometry>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli/inspect_sections.hpp"
#include "app/report/json_util.hpp"
#include "app/report/obstacle_preparation_json.hpp"
#include "collision/mesh.hpp"
#include "collision/scene.hpp"
#include "core/kinematics.hpp"
#include "core/spatial.hpp"

namespace nsq::app {
namespace {

// x,y,z[,roll,pitch,yaw] in the base frame; the rotation is URDF's rpy: Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d parse_pose(const std::string& text, int index) {
  const std::string option = "--obstacle-pose (obstacle " + std::to_string(index) + ")";
  const Eigen::VectorXd v = parse_vector(text, option);
  if (v.size() != 3 && v.size() != 6) {
    throw UsageError(option +
                     ": expected 3 numbers x,y,z or 6 numbers x,y,z,roll,pitch,yaw (m, rad), got " +
                     std::to_string(v.size()) + " ('" + text + "')");
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = v.head<3>();
  if (v.size() == 6) {
    pose.linear() = core::rpy_rotation(v[3], v[4], v[5]);
  }
  return pose;
}

std::string format_vector(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(6);
  for (int i = 0; i < 3; ++i)
    out << (i ? " " : "") << std::setw(10) << v[i];
  return out.str();
}

}  // namespace

void report_distances(const InspectContext& context, nlohmann::json& doc, std::ostream& text) {
  const core::Model& model = context.model;
  const std::vector<InspectObstacle>& obstacles = context.options.obstacles;

  std::vector<collision::Shape> shapes;
  std::vector<Eigen::Isometry3d> obstacle_poses;
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const InspectObstacle& obstacle = obstacles[i];
    obstacle_poses.push_back(parse_pose(obstacle.pose, static_cast<int>(i)));
    if (!(obstacle.scale > 0) || !std::isfinite(obstacle.scale)) {
      throw UsageError("--obstacle-scale (obstacle " + std::to_string(i) +
                       "): must be finite and > 0, got " + std::to_string(obstacle.scale));
    }
    collision::MeshLoadOptions load;
    load.scale = Eigen::Vector3d::Constant(obstacle.scale);
    shapes.push_back(collision::Shape::from_mesh(collision::load_mesh(obstacle.mesh, load)));
  }

  const collision::Scene scene(model, shapes);
  collision::SceneData data(scene);
  std::vector<Eigen::Isometry3d> link_poses(model.links.size());
  for (size_t l = 0; l < model.links.size(); ++l)
    link_poses[l] = core::link_pose(model, context.data, static_cast<int>(l));
  collision::QueryOptions query;
  query.cutoff = std::numeric_limits<double>::infinity();  // every pair, whatever the distance
  collision::compute_distances(scene, data, link_poses, obstacle_poses, query);

  nlohmann::json distances = nlohmann::json::array();
  for (const collision::LinkObstacleDistance& pair : data.pairs) {
    distances.push_back({{"link", model.links[pair.link].name},
                         {"obstacle", pair.obstacle},
                         {"distance", pair.distance},
                         {"p_link", vector_json(pair.p_link_W)},
                         {"p_obstacle", vector_json(pair.p_obstacle_W)},
                         {"normal", vector_json(pair.normal_W)}});
  }
  doc["distances"] = distances;
  doc["obstacles"] = obstacle_preparations(scene);

  text << "link-obstacle distances (signed, m, < 0 when interpenetrating; points in the base "
          "frame; normal from obstacle to link)\n";
  for (size_t i = 0; i < obstacles.size(); ++i) {
    text << "  obstacle " << i << ": " << obstacles[i].mesh << ", scale " << obstacles[i].scale
         << ", pose " << obstacles[i].pose << ": "
         << scene.obstacle(static_cast<int>(i)).description() << "\n";
  }
  text << "  " << std::left << std::setw(16) << "link" << std::right << std::setw(9) << "obstacle"
       << std::setw(12) << "distance"
       << "  " << std::left << std::setw(33) << "p_link" << std::setw(33) << "p_obstacle"
       << "normal" << std::right << "\n";
  for (const collision::LinkObstacleDistance& pair : data.pairs) {
    text << "  " << std::left << std::setw(16) << model.links[pair.link].name << std::right
         << std::setw(9) << pair.obstacle << std::fixed << std::setprecision(6) << std::setw(12)
         << pair.distance << "  " << format_vector(pair.p_link_W) << "  "
         << format_vector(pair.p_obstacle_W) << "  " << format_vector(pair.normal_W)
         << (pair.degenerate ? "  (degenerate contact)" : "") << "\n";
  }
}

}  // namespace nsq::app
