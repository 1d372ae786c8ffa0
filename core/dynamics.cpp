#include "core/dynamics.hpp"

#include <cassert>

#include "core/spatial.hpp"

namespace nsq::core {
namespace {

using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

// The recursive Newton–Euler algorithm in the world frame; a null `v` or `a` stands for zero.
void newton_euler(const Model& model, Data& data, const VectorRef* v, const VectorRef* a,
                  const Eigen::Vector3d& gravity, Eigen::VectorXd& tau) {
  const int n = model.nq();
  // A uniform gravity field is the base accelerating upwards: a_0 = [−g; 0].
  Vector6d base_acceleration;
  base_acceleration << -gravity, Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const int parent = model.joints[i].parent;
    const Vector6d& s = data.motion_subspace[i];
    Vector6d& velocity = data.velocity[i];
    Vector6d& acceleration = data.acceleration[i];
    velocity = parent >= 0 ? data.velocity[parent] : Vector6d::Zero();
    acceleration = parent >= 0 ? data.acceleration[parent] : base_acceleration;
    if (v != nullptr) {
      velocity += s * (*v)[i];
      // Ṡ = v × S for a motion subspace fixed in the moving body (world-frame representation).
      acceleration += cross_motion(velocity, s) * (*v)[i];
    }
    if (a != nullptr) acceleration += s * (*a)[i];
    const Matrix6d& inertia = data.body_inertia[i];
    data.force[i] = inertia * acceleration;
    if (v != nullptr) data.force[i] += cross_force(velocity, inertia * velocity);
  }
  for (int i = n - 1; i >= 0; --i) {
    tau[i] = data.motion_subspace[i].dot(data.force[i]);
    const int parent = model.joints[i].parent;
    if (parent >= 0) data.force[parent] += data.force[i];
  }
}

}  // namespace

const Eigen::MatrixXd& compute_mass_matrix(const Model& model, Data& data) {
  const int n = model.nq();
  for (int i = 0; i < n; ++i)
    data.composite_inertia[i] = data.body_inertia[i];
  // Joints are in topological order: children after parents, so a reverse sweep
  // accumulates each subtree's composite inertia into its root.
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.joints[i].parent;
    if (parent >= 0) data.composite_inertia[parent] += data.composite_inertia[i];
  }
  for (int i = 0; i < n; ++i) {
    const Vector6d f = data.composite_inertia[i] * data.motion_subspace[i];
    for (int j : model.supports[i]) {
      const double a = data.motion_subspace[j].dot(f);
      data.mass_matrix(i, j) = a;
      data.mass_matrix(j, i) = a;
    }
  }
  return data.mass_matrix;
}

const Eigen::VectorXd& rnea(const Model& model, Data& data, const VectorRef& v, const VectorRef& a,
                            const Eigen::Vector3d& gravity) {
  assert(v.size() == model.nq() && a.size() == model.nq());
  newton_euler(model, data, &v, &a, gravity, data.tau);
  return data.tau;
}

const Eigen::VectorXd& compute_gravity(const Model& model, Data& data,
                                       const Eigen::Vector3d& gravity) {
  newton_euler(model, data, nullptr, nullptr, gravity, data.gravity);
  return data.gravity;
}

const Eigen::VectorXd& compute_coriolis(const Model& model, Data& data, const VectorRef& v) {
  assert(v.size() == model.nq());
  newton_euler(model, data, &v, nullptr, Eigen::Vector3d::Zero(), data.coriolis);
  return data.coriolis;
}

const Eigen::VectorXd& compute_nonlinear_effects(const Model& model, Data& data, const VectorRef& v,
                                                 const Eigen::Vector3d& gravity) {
  assert(v.size() == model.nq());
  newton_euler(model, data, &v, nullptr, gravity, data.tau);
  return data.tau;
}

double kinetic_energy(const Model& model, Data& data, const VectorRef& v) {
  double energy = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const int parent = model.joints[i].parent;
    data.velocity[i] =
        (parent >= 0 ? data.velocity[parent] : Vector6d::Zero()) + data.motion_subspace[i] * v[i];
    energy += 0.5 * data.velocity[i].dot(data.body_inertia[i] * data.velocity[i]);
  }
  return energy;
}

double potential_energy(const Model& model, const Data& data, const Eigen::Vector3d& gravity) {
  double energy = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const Inertial& body = model.joints[i].body;
    energy -= body.mass * gravity.dot(data.joint_pose[i] * body.com);
  }
  return energy;
}

}  // namespace nsq::core
