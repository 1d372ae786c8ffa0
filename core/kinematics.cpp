#include "core/kinematics.hpp"

#include <cassert>

#include "core/spatial.hpp"

namespace nsq::core {

Data::Data(const Model& model)
    : q(Eigen::VectorXd::Zero(model.nq())),
      joint_pose(model.nq(), Eigen::Isometry3d::Identity()),
      motion_subspace(model.nq(), Vector6d::Zero()),
      body_inertia(model.nq(), Matrix6d::Zero()),
      composite_inertia(model.nq(), Matrix6d::Zero()),
      velocity(model.nq(), Vector6d::Zero()),
      acceleration(model.nq(), Vector6d::Zero()),
      force(model.nq(), Vector6d::Zero()),
      mass_matrix(Eigen::MatrixXd::Zero(model.nq(), model.nq())),
      tau(Eigen::VectorXd::Zero(model.nq())),
      gravity(Eigen::VectorXd::Zero(model.nq())),
      coriolis(Eigen::VectorXd::Zero(model.nq())) {}

void forward_kinematics(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& q) {
  assert(q.size() == model.nq());
  data.q = q;
  for (int i = 0; i < model.nq(); ++i) {
    const Joint& joint = model.joints[i];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.type == JointType::kPrismatic) {
      motion.translation() = joint.axis * q[i];
    } else {
      motion.linear() = Eigen::AngleAxisd(q[i], joint.axis).toRotationMatrix();
    }
    const Eigen::Isometry3d& parent =
        joint.parent >= 0 ? data.joint_pose[joint.parent] : Eigen::Isometry3d::Identity();
    Eigen::Isometry3d& pose = data.joint_pose[i];
    pose = parent * joint.placement * motion;

    // Joint motion subspace at the world origin: [p × a; a] (revolute), [a; 0] (prismatic).
    const Eigen::Vector3d axis = pose.linear() * joint.axis;
    Vector6d& s = data.motion_subspace[i];
    if (joint.type == JointType::kPrismatic) {
      s << axis, Eigen::Vector3d::Zero();
    } else {
      s << pose.translation().cross(axis), axis;
    }

    const Eigen::Matrix3d& r = pose.linear();
    data.body_inertia[i] = spatial_inertia(joint.body.mass, pose * joint.body.com,
                                           r * joint.body.inertia * r.transpose());
  }
}

Eigen::Isometry3d link_pose(const Model& model, const Data& data, int link) {
  const Link& l = model.links[link];
  if (l.joint < 0) return l.placement;
  return data.joint_pose[l.joint] * l.placement;
}

void world_point_jacobian(const Model& model, const Data& data, int link,
                          const Eigen::Vector3d& point_in_world,
                          Eigen::Ref<Eigen::MatrixXd> jacobian) {
  assert(jacobian.rows() == 3 && jacobian.cols() == model.nq());
  jacobian.setZero();
  const int joint = model.links[link].joint;
  if (joint < 0) return;
  // The point's velocity is v_O + ω × x for each supporting joint's unit motion [v_O; ω].
  for (int j : model.supports[joint]) {
    const Vector6d& s = data.motion_subspace[j];
    jacobian.col(j) = s.head<3>() + s.tail<3>().cross(point_in_world);
  }
}

void point_jacobian(const Model& model, const Data& data, int link,
                    const Eigen::Vector3d& point_in_link, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  world_point_jacobian(model, data, link, link_pose(model, data, link) * point_in_link, jacobian);
}

void link_jacobian(const Model& model, const Data& data, int link,
                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
  assert(jacobian.rows() == 6 && jacobian.cols() == model.nq());
  jacobian.setZero();
  const int joint = model.links[link].joint;
  if (joint < 0) return;
  const Eigen::Vector3d origin = link_pose(model, data, link).translation();
  for (int j : model.supports[joint]) {
    const Vector6d& s = data.motion_subspace[j];
    jacobian.col(j).head<3>() = s.head<3>() + s.tail<3>().cross(origin);
    jacobian.col(j).tail<3>() = s.tail<3>();
  }
}

// Spatial velocities and q̈ = 0 accelerations at the world origin: v_i = v_λ(i) + S_i q̇_i,
// a_i = a_λ(i) + (v_i ×ₘ S_i) q̇_i (Featherstone, RBDA §5.3, with Ṡ_i = v_i ×ₘ S_i).
void bias_accelerations(const Model& model, Data& data,
                        const Eigen::Ref<const Eigen::VectorXd>& v) {
  assert(v.size() == model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    const int parent = model.joints[i].parent;
    const Vector6d& s = data.motion_subspace[i];
    data.velocity[i] = s * v[i];
    if (parent >= 0) data.velocity[i] += data.velocity[parent];
    data.acceleration[i] = cross_motion(data.velocity[i], s) * v[i];
    if (parent >= 0) data.acceleration[i] += data.acceleration[parent];
  }
}

namespace {

// From spatial to classical at a world point p of joint `joint`'s body:
// a_p = a_O + α × p + ω × (v_O + ω × p).
Eigen::Vector3d classical_acceleration(const Data& data, int joint, const Eigen::Vector3d& p) {
  const Vector6d& vel = data.velocity[joint];
  const Vector6d& acc = data.acceleration[joint];
  const Eigen::Vector3d omega = vel.tail<3>();
  return acc.head<3>() + acc.tail<3>().cross(p) + omega.cross(vel.head<3>() + omega.cross(p));
}

}  // namespace

Vector6d link_bias_acceleration(const Model& model, Data& data, int link,
                                const Eigen::Ref<const Eigen::VectorXd>& v) {
  bias_accelerations(model, data, v);
  const int joint = model.links[link].joint;
  if (joint < 0) return Vector6d::Zero();
  Vector6d out;
  out.head<3>() = classical_acceleration(data, joint, link_pose(model, data, link).translation());
  out.tail<3>() = data.acceleration[joint].tail<3>();
  return out;
}

Eigen::Vector3d world_point_bias_acceleration(const Model& model, const Data& data, int link,
                                              const Eigen::Vector3d& point_in_world) {
  const int joint = model.links[link].joint;
  if (joint < 0) return Eigen::Vector3d::Zero();
  return classical_acceleration(data, joint, point_in_world);
}

}  // namespace nsq::core
