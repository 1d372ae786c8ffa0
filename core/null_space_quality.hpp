#pragma once
// Null-space quality (paper §2.2–2.3): the null-projected secondary-task Jacobian
// J_Nᵀ = N_Pᵀ J_Sᵀ (eq. 7), its SVD J_Nᵀ = U S Vᵀ (eq. 8), the rank k (eq. 9), the quality
// Q = σ_1 ⋯ σ_k (eq. 12), the ellipsoid with axes V_i and half-lengths σ_i (eq. 13) and its unit
// controllable directions; Yoshikawa's manipulability w for comparison. Allocation-free.
//
// Conventions: J_S is the m_S×n Jacobian of the secondary task in the world frame, linear rows
// first: m_S = 3 for a point (translational Jacobian), 6 for a link pose [v; ω], 1–2 for a
// planar point. Singular values carry J_S's units (m/rad for a point on a revolute arm).

#include <Eigen/Core>

#include "core/bounded_matrix.hpp"
#include "core/nullspace_projector.hpp"

namespace nsq::core {

struct NullSpaceQualityOptions {
  /// A translational (or rotational) part of an axis V_i whose norm is ≤ this is reported as
  /// the zero vector instead of being normalised (dimensionless; V_i is a unit vector).
  double min_part_norm = 1e-12;
  /// Also compute Yoshikawa's w (false: NullSpaceQuality::manipulability is left 0, for a
  /// caller that does not read it every time, such as the controller's tick).
  bool manipulability = true;
};

/// The null-space quality of one secondary task under one projector.
struct NullSpaceQuality {
  /// J_Nᵀ = N_Pᵀ J_Sᵀ, n×m_S (eq. 7): maps a secondary-task force to null-space joint torque.
  JointTaskMatrix null_jacobian_transpose;
  /// k = min(n − m_P, m_S) (eq. 9, 0 when m_P ≥ n), m_P the rows of J_P: the number of
  /// non-trivial singular values. It counts the directions the task structure provides, so a
  /// σ_i that has dropped towards 0 (a singularity) stays in and Q drops with it. It does not
  /// follow J_P's numerical rank: when J_P is singular the projector allows n − r_P > n − m_P
  /// joint motions (see available_rank), and Q stays the product of the k largest σ_i —
  /// with k = min(n − r_P, m_S), Q would multiply in a σ that is often structurally 0 and
  /// report a collapse exactly where the null space has grown (the Panda at q = 0).
  /// Pass J_P with independent rows only (e.g. 2 rows for a planar position task).
  int rank = 0;
  /// min(n − r_P, m_S), r_P J_P's numerical rank: the directions the projector in use really
  /// allows; larger than `rank` only at a singular primary task.
  int available_rank = 0;
  /// σ_1 ≥ … ≥ σ_k of J_Nᵀ (eq. 8): the ellipsoid's half-lengths, units of J_S.
  TaskVector sigma;
  /// V_1 … V_k, m_S×k, orthonormal columns (eq. 8, 13): the ellipsoid's axes in the secondary
  /// task space. Each column's sign is fixed so that its largest-magnitude component is
  /// positive (an SVD defines it only up to sign).
  TaskMatrix axes;
  /// V_iX, 3×k: the translational part (first min(m_S, 3) rows, zero-padded) of each axis,
  /// normalised: the directions in which the control point can move without disturbing the
  /// primary task. For m_S = 3 these are the axes themselves.
  DirectionMatrix directions;
  /// For m_S = 6 only (else 3×0): the rotational part (rows 3–5) of each axis, normalised — the
  /// null axis about which the body turns in the null space (eq. 15, see null_axis.hpp).
  DirectionMatrix null_axes;
  /// Q = σ_1 ⋯ σ_k (eq. 12), units of J_S to the k-th power; 0 when k = 0 (no redundancy).
  double quality = 0.0;
  /// w = sqrt(det(J_S J_Sᵀ)) (Yoshikawa), the unprojected measure to compare Q with.
  double manipulability = 0.0;
};

/// Null-space quality of the secondary task with Jacobian J_S (m_S×n, world frame) under the
/// primary-task projector (eq. 7–13). Precondition: J_S has projector.dof() columns and
/// 1 ≤ m_S ≤ 3 or m_S = 6.
NullSpaceQuality null_space_quality(const NullSpaceProjector& projector,
                                    const Eigen::Ref<const Eigen::MatrixXd>& j_s,
                                    const NullSpaceQualityOptions& options = {});

/// Yoshikawa's manipulability w = sqrt(det(J Jᵀ)) of an m×n Jacobian, the product of its
/// singular values, computed as Π r_ii of a QR of Jᵀ (0 when m > n).
/// Precondition: 1 ≤ m ≤ kMaxTaskDim, n ≤ kMaxDof.
double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& jacobian);

}  // namespace nsq::core
