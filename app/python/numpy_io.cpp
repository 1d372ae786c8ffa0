#include "app/python/numpy_io.hpp"

#include <cmath>

namespace nsq::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// `value` converted to a float64 C-contiguous array; ValueError naming `what` when it cannot be.
Array as_array(const py::handle& value, const std::string& what) {
  Array array = Array::ensure(value);
  if (!array) {
    PyErr_Clear();
    throw py::value_error(what + ": expected an array of numbers, got " +
                          std::string(py::str(py::type::handle_of(value).attr("__name__"))));
  }
  return array;
}

std::string shape_of(const Array& array) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < array.ndim(); ++i)
    text += (i ? ", " : "") + std::to_string(array.shape(i));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

void check_finite(const Array& array, const std::string& what) {
  const double* data = array.data();
  for (py::ssize_t i = 0; i < array.size(); ++i) {
    if (!std::isfinite(data[i]))
      throw py::value_error(what + ": entry " + std::to_string(i) + " is not a finite number");
  }
}

}  // namespace

std::string shape_text(const py::handle& value) {
  return shape_of(as_array(value, "value"));
}

Eigen::VectorXd vector_argument(const py::handle& value, Eigen::Index size, const std::string& what,
                                const std::string& meaning) {
  const Array array = as_array(value, what);
  if (array.ndim() != 1 || array.shape(0) != size) {
    throw py::value_error(what + ": expected shape (" + std::to_string(size) + ",)" +
                          (meaning.empty() ? "" : " (" + meaning + ")") + ", got " +
                          shape_of(array));
  }
  check_finite(array, what);
  return Eigen::Map<const Eigen::VectorXd>(array.data(), size);
}

Eigen::MatrixXd matrix_argument(const py::handle& value, Eigen::Index rows, Eigen::Index cols,
                                const std::string& what) {
  const Array array = as_array(value, what);
  if (array.ndim() != 2 || array.shape(0) != rows || array.shape(1) != cols) {
    throw py::value_error(what + ": expected shape (" + std::to_string(rows) + ", " +
                          std::to_string(cols) + "), got " + shape_of(array));
  }
  check_finite(array, what);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(array.data(), rows, cols);
}

}  // namespace nsq::python
