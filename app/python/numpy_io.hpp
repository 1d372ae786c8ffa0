#pragma once
// NumPy in and out for the Python module: every array it returns is float64 and C-contiguous
// (row-major), every array argument is converted to that and its shape checked, with a
// ValueError naming the argument and the shape expected.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>

namespace nsq::python {

namespace py = pybind11;

/// A float64, C-contiguous array of shape (rows, cols) holding `m`.
template <typename Derived>
py::array_t<double> matrix_array(const Eigen::MatrixBase<Derived>& m) {
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto view = out.template mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      view(r, c) = m(r, c);
  return out;
}

/// A float64 array of shape (size,) holding the coefficients of the vector `v`.
template <typename Derived>
py::array_t<double> vector_array(const Eigen::MatrixBase<Derived>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  auto view = out.template mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    view(i) = v(i);
  return out;
}

/// `value` (anything numpy.asarray takes) as `size` finite numbers, shape (size,); ValueError
/// "WHAT: expected shape (size,) ..., got ..." otherwise. `meaning` says what the entries are.
Eigen::VectorXd vector_argument(const py::handle& value, Eigen::Index size, const std::string& what,
                                const std::string& meaning = "");

/// `value` as a rows×cols matrix of finite numbers; ValueError naming `what` otherwise.
Eigen::MatrixXd matrix_argument(const py::handle& value, Eigen::Index rows, Eigen::Index cols,
                                const std::string& what);

/// The shape of `value` as numpy.asarray sees it, "(a, b)", for messages.
std::string shape_text(const py::handle& value);

}  // namespace nsq::python
