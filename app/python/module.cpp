// The Python module `nsq`: PYBIND11_MODULE and the mapping of the project's errors onto
// Python's exceptions, with the messages the command line prints.

#include <pybind11/pybind11.h>

#include "app/cli/inspect.hpp"
#include "app/files/scenario.hpp"
#include "app/python/bindings.hpp"
#include "app/sim/interrupt.hpp"
#include "collision/mesh.hpp"
#include "core/urdf_loader.hpp"

namespace nsq::python {

void bind_errors(py::module_& m) {
  (void)m;
  // Tried before pybind11's own translators; anything not listed passes on to them.
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const MissingFile& e) {
      PyErr_SetString(PyExc_FileNotFoundError, e.what());
    } catch (const app::ScenarioError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const app::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const core::ModelError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const collision::MeshError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const app::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
}

}  // namespace nsq::python

PYBIND11_MODULE(nsq, m) {
  m.doc() =
      "nsq: null-space quality for reactive obstacle avoidance (Kim, Yun & Shin 2021).\n\n"
      "The robot model, kinematics and dynamics, null-space projectors and quality, the\n"
      "repulsive field, link-obstacle distances, and whole simulated runs of scenario files,\n"
      "from the same C++ code as the nsq command line. Arrays are float64, C-contiguous.\n"
      "Runs release the GIL, so Python threads run them in parallel.";
  m.attr("__version__") = NSQ_VERSION;
  nsq::python::bind_errors(m);
  nsq::python::bind_model(m);
  nsq::python::bind_quality(m);
  nsq::python::bind_distances(m);
  nsq::python::bind_runs(m);
}
