#pragma once
// Eigen ↔ JSON helpers for the tool's outputs: vectors as arrays, matrices as arrays of rows.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace nsq::app {

/// The coefficients of a row or column vector (or any matrix, row by row) as one array.
template <typename Derived>
nlohmann::json vector_json(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < v.rows(); ++r)
    for (Eigen::Index c = 0; c < v.cols(); ++c)
      out.push_back(v(r, c));
  return out;
}

template <typename Derived>
nlohmann::json matrix_json(const Eigen::MatrixBase<Derived>& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    out.push_back(vector_json(m.row(r)));
  return out;
}

}  // namespace nsq::app
