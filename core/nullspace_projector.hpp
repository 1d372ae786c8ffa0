#pragma once
// Null-space projectors of a primary task (paper §2.1, §2.4): the kinematic projector
// N_Pᵀ = I − J_Pᵀ (J_Pᵀ)⁺ (eq. 3), the dynamically consistent one N̄_Pᵀ = I − J_Pᵀ J̄_Pᵀ with
// J̄_P = A⁻¹ J_Pᵀ (J_P A⁻¹ J_Pᵀ)⁻¹ (eq. 17–19), and the stiffness-consistent one, all three the
// weighted projector N_Wᵀ = I − J_Pᵀ (J^W)ᵀ of the generalised inverse
// J^W = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹ for a symmetric positive-definite joint weight W: W = I
// (static consistency), W = A(q) (dynamic consistency), W = K_q the joint stiffness (stiffness
// consistency). This follows Dietrich, Ott & Albu-Schäffer, "An overview of null space
// projections for redundant, torque-controlled robots", IJRR 34(11), 2015: their weighted
// pseudoinverse and torque projector I − Jᵀ (J^{W+})ᵀ, with the three weightings they compare.
// Also the joint basis (eq. 4) and torques along one basis vector (eq. 5–6). Undamped, with an
// explicit rank tolerance; allocation-free.
//
// Conventions: J_P is m_P×n (any m_P ≤ kMaxTaskDim: a 6-D pose [v; ω], a 2-D planar position,
// ...), n ≤ kMaxDof. A projector acts on joint torques: Γ = J_Pᵀ F_P + N_Pᵀ Γ_0 (eq. 2). The
// numerical rank r_P of J_P is decided once, on J_P's singular values, and both projectors
// remove exactly those r_P directions, so at a singular primary task the null space grows to
// n − r_P instead of the projector blowing up.

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "core/bounded_matrix.hpp"

