// Link-obstacle distances (collision/): signed distance, witness points and normal between
// every link with collision geometry and every obstacle mesh at its pose, whatever the
// distance, as `nsq inspect --obstacle MESH --obstacle-pose POSE` computes them.

#include <pybind11/stl.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "app/python/bindings.hpp"
#include "app/python/numpy_io.hpp"
#include "collision/mesh.hpp"
#include "collision/scene.hpp"
#include "core/kinematics.hpp"
#include "core/spatial.hpp"

namespace nsq::python {
namespace {

// An obstacle pose: a 4x4 transform, or x,y,z[,roll,pitch,yaw] (m, rad; URDF's rpy,
// Rz(yaw) Ry(pitch) Rx(roll)), as --obstacle-pose reads it.
Eigen::Isometry3d obstacle_pose(const py::handle& value, size_t index) {
  const std::string what = "poses[" + std::to_string(index) + "]";
  const std::string shape = shape_text(value);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  if (shape == "(4, 4)") {
    const Eigen::Matrix4d m = matrix_argument(value, 4, 4, what);
    pose.matrix() = m;
    return pose;
  }
  if (shape != "(3,)" && shape != "(6,)") {
    throw py::value_error(
        what + ": expected shape (4, 4), (3,) x,y,z or (6,) x,y,z,roll,pitch,yaw, got " + shape);
  }
  const Eigen::VectorXd v = vector_argument(value, shape == "(3,)" ? 3 : 6, what);
  pose.translation() = v.head<3>();
  if (v.size() == 6) {
    pose.linear() = core::rpy_rotation(v[3], v[4], v[5]);
  }
  return pose;
}

// nsq.Scene: the model's link geometry and a list of obstacle meshes, built once.
struct SceneHandle {
  ModelHandle model;
  std::vector<std::string> meshes;
  std::shared_ptr<const collision::Scene> scene;
};

SceneHandle make_scene(const ModelHandle& model, const std::vector<std::string>& meshes,
                       const py::object& scales) {
  std::vector<double> scale(meshes.size(), 1.0);
  if (!scales.is_none()) {
    const Eigen::VectorXd s = vector_argument(scales, static_cast<Eigen::Index>(meshes.size()),
                                              "scales", "one uniform scale per mesh");
    scale.assign(s.data(), s.data() + s.size());
  }
  std::vector<collision::Shape> shapes;
  for (size_t i = 0; i < meshes.size(); ++i) {
    if (!(scale[i] > 0)) throw py::value_error("scales[" + std::to_string(i) + "]: must be > 0");
    collision::MeshLoadOptions load;
    load.scale = Eigen::Vector3d::Constant(scale[i]);
    shapes.push_back(collision::Shape::from_mesh(
        load_file(meshes[i], [&] { return collision::load_mesh(meshes[i], load); })));
  }
  return {model, meshes, std::make_shared<const collision::Scene>(*model.model, shapes)};
}

py::list distances(const SceneHandle& s, const py::object& q, const py::sequence& poses) {
  const core::Model& model = *s.model.model;
  if (poses.size() != s.meshes.size()) {
    throw py::value_error("poses: expected one pose per obstacle (" +
                          std::to_string(s.meshes.size()) + "), got " +
                          std::to_string(poses.size()));
  }
  std::vector<Eigen::Isometry3d> obstacle_poses;
  for (size_t i = 0; i < poses.size(); ++i)
    obstacle_poses.push_back(obstacle_pose(poses[i], i));
  const core::Data data = s.model.at(s.model.configuration(q));
  std::vector<Eigen::Isometry3d> link_poses(model.links.size());
  for (size_t l = 0; l < model.links.size(); ++l)
    link_poses[l] = core::link_pose(model, data, static_cast<int>(l));
  collision::SceneData scene_data(*s.scene);
  collision::QueryOptions query;
  query.cutoff = std::numeric_limits<double>::infinity();  // every pair, whatever the distance
  {
    py::gil_scoped_release release;
    collision::compute_distances(*s.scene, scene_data, link_poses, obstacle_poses, query);
  }
  py::list out;
  for (const collision::LinkObstacleDistance& pair : scene_data.pairs) {
    py::dict d;
    d["link"] = model.links[pair.link].name;
    d["obstacle"] = pair.obstacle;
    d["distance"] = pair.distance;
    d["p_link"] = vector_array(pair.p_link_W);
    d["p_obstacle"] = vector_array(pair.p_obstacle_W);
    d["normal"] = vector_array(pair.normal_W);
    d["degenerate"] = pair.degenerate;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_distances(py::module_& m) {
  py::class_<SceneHandle>(m, "Scene",
                          "A robot's link geometry and obstacle meshes, for distance queries.")
      .def(py::init(&make_scene), py::arg("model"), py::arg("meshes"),
           py::arg("scales") = py::none(),
           "Loads each obstacle mesh (OBJ, STL, PLY, OFF), scaled uniformly by `scales`\n"
           "(shape (len(meshes),), default 1). FileNotFoundError / ValueError as nsq inspect.")
      .def("distances", &distances, py::arg("q"), py::arg("poses"),
           "Every link-obstacle pair at q with the obstacles at `poses` (one per mesh: a 4x4\n"
           "transform, or x,y,z[,roll,pitch,yaw] in m and rad): a list of dicts with link,\n"
           "obstacle (index), distance (signed, m, < 0 when interpenetrating), p_link and\n"
           "p_obstacle (witness points, shape (3,), base frame), normal (unit, obstacle to link)\n"
           "and degenerate; in the order and with the values of `nsq inspect --json`'s\n"
           "\"distances\".");
}

}  // namespace nsq::python
