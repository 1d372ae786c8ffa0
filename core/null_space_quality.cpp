#include "core/null_space_quality.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cassert>

namespace nsq::core {
namespace {

// Normalises `part` into `out`, or zeroes `out` when the part is (numerically) absent.
template <typename Part, typename Out>
void normalised_or_zero(const Eigen::MatrixBase<Part>& part, double min_norm,
                        Eigen::MatrixBase<Out>&& out) {
  const double norm = part.norm();
  if (norm > min_norm) {
    out = part / norm;
  } else {
    out.setZero();
  }
}

}  // namespace

NullSpaceQuality null_space_quality(const NullSpaceProjector& projector,
                                    const Eigen::Ref<const Eigen::MatrixXd>& j_s,
                                    const NullSpaceQualityOptions& options) {
  const int n = projector.dof();
  const int m_s = static_cast<int>(j_s.rows());
  assert(j_s.cols() == n);
  assert(m_s >= 1 && (m_s <= 3 || m_s == 6));
  const TaskJacobian secondary = j_s;

  NullSpaceQuality quality;
  // Eq. 7 and 8.
  quality.null_jacobian_transpose.noalias() = projector.transpose * secondary.transpose();
  // Eq. 9 (the projector's null space has at least n − m_P dimensions, so k never exceeds it).
  const int k = std::max(0, std::min(n - projector.task_dimension, m_s));
  quality.rank = k;
  quality.available_rank = std::min(projector.null_dimension(), m_s);
  if (k > 0) {
    // Eq. 8 on J_Nᵀ = Q C with Q = projector.range_basis orthonormal and C = Qᵀ J_Nᵀ:
    // J_N J_Nᵀ = Cᵀ C, so C ((n − r_P)×m_S, one row on the Panda) has J_Nᵀ's singular values
    // and right singular vectors, at a fraction of the cost of decomposing the n×m_S J_Nᵀ.
    JointTaskMatrix coordinates(projector.null_dimension(), m_s);
    coordinates.noalias() = projector.range_basis.transpose() * quality.null_jacobian_transpose;
    if (coordinates.rows() == 1) {
      // One row (k = 1): its SVD is its norm and its direction (the first axis if it is 0).
      const double norm = coordinates.norm();
      quality.sigma.setConstant(1, norm);
      quality.axes.setZero(m_s, 1);
      if (norm > 0.0) {
        quality.axes.col(0) = coordinates.row(0).transpose() / norm;
      } else {
        quality.axes(0, 0) = 1.0;
      }
    } else {
      const Eigen::JacobiSVD<JointTaskMatrix> svd(coordinates, Eigen::ComputeFullV);
      quality.sigma = svd.singularValues().head(k);
      quality.axes = svd.matrixV().leftCols(k);
    }
  } else {
    quality.sigma.resize(0);
    quality.axes.resize(m_s, 0);
  }

  // Directions (and null axes for a pose task) from each axis.
  const int linear_rows = std::min(m_s, 3);
  quality.directions.setZero(3, k);
  quality.null_axes.setZero(3, m_s == 6 ? k : 0);
  for (int i = 0; i < k; ++i) {
    auto axis = quality.axes.col(i);
    Eigen::Index largest = 0;
    axis.cwiseAbs().maxCoeff(&largest);
    if (axis(largest) < 0.0) axis = -axis;
    normalised_or_zero(axis.head(linear_rows), options.min_part_norm,
                       quality.directions.col(i).head(linear_rows));
    if (m_s == 6) {
      normalised_or_zero(axis.tail(3), options.min_part_norm, quality.null_axes.col(i));
    }
  }

  // Eq. 12; an empty null space controls nothing.
  quality.quality = k > 0 ? quality.sigma.prod() : 0.0;
  if (options.manipulability) quality.manipulability = manipulability(secondary);
  return quality;
}

double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& jacobian) {
  assert(jacobian.rows() >= 1 && jacobian.rows() <= kMaxTaskDim && jacobian.cols() <= kMaxDof);
  if (jacobian.rows() > jacobian.cols()) return 0.0;
  // Π σ_i = Π r_ii for Jᵀ = Q R, here by modified Gram–Schmidt on J's rows, whose R is as
  // accurate as Householder's (Björck & Paige 1992): a tenth of the cost of the SVD.
  TaskJacobian rows = jacobian;
  double product = 1.0;
  for (int i = 0; i < rows.rows(); ++i) {
    for (int j = 0; j < i; ++j)
      rows.row(i) -= rows.row(j).dot(rows.row(i)) * rows.row(j);
    const double r = rows.row(i).norm();
    if (!(r > 0.0)) return 0.0;
    product *= r;
    rows.row(i) /= r;
  }
  return product;
}

}  // namespace nsq::core
