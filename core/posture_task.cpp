#include "core/posture_task.hpp"

#include <cassert>

namespace nsq::core {

const char* posture_form_name(PostureForm form) {
  return form == PostureForm::kProjectedPd ? "projected_pd" : "paper";
}

std::optional<PostureForm> parse_posture_form(std::string_view name) {
  for (PostureForm form : {PostureForm::kPaper, PostureForm::kProjectedPd}) {
    if (name == posture_form_name(form)) return form;
  }
  return std::nullopt;
}

JointVector paper_posture_torque(const NullSpaceProjector& projector,
                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const Eigen::Ref<const Eigen::VectorXd>& target,
                                 const Eigen::Ref<const Eigen::VectorXd>& v, double kp, double kv,
                                 double direction_tolerance) {
  const int n = projector.dof();
  assert(q.size() == n && target.size() == n && v.size() == n);
  // Damping through the projector: N_Pᵀ (−K_v q̇).
  JointVector damping = -kv * v;
  JointVector tau(n);
  tau.noalias() = projector.transpose * damping;
  const int d = projector.null_dimension();
  if (d == 0) return tau;
  const JointVector error = target - q;
  // Zᵀe: the error's components along the joint motions the null space allows.
  JointVector along(d);
  along.noalias() = projector.joint_basis.transpose() * error;
  if (!(along.norm() > direction_tolerance)) return tau;
  // P (Zᵀe): the torque that drives those motions (eigenvalue 1: it passes N_Pᵀ unchanged).
  JointVector direction(n);
  direction.noalias() = projector.torque_basis * along;
  const double norm = direction.norm();
  if (!(norm > 0.0)) return tau;
  tau += (kp * error.norm() / norm) * direction;
  return tau;
}

JointVector projected_pd_posture_torque(const NullSpaceProjector& projector,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& target,
                                        const Eigen::Ref<const Eigen::VectorXd>& v, double kp,
                                        double kv) {
  const int n = projector.dof();
  assert(q.size() == n && target.size() == n && v.size() == n);
  const JointVector pd = kp * (target - q) - kv * v;
  JointVector tau(n);
  tau.noalias() = projector.transpose * pd;
  return tau;
}

JointVector posture_torque(const PostureTaskOptions& options, const NullSpaceProjector& projector,
                           const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (!options.enabled()) return JointVector::Zero(projector.dof());
  if (options.form == PostureForm::kProjectedPd) {
    return projected_pd_posture_torque(projector, q, options.target, v, options.kp, options.kv);
  }
  return paper_posture_torque(projector, q, options.target, v, options.kp, options.kv,
                              options.direction_tolerance);
}

double posture_error(const Eigen::Ref<const Eigen::VectorXd>& q,
                     const Eigen::Ref<const Eigen::VectorXd>& target) {
  assert(q.size() == target.size());
  return q.size() == 0 ? 0.0 : (q - target).cwiseAbs().maxCoeff();
}

}  // namespace nsq::core
