#include "core/nullspace_projector.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/pseudo_inverse.hpp"

namespace nsq::core {
namespace {

// Flips v so that its largest-magnitude component is positive (a deterministic sign for
// vectors that an SVD defines only up to sign).
template <typename Derived>
void fix_sign(Eigen::MatrixBase<Derived>&& v) {
  Eigen::Index largest = 0;
  v.cwiseAbs().maxCoeff(&largest);
  if (v(largest) < 0.0) v = -v;
}

template <typename QrMatrix>
bool full_rank_basis_as(const JointTaskMatrix& j_p_transpose, double min_ratio,
                        bool singular_values, NullSpaceProjector& projector) {
  using RMatrix = Eigen::Matrix<double, QrMatrix::ColsAtCompileTime, QrMatrix::ColsAtCompileTime,
                                Eigen::ColMajor, QrMatrix::MaxColsAtCompileTime,
                                QrMatrix::MaxColsAtCompileTime>;
  using BasisMatrix =
      Eigen::Matrix<double, QrMatrix::RowsAtCompileTime, Eigen::Dynamic, Eigen::ColMajor,
                    QrMatrix::MaxRowsAtCompileTime, QrMatrix::MaxRowsAtCompileTime>;
  const int n = static_cast<int>(j_p_transpose.rows());
  const int m = static_cast<int>(j_p_transpose.cols());
  const QrMatrix decomposed = j_p_transpose;
  const Eigen::HouseholderQR<QrMatrix> qr(decomposed);
  const RMatrix r = qr.matrixQR().topRows(m).template triangularView<Eigen::Upper>();
  RMatrix r_inverse = RMatrix::Identity(m, m);
  r.template triangularView<Eigen::Upper>().solveInPlace(r_inverse);
  const double bound = r.squaredNorm() * r_inverse.squaredNorm();  // ≥ (σ_max/σ_min)²
  const bool certified = std::isfinite(bound) && bound * min_ratio * min_ratio < 1.0;
  if (singular_values || !certified) {
    RMatrix gram(m, m);
    gram.noalias() = r.transpose() * r;
    const Eigen::SelfAdjointEigenSolver<RMatrix> eigen(gram, Eigen::EigenvaluesOnly);
    const auto& lambda = eigen.eigenvalues();  // ascending
    if (!(lambda[0] > min_ratio * min_ratio * lambda[m - 1])) return false;
    projector.task_sigma = lambda.reverse().cwiseSqrt();
  } else {
    projector.task_sigma.resize(0);
  }
  projector.task_rank = m;
  const int d = n - m;
  BasisMatrix basis = BasisMatrix::Zero(n, d);
  basis.bottomRows(d).setIdentity();
  basis.applyOnTheLeft(qr.householderQ());
  projector.joint_basis = basis;
  return true;
}

// Full row rank, certified: J_Pᵀ = Q [R; 0] by Householder QR, null(J_P) = the last n − m_P
// columns of Q. False (nothing set) when J_P is wide of n or some σ is below `min_ratio` of the
// largest. With Rᵀ R = J_P J_Pᵀ, σ_max ≤ ‖R‖_F and σ_min ≥ 1/‖R⁻¹‖_F, so ‖R‖_F ‖R⁻¹‖_F <
// 1/min_ratio certifies the ratio without decomposing anything (a triangular inverse, a tenth
// of the eigenvalues' cost); only when that bound (at most m_P times pessimistic) fails, or
// when the singular values are asked for, are they computed, from the eigenvalues of Rᵀ R.
// A 7-joint arm under a 6-D task (the Panda's case) takes fixed-size matrices, at about half
// the cost of the bounded dynamic ones.
bool full_rank_basis(const JointTaskMatrix& j_p_transpose, double min_ratio, bool singular_values,
                     NullSpaceProjector& projector) {
  const int n = static_cast<int>(j_p_transpose.rows());
  const int m = static_cast<int>(j_p_transpose.cols());
  if (m > n || !(min_ratio < 1.0)) return false;
  if (n == 7 && m == 6) {
    return full_rank_basis_as<Eigen::Matrix<double, 7, 6>>(j_p_transpose, min_ratio,
                                                           singular_values, projector);
  }
  return full_rank_basis_as<JointTaskMatrix>(j_p_transpose, min_ratio, singular_values, projector);
}

// The part both projectors share: J_P's singular values, numerical rank and null-space basis.
// A well-conditioned J_P (the usual case) takes full_rank_basis; otherwise the SVD of
// J_Pᵀ (n×m_P) decides the rank and its left singular vectors beyond r_P span null(J_P).
NullSpaceProjector task_basis(ProjectorKind kind, const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                              const ProjectorOptions& options) {
  const int m = static_cast<int>(j_p.rows());
  const int n = static_cast<int>(j_p.cols());
  assert(m >= 1 && m <= kMaxTaskDim && n >= 1 && n <= kMaxDof);
  const JointTaskMatrix j_p_transpose = j_p.transpose();
  NullSpaceProjector projector;
  projector.kind = kind;
  projector.task_dimension = m;
  const double min_ratio =
      std::max(options.qr_min_sigma_ratio, 2.0 * options.relative_rank_tolerance);
  if (!full_rank_basis(j_p_transpose, min_ratio, options.task_singular_values, projector)) {
    const Eigen::JacobiSVD<JointTaskMatrix> svd(j_p_transpose, Eigen::ComputeFullU);
    projector.task_sigma = svd.singularValues();
    projector.task_rank = numerical_rank(projector.task_sigma, options.relative_rank_tolerance);
    projector.joint_basis = svd.matrixU().rightCols(n - projector.task_rank);
  }
  for (int i = 0; i < projector.null_dimension(); ++i)
    fix_sign(projector.joint_basis.col(i));
  return projector;
}

}  // namespace

const char* projector_name(ProjectorKind kind) {
  switch (kind) {
    case ProjectorKind::kDynamic:
      return "dynamic";
    case ProjectorKind::kStiffness:
      return "stiffness";
    case ProjectorKind::kKinematic:
      break;
  }
  return "kinematic";
}

std::optional<ProjectorKind> parse_projector_kind(std::string_view name) {
  if (name == "kinematic") return ProjectorKind::kKinematic;
  if (name == "dynamic") return ProjectorKind::kDynamic;
  if (name == "stiffness") return ProjectorKind::kStiffness;
  return std::nullopt;
}

bool is_projector_weight(const Eigen::Ref<const Eigen::MatrixXd>& weight,
                         double relative_symmetry_tolerance) {
  if (weight.rows() != weight.cols() || weight.size() == 0 || !weight.allFinite()) return false;
  const double scale = weight.cwiseAbs().maxCoeff();
  if ((weight - weight.transpose()).cwiseAbs().maxCoeff() > relative_symmetry_tolerance * scale)
    return false;
  const Eigen::LLT<Eigen::MatrixXd> llt(weight);
  return llt.info() == Eigen::Success;
}

NullSpaceProjector kinematic_projector(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                       const ProjectorOptions& options) {
  NullSpaceProjector projector = task_basis(ProjectorKind::kKinematic, j_p, options);
  // Eq. 3: I − J_Pᵀ (J_Pᵀ)⁺ is the orthogonal projector onto null(J_P), Z Zᵀ.
  const JointMatrix& z = projector.joint_basis;
  projector.transpose.noalias() = z * z.transpose();
  projector.torque_basis = z;
  projector.range_basis = z;
  return projector;
}

NullSpaceProjector weighted_projector(ProjectorKind kind,
                                      const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                      const Eigen::Ref<const Eigen::MatrixXd>& weight,
                                      const ProjectorOptions& options) {
  NullSpaceProjector projector = task_basis(kind, j_p, options);
  const int n = projector.dof();
  assert(weight.rows() == n && weight.cols() == n);
  const JointMatrix& z = projector.joint_basis;
  const int d = projector.null_dimension();
  if (d == 0) {
    projector.transpose.setZero(n, n);
    projector.torque_basis.resize(n, 0);
    projector.range_basis.resize(n, 0);
    return projector;
  }
  // N_Wᵀ = W Z (Zᵀ W Z)⁻¹ Zᵀ: with J^W = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹, N_W = I − J^W J_P is the
  // W-orthogonal projector onto null(J_P), which is this expression transposed (eq. 17–19 for
  // W = A).
  const JointMatrix w = weight;
  JointMatrix w_z(n, d);
  w_z.noalias() = w * z;
  JointMatrix z_w_z(d, d);
  z_w_z.noalias() = z.transpose() * w_z;
  const Eigen::LLT<JointMatrix> llt(z_w_z);
  assert(llt.info() == Eigen::Success && "the weight must be positive definite");
  JointMatrix weighted = z.transpose();  // becomes (Zᵀ W Z)⁻¹ Zᵀ
  llt.solveInPlace(weighted);
  projector.transpose.noalias() = w_z * weighted;
  projector.torque_basis = w_z;
  for (int i = 0; i < d; ++i)
    projector.torque_basis.col(i).normalize();
  // The range of N_Wᵀ is that of W Z: its orthonormal basis from a Householder QR, or, for a
  // one-dimensional null space (a 7-joint arm under a 6-D task), W z normalised.
  if (d == 1) {
    projector.range_basis = projector.torque_basis;
  } else {
    const Eigen::HouseholderQR<JointMatrix> range(w_z);
    projector.range_basis.setIdentity(n, d);
    projector.range_basis.applyOnTheLeft(range.householderQ());
  }
  return projector;
}

NullSpaceProjector dynamic_projector(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                     const Eigen::Ref<const Eigen::MatrixXd>& mass_matrix,
                                     const ProjectorOptions& options) {
  return weighted_projector(ProjectorKind::kDynamic, j_p, mass_matrix, options);
}

NullSpaceProjector stiffness_projector(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                       const ProjectorOptions& options) {
  return weighted_projector(ProjectorKind::kStiffness, j_p, options.stiffness, options);
}

NullSpaceProjector nullspace_projector(ProjectorKind kind,
                                       const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                       const Eigen::Ref<const Eigen::MatrixXd>& mass_matrix,
                                       const ProjectorOptions& options) {
  switch (kind) {
    case ProjectorKind::kDynamic:
      return dynamic_projector(j_p, mass_matrix, options);
    case ProjectorKind::kStiffness:
      return stiffness_projector(j_p, options);
    case ProjectorKind::kKinematic:
      break;
  }
  return kinematic_projector(j_p, options);
}

WeightedInverse weighted_inverse(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                 const Eigen::Ref<const Eigen::MatrixXd>& weight,
                                 const ProjectorOptions& options) {
  const int m = static_cast<int>(j_p.rows());
  const int n = static_cast<int>(j_p.cols());
  assert(m >= 1 && m <= kMaxTaskDim && n >= 1 && n <= kMaxDof);
  assert(weight.rows() == n && weight.cols() == n);
  const JointMatrix w = weight;
  const Eigen::LLT<JointMatrix> llt(w);
  assert(llt.info() == Eigen::Success && "the weight must be positive definite");
  // J̃ᵀ = L⁻¹ J_Pᵀ; J^W = L⁻ᵀ J̃⁺ = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹ at full rank.
  JointTaskMatrix weighted_transpose = j_p.transpose();
  llt.matrixL().solveInPlace(weighted_transpose);
  const Eigen::JacobiSVD<JointTaskMatrix> svd(weighted_transpose,
                                              Eigen::ComputeThinU | Eigen::ComputeThinV);
  WeightedInverse result;
  result.rank = numerical_rank(svd.singularValues(), options.relative_rank_tolerance);
  const int r = result.rank;
  // J̃ = V S Uᵀ, so J̃⁺ = U_r S_r⁻¹ V_rᵀ.
  JointTaskMatrix u_scaled = svd.matrixU().leftCols(r);
  for (int i = 0; i < r; ++i)
    u_scaled.col(i) /= svd.singularValues()[i];
  result.matrix.setZero(n, m);
  if (r > 0) result.matrix.noalias() = u_scaled * svd.matrixV().leftCols(r).transpose();
  llt.matrixU().solveInPlace(result.matrix);
  return result;
}

DynamicallyConsistentInverse dynamically_consistent_inverse(
    const Eigen::Ref<const Eigen::MatrixXd>& j_p,
    const Eigen::Ref<const Eigen::MatrixXd>& mass_matrix, const ProjectorOptions& options) {
  return weighted_inverse(j_p, mass_matrix, options);
}

JointVector project_onto_basis(const NullSpaceProjector& projector, int i,
                               const Eigen::Ref<const Eigen::VectorXd>& tau) {
  assert(i >= 0 && i < projector.null_dimension() && tau.size() == projector.dof());
  const auto b = projector.torque_basis.col(i);
  return b * b.dot(tau);
}

}  // namespace nsq::core
