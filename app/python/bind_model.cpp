// nsq.Model: the robot model, forward kinematics, Jacobians and dynamics (core/).

#include <pybind11/stl.h>

#include "app/python/bindings.hpp"
#include "app/python/numpy_io.hpp"
#include "collision/scene.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/urdf_loader.hpp"

namespace nsq::python {

int ModelHandle::link(const std::string& name, const std::string& what) const {
  const int index = model->link_index(name);
  if (index < 0) throw py::value_error(what + ": no link named '" + name + "' in " + urdf);
  return index;
}

int ModelHandle::frame(const py::object& name, const std::string& what) const {
  return name.is_none() ? ee : link(name.cast<std::string>(), what);
}

Eigen::VectorXd ModelHandle::configuration(const py::handle& value, const std::string& what) const {
  return vector_argument(value, model->nq(), what, "one value per joint of " + urdf + ", rad or m");
}

core::Data ModelHandle::at(const Eigen::VectorXd& q) const {
  core::Data data(*model);
  core::forward_kinematics(*model, data, q);
  return data;
}

namespace {

// Model(urdf, ee=None, locked=None), as `nsq inspect URDF --ee EE --lock JOINT=VALUE` loads it.
ModelHandle load_model(const std::string& urdf, const std::string& ee,
                       const std::map<std::string, double>& locked) {
  core::UrdfOptions options;
  options.ee = ee;
  options.locked = locked;
  ModelHandle handle;
  handle.urdf = urdf;
  core::Model model = load_file(urdf, [&] { return core::load_urdf(urdf, options); });
  collision::check_link_meshes(model);  // a broken mesh is an error here too, as in inspect
  handle.ee = ee.empty() ? model.last_link() : model.link_index(ee);
  handle.model = std::make_shared<const core::Model>(std::move(model));
  return handle;
}

py::list joint_names(const core::Model& model) {
  py::list names;
  for (const core::Joint& joint : model.joints)
    names.append(joint.name);
  return names;
}

py::list link_names(const core::Model& model) {
  py::list names;
  for (const core::Link& link : model.links)
    names.append(link.name);
  return names;
}

py::dict link_masses(const core::Model& model) {
  py::dict masses;
  for (const core::Link& link : model.links)
    masses[py::str(link.name)] = link.inertial.mass;
  return masses;
}

py::dict locked_joints(const core::Model& model) {
  py::dict locked;
  for (const core::LockedJoint& joint : model.locked)
    locked[py::str(joint.name)] = joint.value;
  return locked;
}

void bind_properties(py::class_<ModelHandle>& c) {
  c.def_property_readonly(
       "name", [](const ModelHandle& h) { return h.model->name; },
       "The robot's name (the URDF's <robot name>).")
      .def_property_readonly(
          "urdf", [](const ModelHandle& h) { return h.urdf; }, "The URDF file, as given.")
      .def_property_readonly(
          "nq", [](const ModelHandle& h) { return h.model->nq(); },
          "n, the number of movable joints of the chain.")
      .def_property_readonly(
          "ee", [](const ModelHandle& h) { return h.model->links[h.ee].name; },
          "The end-effector link: the primary-task frame and fk's default.")
      .def_property_readonly(
          "joint_names", [](const ModelHandle& h) { return joint_names(*h.model); },
          "The movable joints, in q's order.")
      .def_property_readonly(
          "link_names", [](const ModelHandle& h) { return link_names(*h.model); },
          "Every link (frame) of the model.")
      .def_property_readonly(
          "lower_limits",
          [](const ModelHandle& h) { return vector_array(h.model->lower_limits()); },
          "Lower position limits, shape (n,), rad or m (-inf for a continuous joint).")
      .def_property_readonly(
          "upper_limits",
          [](const ModelHandle& h) { return vector_array(h.model->upper_limits()); },
          "Upper position limits, shape (n,), rad or m.")
      .def_property_readonly(
          "velocity_limits",
          [](const ModelHandle& h) { return vector_array(h.model->velocity_limits()); },
          "Velocity limits, shape (n,), rad/s or m/s (0: none given).")
      .def_property_readonly(
          "effort_limits",
          [](const ModelHandle& h) { return vector_array(h.model->effort_limits()); },
          "Effort limits, shape (n,), N m or N (0: none given).")
      .def_property_readonly(
          "link_masses", [](const ModelHandle& h) { return link_masses(*h.model); },
          "Each link's own mass, kg (dict link name -> mass).")
      .def_property_readonly(
          "total_mass", [](const ModelHandle& h) { return h.model->total_mass(); },
          "Sum of the link masses, kg.")
      .def_property_readonly(
          "has_masses", [](const ModelHandle& h) { return h.model->has_masses(); },
          "False for a description without inertials (kinematics only).")
      .def_property_readonly(
          "locked", [](const ModelHandle& h) { return locked_joints(*h.model); },
          "The joints off the chain, held at a value (dict name -> rad or m).");
}

void bind_kinematics(py::class_<ModelHandle>& c) {
  c.def(
       "fk",
       [](const ModelHandle& h, const py::object& q, const py::object& frame) {
         const core::Data data = h.at(h.configuration(q));
         return matrix_array(core::link_pose(*h.model, data, h.frame(frame, "frame")).matrix());
       },
       py::arg("q"), py::arg("frame") = py::none(),
       "The pose of link `frame` (default: ee) in the base frame at q: a 4x4 homogeneous\n"
       "transform, shape (4, 4), metres.")
      .def(
          "jacobian",
          [](const ModelHandle& h, const py::object& q, const py::object& frame) {
            const core::Data data = h.at(h.configuration(q));
            Eigen::MatrixXd j(6, h.model->nq());
            core::link_jacobian(*h.model, data, h.frame(frame, "frame"), j);
            return matrix_array(j);
          },
          py::arg("q"), py::arg("frame") = py::none(),
          "The geometric Jacobian of link `frame` (default: ee), shape (6, n): rows 0-2 map\n"
          "qdot to the linear velocity of the frame's origin, rows 3-5 to its angular velocity,\n"
          "both in the base frame (as `nsq inspect --json`'s ee.jacobian).")
      .def(
          "point_jacobian",
          [](const ModelHandle& h, const py::object& q, const std::string& link,
             const py::object& point) {
            const core::Data data = h.at(h.configuration(q));
            Eigen::MatrixXd j(3, h.model->nq());
            core::point_jacobian(
                *h.model, data, h.link(link, "link"),
                vector_argument(point, 3, "point", "x, y, z in the link's frame, m"), j);
            return matrix_array(j);
          },
          py::arg("q"), py::arg("link"), py::arg("point") = py::make_tuple(0.0, 0.0, 0.0),
          "The translational Jacobian of a point fixed to `link` (given in the link's frame, m),\n"
          "shape (3, n), base frame.");
}

void bind_dynamics(py::class_<ModelHandle>& c) {
  c.def(
       "mass_matrix",
       [](const ModelHandle& h, const py::object& q) {
         core::Data data = h.at(h.configuration(q));
         return matrix_array(core::compute_mass_matrix(*h.model, data));
       },
       py::arg("q"), "A(q), the joint-space inertia, shape (n, n), kg m^2 (symmetric).")
      .def(
          "gravity",
          [](const ModelHandle& h, const py::object& q, const py::object& gravity) {
            core::Data data = h.at(h.configuration(q));
            const Eigen::Vector3d g = vector_argument(gravity, 3, "gravity", "m/s^2, base frame");
            return vector_array(core::compute_gravity(*h.model, data, g));
          },
          py::arg("q"), py::arg("gravity") = py::make_tuple(0.0, 0.0, -9.81),
          "g(q), the joint torque that holds the arm still against `gravity` (m/s^2, base\n"
          "frame), shape (n,), N m.")
      .def(
          "coriolis",
          [](const ModelHandle& h, const py::object& q, const py::object& v) {
            core::Data data = h.at(h.configuration(q));
            return vector_array(core::compute_coriolis(*h.model, data, h.configuration(v, "v")));
          },
          py::arg("q"), py::arg("v"),
          "h(q, v), the Coriolis and centrifugal torques without gravity, shape (n,), N m.");
}

}  // namespace

void bind_model(py::module_& m) {
  py::class_<ModelHandle> c(m, "Model",
                            "A robot model loaded from a URDF: the chain from the base to `ee`,\n"
                            "every joint off it locked (as `nsq inspect --ee --lock` does).\n"
                            "Immutable; every method takes q (shape (n,), rad or m).");
  c.def(py::init([](const std::string& urdf, const py::object& ee,
                    const std::map<std::string, double>& locked) {
          return load_model(urdf, ee.is_none() ? "" : ee.cast<std::string>(), locked);
        }),
        py::arg("urdf"), py::arg("ee") = py::none(),
        py::arg("locked") = std::map<std::string, double>{},
        "Loads `urdf`. `ee`: the end-effector link (default: the chain's last link before\n"
        "the tree branches); `locked`: values of joints off the chain (dict name -> rad or m;\n"
        "default 0 clamped into the limits). FileNotFoundError for a missing file, ValueError\n"
        "for a malformed one, with the messages of the command line.");
  c.def("__repr__", [](const ModelHandle& h) {
    return "nsq.Model('" + h.urdf + "', ee='" + h.model->links[h.ee].name + "', " +
           std::to_string(h.model->nq()) + " joints)";
  });
  bind_properties(c);
  bind_kinematics(c);
  bind_dynamics(c);
}

}  // namespace nsq::python
