// The paper's quantities (core/): null-space projectors (eq. 3, 17-19), null-space quality and
// its ellipsoid (eq. 7-13), singularity types (§2.2), the projected force (eq. 14) and the
// repulsive field (eq. 16). Each takes the model and q and computes as `nsq inspect --point`
// does: J_P of the ee frame's 6-D pose, J_S of the point, A(q), the projector, then Q.

#include <pybind11/stl.h>

#include <charconv>

#include "app/files/projector_stiffness.hpp"
#include "app/python/bindings.hpp"
#include "app/python/numpy_io.hpp"
#include "core/bounded_matrix.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"
#include "core/null_space_quality.hpp"
#include "core/nullspace_projector.hpp"
#include "core/projected_force.hpp"
#include "core/repulsive_field.hpp"
#include "core/singularity.hpp"

namespace nsq::python {
namespace {

// The projector's kind and options from Python's arguments; K_q goes through the command
// line's reader (the same checks: n or n*n values, symmetric positive definite).
struct ProjectorArguments {
  core::ProjectorKind kind = core::ProjectorKind::kKinematic;
  core::ProjectorOptions options;
};

std::string number_text(double value) {
  char text[32];
  return std::string(text, std::to_chars(text, text + sizeof text, value).ptr);
}

ProjectorArguments projector_arguments(const ModelHandle& h, const std::string& kind,
                                       const py::object& stiffness) {
  ProjectorArguments a;
  const std::optional<core::ProjectorKind> parsed = core::parse_projector_kind(kind);
  if (!parsed)
    throw py::value_error("kind: expected 'kinematic', 'dynamic' or 'stiffness', got '" + kind +
                          "'");
  a.kind = *parsed;
  const int n = h.model->nq();
  if (a.kind == core::ProjectorKind::kDynamic) {
    const std::string missing = core::missing_mass(*h.model);
    if (!missing.empty())
      throw py::value_error("kind dynamic: " + h.model->source + ": " + missing);
  }
  if (a.kind != core::ProjectorKind::kStiffness) {
    if (!stiffness.is_none()) throw py::value_error("stiffness: only used with kind='stiffness'");
    return a;
  }
  if (stiffness.is_none())
    throw py::value_error("kind stiffness: expected the joint stiffness K_q in `stiffness`");
  const py::array_t<double> values = py::array_t<double, py::array::forcecast>::ensure(stiffness);
  if (!values) throw py::value_error("stiffness: expected an array of numbers");
  std::string text;
  const py::array_t<double, py::array::c_style> flat = values;
  for (py::ssize_t i = 0; i < flat.size(); ++i)
    text += (i ? "," : "") + number_text(flat.data()[i]);
  a.options.stiffness = app::parse_projector_stiffness(text, n, "stiffness");
  return a;
}

// J_P of the primary-task frame's 6-D pose, A(q) and the projector, at q.
struct PrimaryTask {
  core::Data data;
  core::TaskJacobian j_p;
  core::NullSpaceProjector projector;
};

PrimaryTask primary_task(const ModelHandle& h, const py::object& q, const std::string& kind,
                         const py::object& stiffness, const py::object& ee) {
  const ProjectorArguments a = projector_arguments(h, kind, stiffness);
  PrimaryTask task{h.at(h.configuration(q)), core::TaskJacobian(6, h.model->nq()), {}};
  core::link_jacobian(*h.model, task.data, h.frame(ee, "ee"), task.j_p);
  const Eigen::MatrixXd& mass_matrix = core::compute_mass_matrix(*h.model, task.data);
  task.projector = core::nullspace_projector(a.kind, task.j_p, mass_matrix, a.options);
  return task;
}

core::TaskJacobian point_jacobian(const ModelHandle& h, const core::Data& data,
                                  const std::string& link, const py::object& point) {
  core::TaskJacobian j_s(3, h.model->nq());
  core::point_jacobian(*h.model, data, h.link(link, "link"),
                       vector_argument(point, 3, "point", "x, y, z in the link's frame, m"), j_s);
  return j_s;
}

void bind_projector(py::module_& m) {
  using P = core::NullSpaceProjector;
  py::class_<P>(m, "Projector", "A null-space projector of the ee frame's 6-D pose task.")
      .def_property_readonly(
          "kind", [](const P& p) { return core::projector_name(p.kind); },
          "'kinematic', 'dynamic' or 'stiffness'.")
      .def_property_readonly(
          "matrix", [](const P& p) { return matrix_array(p.transpose); },
          "N_P^T, shape (n, n): maps a joint torque to the part that leaves\n"
          "the primary task undisturbed (eq. 3 or 18).")
      .def_property_readonly(
          "joint_basis", [](const P& p) { return matrix_array(p.joint_basis); },
          "Z, shape (n, n - r_P): orthonormal basis of null(J_P) (eq. 4).")
      .def_property_readonly(
          "torque_basis", [](const P& p) { return matrix_array(p.torque_basis); },
          "B, shape (n, n - r_P): the torque directions that drive the joints\n"
          "along Z's columns (eq. 5-6).")
      .def_property_readonly(
          "task_sigma", [](const P& p) { return vector_array(p.task_sigma); },
          "J_P's singular values, descending, shape (min(6, n),).")
      .def_readonly("task_dimension", &P::task_dimension, "m_P, the rows of J_P (6).")
      .def_readonly("task_rank", &P::task_rank, "r_P, the numerical rank of J_P.")
      .def_property_readonly("null_dimension", &P::null_dimension, "n - r_P.");
}

void bind_quality_type(py::module_& m) {
  using Q = core::NullSpaceQuality;
  py::class_<Q>(m, "NullSpaceQuality",
                "The null-space quality of a point on a link under a projector (eq. 7-13).")
      .def_property_readonly(
          "sigma", [](const Q& q) { return vector_array(q.sigma); },
          "sigma_1 >= ... >= sigma_k of J_N^T (eq. 8), shape (k,), m/rad: the\n"
          "ellipsoid's half-lengths.")
      .def_property_readonly(
          "axes", [](const Q& q) { return matrix_array(q.axes.transpose()); },
          "V_1 ... V_k (eq. 13), shape (k, 3): one axis per row.")
      .def_property_readonly(
          "directions", [](const Q& q) { return matrix_array(q.directions.transpose()); },
          "V_iX, the unit controllable directions, shape (k, 3): one per row (as\n"
          "`nsq inspect --json`'s nsq.directions).")
      .def_property_readonly(
          "null_jacobian_transpose",
          [](const Q& q) { return matrix_array(q.null_jacobian_transpose); },
          "J_N^T = N_P^T J_S^T, shape (n, 3) (eq. 7).")
      .def_readonly("quality", &Q::quality, "Q = sigma_1 ... sigma_k (eq. 12), m^k/rad^k.")
      .def_readonly("manipulability", &Q::manipulability, "Yoshikawa's w = sqrt(det(J_S J_S^T)).")
      .def_readonly("rank", &Q::rank, "k = min(n - m_P, m_S) (eq. 9).")
      .def_readonly("available_rank", &Q::available_rank,
                    "min(n - r_P, m_S): larger than rank only at a singular primary task.")
      .def("__repr__", [](const Q& q) {
        return "nsq.NullSpaceQuality(quality=" + number_text(q.quality) +
               ", rank=" + std::to_string(q.rank) + ")";
      });
}

void bind_singularity_type(py::module_& m) {
  using S = core::SingularityReport;
  py::class_<S>(m, "Singularity", "Type-1 / type-2 singularity of null-space control (§2.2).")
      .def_property_readonly(
          "type", [](const S& s) { return core::singularity_name(s.type); },
          "'none', 'type1' (J_S lost rank: w and Q drop) or 'type2' (Q drops\n"
          "while w does not).")
      .def_readonly("null_sigma", &S::null_sigma, "sigma_k(J_N), m/rad.")
      .def_readonly("secondary_sigma", &S::secondary_sigma, "sigma_k(J_S), m/rad.")
      .def_property_readonly(
          "dot_products", [](const S& s) { return matrix_array(s.alignment.dot_products); },
          "|z_i . v_j|, shape (n - r_P, r_S): the projector's joint basis against J_S's right\n"
          "singular vectors by decreasing sigma (Fig. 3b, 3d).")
      .def_property_readonly(
          "principal_cosines",
          [](const S& s) { return vector_array(s.alignment.principal_cosines); },
          "Cosines of the principal angles between the two bases, descending.");
}

void bind_force_type(py::module_& m) {
  using F = core::ProjectedForce;
  py::class_<F>(m, "ProjectedForce", "A force re-directed onto the controllable directions.")
      .def_property_readonly(
          "force", [](const F& f) { return vector_array(f.force); },
          "F_proj, shape (3,), N, base frame (eq. 14).")
      .def_readonly("directions_used", &F::directions_used, "u, the axes spanning the projection.")
      .def_readonly("alignment", &F::alignment,
                    "c = |P F| / |F| in [0, 1]: acos(c) is the angle to the span.")
      .def_readonly("scale", &F::scale, "|F_proj| / |F| = min(1, c / sign_band).");
}

const char* kQualityDoc =
    "The null-space quality of the point `point` (m, in `link`'s frame) under the projector\n"
    "`kind` of the 6-D pose task of `ee` (default: the model's ee) at q: sigma, axes,\n"
    "directions, Q, w, rank (eq. 7-13). `stiffness`: K_q of kind='stiffness', shape (n,) for\n"
    "a diagonal or (n, n), N m/rad. Equals `nsq inspect --point LINK --offset POINT\n"
    "--projector KIND --json`'s \"nsq\" section.";

void bind_functions(py::module_& m) {
  const auto zero = py::make_tuple(0.0, 0.0, 0.0);
  m.def(
      "projector",
      [](const ModelHandle& h, const py::object& q, const std::string& kind,
         const py::object& stiffness,
         const py::object& ee) { return primary_task(h, q, kind, stiffness, ee).projector; },
      py::arg("model"), py::arg("q"), py::arg("kind") = "kinematic",
      py::arg("stiffness") = py::none(), py::arg("ee") = py::none(),
      "The null-space projector `kind` ('kinematic', eq. 3; 'dynamic', eq. 17-19; 'stiffness')\n"
      "of the 6-D pose task of `ee` (default: the model's ee) at q.");
  m.def(
      "null_space_quality",
      [](const ModelHandle& h, const py::object& q, const std::string& link,
         const py::object& point, const std::string& kind, const py::object& stiffness,
         const py::object& ee) {
        const PrimaryTask task = primary_task(h, q, kind, stiffness, ee);
        return core::null_space_quality(task.projector, point_jacobian(h, task.data, link, point));
      },
      py::arg("model"), py::arg("q"), py::arg("link"), py::arg("point") = zero,
      py::arg("kind") = "kinematic", py::arg("stiffness") = py::none(), py::arg("ee") = py::none(),
      kQualityDoc);
  m.def(
      "singularity",
      [](const ModelHandle& h, const py::object& q, const std::string& link,
         const py::object& point, const std::string& kind, const py::object& stiffness,
         const py::object& ee) {
        const PrimaryTask task = primary_task(h, q, kind, stiffness, ee);
        const core::TaskJacobian j_s = point_jacobian(h, task.data, link, point);
        return core::classify_singularity(task.projector,
                                          core::null_space_quality(task.projector, j_s), j_s);
      },
      py::arg("model"), py::arg("q"), py::arg("link"), py::arg("point") = zero,
      py::arg("kind") = "kinematic", py::arg("stiffness") = py::none(), py::arg("ee") = py::none(),
      "The singularity type at the point (arguments as null_space_quality).");
  m.def(
      "projected_force",
      [](const core::NullSpaceQuality& quality, const py::object& force, double sign_band) {
        if (!(sign_band >= 0 && sign_band <= 1))
          throw py::value_error("sign_band: expected a number in [0, 1]");
        core::ProjectedForceOptions options;
        options.sign_band = sign_band;
        const Eigen::Index size = quality.axes.rows();
        return core::projected_force(quality, vector_argument(force, size, "force", "N"), options);
      },
      py::arg("quality"), py::arg("force"), py::arg("sign_band") = 0.05,
      "The desired force (shape (3,), N) re-directed onto the controllable directions of\n"
      "`quality` with its full magnitude, on the side that agrees with it (eq. 14).");
}

void bind_field(py::module_& m) {
  const auto options = [](double gain, double rho0, double rho_min) {
    if (!(rho_min > 0 && rho_min < rho0) || !std::isfinite(rho0))
      throw py::value_error("rho_min, rho0: expected 0 < rho_min < rho0 (m)");
    if (!(gain >= 0) || !std::isfinite(gain))
      throw py::value_error("gain: expected a finite number >= 0 (N m^2)");
    return core::RepulsiveFieldOptions{gain, rho0, rho_min};
  };
  m.def(
      "repulsive_force",
      [options](double rho, const py::object& normal, double gain, double rho0, double rho_min) {
        const Eigen::Vector3d n = vector_argument(normal, 3, "normal", "unit, obstacle to link");
        return vector_array(core::repulsive_force(rho, n, options(gain, rho0, rho_min)));
      },
      py::arg("rho"), py::arg("normal"), py::arg("gain") = 0.002, py::arg("rho0") = 0.15,
      py::arg("rho_min") = 0.005,
      "Khatib's repulsive force F_obs = mu (1/rho - 1/rho0) / rho^2 * normal for rho < rho0, else\n"
      "0 (eq. 16), rho floored at rho_min; shape (3,), N. rho in m, gain mu in N m^2.");
  m.def(
      "repulsive_magnitude",
      [options](double rho, double gain, double rho0, double rho_min) {
        return core::repulsive_magnitude(rho, options(gain, rho0, rho_min));
      },
      py::arg("rho"), py::arg("gain") = 0.002, py::arg("rho0") = 0.15, py::arg("rho_min") = 0.005,
      "|F_obs| of eq. 16, N.");
}

}  // namespace

void bind_quality(py::module_& m) {
  bind_projector(m);
  bind_quality_type(m);
  bind_singularity_type(m);
  bind_force_type(m);
  bind_functions(m);
  bind_field(m);
}

}  // namespace nsq::python