namespace nsq::core {

enum class ProjectorKind {
  kKinematic,  ///< N_Pᵀ = I − J_Pᵀ (J_Pᵀ)⁺ (eq. 3): symmetric, statically consistent
  kDynamic,  ///< N̄_Pᵀ = I − J_Pᵀ J̄_Pᵀ (eq. 17–19): dynamically consistent, not symmetric
  /// N_Kᵀ = I − J_Pᵀ (J^K)ᵀ with W = K_q (ProjectorOptions::stiffness): stiffness consistent,
  /// a null-space torque deflects the joints (Δq = K_q⁻¹ τ) without moving the task
  kStiffness,
};

/// "kinematic", "dynamic" or "stiffness".
const char* projector_name(ProjectorKind kind);

/// The kind named "kinematic", "dynamic" or "stiffness"; nullopt for anything else.
std::optional<ProjectorKind> parse_projector_kind(std::string_view name);

struct ProjectorOptions {
  /// J_P's singular values σ_i ≤ relative_rank_tolerance · σ_1 count as zero (dimensionless):
  /// they set the primary task's numerical rank r_P.
  double relative_rank_tolerance = 1e-9;
  /// When every singular value of J_P exceeds this fraction of the largest (and the rank
  /// tolerance), J_P has full row rank, its singular values are taken from the eigenvalues of
  /// J_P J_Pᵀ (relative error below 1e-12 at this bound) and null(J_P) from a Householder QR
  /// of J_Pᵀ: under half the cost of the SVD, which is used otherwise, near singularities
  /// (dimensionless; ≥ 1 always takes the SVD).
  double qr_min_sigma_ratio = 1e-2;
  /// Fill NullSpaceProjector::task_sigma. Off, a well-conditioned J_P's rank is certified by
  /// a bound instead and task_sigma is left empty (the projector itself is the same); the
  /// controller's tick, which never reads them, turns this off.
  bool task_singular_values = true;
  /// K_q, n×n symmetric positive definite (N·m/rad): the joint stiffness the stiffness kind
  /// weights with; the other kinds ignore it. The projector does not change when K_q is scaled.
  JointMatrix stiffness;
};

/// True when W is square, finite, symmetric to `relative_symmetry_tolerance` · max|W_ij| and
/// positive definite (its Cholesky factorisation succeeds): a valid projector weight.
bool is_projector_weight(const Eigen::Ref<const Eigen::MatrixXd>& weight,
                         double relative_symmetry_tolerance = 1e-12);

/// A null-space projector and its joint basis.
struct NullSpaceProjector {
  ProjectorKind kind = ProjectorKind::kKinematic;
  /// N_Pᵀ (or N̄_Pᵀ), n×n: maps a joint torque Γ_0 to the part N_Pᵀ Γ_0 that leaves the primary
  /// task undisturbed. Idempotent; symmetric for the kinematic kind.
  JointMatrix transpose;
  /// Z, n×(n − r_P): orthonormal basis of null(J_P), the joint motions the primary task allows.
  /// For the kinematic kind these are N_Pᵀ's eigenvectors of eigenvalue 1 (eq. 4); for the
  /// weighted kinds (dynamic, stiffness) they span the range of N_W (N_W Z = Z). Each column's sign
  /// is fixed so that its largest-magnitude component is positive.
  JointMatrix joint_basis;
  /// B, n×(n − r_P): unit eigenvectors of `transpose` with eigenvalue 1 (N_Pᵀ b_i = b_i), column
  /// i being the torque direction that drives the joints along joint_basis column i (eq. 5–6):
  /// b_i = z_i (kinematic), b_i = W z_i / ‖W z_i‖ (W = A or K_q, so that W⁻¹ b_i ∥ z_i).
  JointMatrix torque_basis;
  /// Q, n×(n − r_P): an orthonormal basis of the range of `transpose` (N_Pᵀ = Q Qᵀ N_Pᵀ): Z for
  /// the kinematic kind, W Z orthonormalised for the weighted ones. N_Pᵀ M and the small
  /// (n − r_P)-row matrix Qᵀ N_Pᵀ M have the same singular values and right singular vectors,
  /// which is how null_space_quality decomposes J_Nᵀ (eq. 8) cheaply.
  JointMatrix range_basis;
  /// Singular values of J_P, descending (min(m_P, n) of them). With task_singular_values off
  /// they are empty whenever the bound alone certified J_P's full row rank.
  TaskVector task_sigma;
  int task_dimension = 0;  ///< m_P, the rows of J_P
  int task_rank = 0;       ///< r_P, the numerical rank of J_P

