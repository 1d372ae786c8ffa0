#pragma once
// Null-space posture control (paper §2.1, eq. 4–5): a joint-space torque that pulls the arm
// back to a posture q_d through the primary task's null space, so that after avoidance the
// self-motion returns instead of staying wherever the field left it. Two forms:
//
//   paper (eq. 5):  Γ_S = K_p P (Zᵀe) / ‖P (Zᵀe)‖ · ‖e‖ − K_v q̇,   e = q_d − q
//   projected_pd:   Γ_S = K_p e − K_v q̇
//
// both applied as N_Pᵀ Γ_S (eq. 2). In eq. 5, P_i are the projector's eigenvectors of
// eigenvalue 1 (NullSpaceProjector::torque_basis) and Z the joint motions they drive
// (joint_basis; Z = P for the kinematic projector): the whole error's magnitude ‖e‖ is applied
// along the basis direction on the side of the error, as eq. 14 does for a Cartesian force. With
// one redundant joint (the Panda under a 6-D task) this is eq. 5 exactly,
// K_p P_1 sgn(P_1·e) ‖e‖; with more, the span's direction (P Zᵀe normalised). The projected PD is
// the usual null-space posture impedance (Dietrich, Ott & Albu-Schäffer, IJRR 34(11), 2015,
// §4; the null-space stiffness of franka_example_controllers' Cartesian impedance controller).

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "core/bounded_matrix.hpp"
#include "core/nullspace_projector.hpp"

namespace nsq::core {

enum class PostureForm {
  kPaper,        ///< eq. 5: the error's magnitude along the projector's eigenvector(s)
  kProjectedPd,  ///< N_Pᵀ (K_p (q_d − q) − K_v q̇)
};

/// "paper" or "projected_pd".
const char* posture_form_name(PostureForm form);
/// The form with that name; nullopt for anything else.
std::optional<PostureForm> parse_posture_form(std::string_view name);

struct PostureTaskOptions {
  PostureForm form = PostureForm::kPaper;
  /// q_d, rad, n entries; empty: no posture task (the default).
  Eigen::VectorXd target;
  double kp = 20.0;  ///< K_p, N·m/rad
  double kv = 6.0;   ///< K_v, N·m·s/rad
  /// rad: below this null-space share ‖Zᵀe‖ of the error, eq. 5's direction is undefined and
  /// its stiffness term is 0 (e then has no component the null space can reduce).
  double direction_tolerance = 1e-12;

  bool enabled() const { return target.size() > 0; }
};

/// Eq. 5 through the projector: N_Pᵀ Γ_S with Γ_S = K_p P (Zᵀe)/‖P (Zᵀe)‖ ‖e‖ − K_v q̇,
/// e = q_d − q (rad), q̇ (rad/s); N·m. Lies in the range of N_Pᵀ. At q = q_d it is −K_v N_Pᵀ q̇
/// (−K_v q̇ for a self-motion q̇ under the kinematic projector). Preconditions: q, q_d, q̇
/// have projector.dof() entries; kp, kv ≥ 0.
JointVector paper_posture_torque(const NullSpaceProjector& projector,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& target,
                                 const Eigen::Ref<const Eigen::VectorXd>& v, double kp, double kv,
                                 double direction_tolerance = 1e-12);

/// The projected PD, N_Pᵀ (K_p (q_d − q) − K_v q̇), N·m. Preconditions as
/// paper_posture_torque.
JointVector projected_pd_posture_torque(const NullSpaceProjector& projector,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& target,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, double kp,
                                        double kv);

/// The posture torque of `options.form` (0 when the task is off), N·m. Allocation-free.
JointVector posture_torque(const PostureTaskOptions& options, const NullSpaceProjector& projector,
                           const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& v);

/// max_i |q_i − q_d,i|, rad: the largest joint's distance from the posture.
double posture_error(const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& target);

}  // namespace nsq::core
