#pragma once
// The Python module `nsq` (pybind11): a thin layer over core, collision and the run API, with
// no logic of its own (DESIGN.md §12). Each bind_* function adds one part to the module.

#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/data.hpp"
#include "core/model.hpp"

namespace nsq::python {

namespace py = pybind11;

/// A file that does not exist, raised as FileNotFoundError with the loader's own message.
class MissingFile : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs `load` (which reads `path`); when it throws and `path` does not exist, the error
/// becomes a MissingFile with the same message. Other errors pass unchanged.
template <typename Load>
auto load_file(const std::string& path, Load&& load) {
  try {
    return load();
  } catch (const std::runtime_error& error) {
    std::error_code code;
    if (!std::filesystem::exists(path, code)) throw MissingFile(error.what());
    throw;
  }
}

/// `nsq.Model`: an immutable robot model (the chain to `ee`, other joints locked) shared by
/// every object made from it.
struct ModelHandle {
  std::shared_ptr<const core::Model> model;
  int ee = -1;       ///< the primary-task frame (link index)
  std::string urdf;  ///< as given

  /// The link named `name`; ValueError "WHAT: no link named ..." otherwise.
  int link(const std::string& name, const std::string& what) const;
  /// The end-effector link when `name` is None, else the link named.
  int frame(const py::object& name, const std::string& what) const;
  /// `value` as a configuration: n finite numbers.
  Eigen::VectorXd configuration(const py::handle& value, const std::string& what = "q") const;
  /// Data after forward kinematics at q.
  core::Data at(const Eigen::VectorXd& q) const;
};

void bind_errors(py::module_& m);
void bind_model(py::module_& m);
void bind_quality(py::module_& m);
void bind_distances(py::module_& m);
void bind_runs(py::module_& m);

}  // namespace nsq::python