  /// n, the number of joints.
  int dof() const { return static_cast<int>(joint_basis.rows()); }
  /// n − r_P, the dimension of the null space.
  int null_dimension() const { return static_cast<int>(joint_basis.cols()); }
};

/// Kinematic projector N_Pᵀ = I − J_Pᵀ (J_Pᵀ)⁺ (eq. 3) of the m_P×n task Jacobian J_P, computed
/// as Z Zᵀ from the SVD of J_P. Precondition: 1 ≤ m_P ≤ kMaxTaskDim, 1 ≤ n ≤ kMaxDof.
NullSpaceProjector kinematic_projector(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                       const ProjectorOptions& options = {});

/// Dynamically consistent projector N̄_Pᵀ = I − J_Pᵀ J̄_Pᵀ, J̄_P = A⁻¹ J_Pᵀ (J_P A⁻¹ J_Pᵀ)⁻¹
/// (eq. 17–19), for the joint-space inertia A (n×n, symmetric positive definite, kg·m²).
/// Computed in the equivalent form N̄_Pᵀ = A Z (Zᵀ A Z)⁻¹ Zᵀ with Z the basis of null(J_P):
/// equal to eq. 18 when J_P has full row rank, and its A-weighted generalisation (the rank-r_P
/// generalised inverse) when not. Then J_P A⁻¹ N̄_Pᵀ = 0: null-space torques cause no
/// primary-task acceleration. Preconditions as kinematic_projector; A is n×n.
NullSpaceProjector dynamic_projector(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                     const Eigen::Ref<const Eigen::MatrixXd>& mass_matrix,
                                     const ProjectorOptions& options = {});

/// Weighted projector N_Wᵀ = I − J_Pᵀ (J^W)ᵀ, J^W = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹, for a symmetric
/// positive-definite joint weight W (n×n): the W-orthogonal projector onto null(J_P), so
/// J_P W⁻¹ N_Wᵀ = 0. Computed, like dynamic_projector (which is this with W = A), as
/// N_Wᵀ = W Z (Zᵀ W Z)⁻¹ Zᵀ; torque_basis b_i = W z_i / ‖W z_i‖ (W⁻¹ b_i ∥ z_i), range_basis the
/// orthonormalised W Z. With W = I the matrix is kinematic_projector's. `kind` only labels the
/// result (which W this is). Preconditions as kinematic_projector; is_projector_weight(W).
NullSpaceProjector weighted_projector(ProjectorKind kind,
                                      const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                      const Eigen::Ref<const Eigen::MatrixXd>& weight,
                                      const ProjectorOptions& options = {});

/// Stiffness-consistent projector: weighted_projector with W = options.stiffness (K_q). Then
/// J_P K_q⁻¹ N_Kᵀ = 0: a null-space torque's static joint deflection leaves the task unmoved.
/// Preconditions as weighted_projector for W = options.stiffness.
NullSpaceProjector stiffness_projector(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                       const ProjectorOptions& options);

/// The projector of `kind`: kinematic (W = I), dynamic (W = `mass_matrix`), stiffness
/// (W = options.stiffness). `mass_matrix` is read by the dynamic kind only.
NullSpaceProjector nullspace_projector(ProjectorKind kind,
                                       const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                       const Eigen::Ref<const Eigen::MatrixXd>& mass_matrix,
                                       const ProjectorOptions& options = {});

/// A weighted generalised inverse J^W and the rank of J_P it was computed with.
struct WeightedInverse {
  JointTaskMatrix matrix;  ///< J^W, n×m_P
  int rank = 0;            ///< numerical rank of J_P L⁻ᵀ (W = L Lᵀ), the same as J_P's
};
/// J̄_P, the weighted inverse with W = A.
using DynamicallyConsistentInverse = WeightedInverse;

/// Weighted generalised inverse J^W = W⁻¹ J_Pᵀ (J_P W⁻¹ J_Pᵀ)⁻¹ for a symmetric positive-definite
/// W (n×n): the right inverse of J_P whose joint motions have the least W-norm. Computed as
/// L⁻ᵀ (J_P L⁻ᵀ)⁺ with W = L Lᵀ, so a rank-deficient J_P gets the rank-truncated inverse.
/// Preconditions as weighted_projector.
WeightedInverse weighted_inverse(const Eigen::Ref<const Eigen::MatrixXd>& j_p,
                                 const Eigen::Ref<const Eigen::MatrixXd>& weight,
                                 const ProjectorOptions& options = {});

/// Dynamically consistent generalised inverse J̄_P = A⁻¹ J_Pᵀ (J_P A⁻¹ J_Pᵀ)⁻¹ (eq. 19), the
/// inverse that maps a task acceleration to the joint acceleration of least kinetic energy.
/// weighted_inverse with W = A, so a rank-deficient J_P gets the rank-truncated inverse rather
/// than a singular (J_P A⁻¹ J_Pᵀ)⁻¹. Preconditions as dynamic_projector.
DynamicallyConsistentInverse dynamically_consistent_inverse(
    const Eigen::Ref<const Eigen::MatrixXd>& j_p,
    const Eigen::Ref<const Eigen::MatrixXd>& mass_matrix, const ProjectorOptions& options = {});

/// The part of the joint torque Γ (N·m) along the i-th eigenvector of the projector
/// (eq. 5–6): Γ_i = b_i b_iᵀ Γ with b_i = torque_basis column i. It passes the projector
/// unchanged (N_Pᵀ Γ_i = Γ_i), so it does not disturb the primary task, and it drives the joint
/// motion z_i alone (for the dynamic kind exactly: A⁻¹ Γ_i ∥ z_i; stiffness: K_q⁻¹ Γ_i ∥ z_i).
/// Precondition: 0 ≤ i < null_dimension(), Γ has n entries.
JointVector project_onto_basis(const NullSpaceProjector& projector, int i,
                               const Eigen::Ref<const Eigen::VectorXd>& tau);

}  // namespace nsq::core
