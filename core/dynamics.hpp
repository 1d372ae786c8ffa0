#pragma once
// Rigid-body dynamics over Model + Data: joint-space inertia (CRBA), inverse dynamics (RNEA),
// gravity and Coriolis torques, energies. Allocation-free. Every function requires
// forward_kinematics(model, data, q) at the configuration of interest.

#include <Eigen/Core>

#include "core/data.hpp"
#include "core/model.hpp"

namespace nsq::core {

/// Standard gravity along −z of the base frame, m/s² (the value PANDA.md's references use).
inline const Eigen::Vector3d kStandardGravity(0.0, 0.0, -9.81);

/// Joint-space inertia matrix A(q) by the composite rigid-body algorithm; fills
/// data.mass_matrix (symmetric, both triangles).
const Eigen::MatrixXd& compute_mass_matrix(const Model& model, Data& data);

/// Inverse dynamics τ = A(q) q̈ + h(q, q̇) + g(q) by the recursive Newton–Euler algorithm;
/// `gravity` is the acceleration of gravity in the base frame (m/s²). Fills data.tau.
const Eigen::VectorXd& rnea(const Model& model, Data& data,
                            const Eigen::Ref<const Eigen::VectorXd>& v,
                            const Eigen::Ref<const Eigen::VectorXd>& a,
                            const Eigen::Vector3d& gravity = kStandardGravity);

/// g(q): the joint torque that holds the arm still against `gravity`. Fills data.gravity.
const Eigen::VectorXd& compute_gravity(const Model& model, Data& data,
                                       const Eigen::Vector3d& gravity = kStandardGravity);

/// h(q, q̇): Coriolis and centrifugal torques, without gravity. Fills data.coriolis.
const Eigen::VectorXd& compute_coriolis(const Model& model, Data& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& v);

/// h(q, q̇) + g(q): the torque that cancels the Coriolis, centrifugal and gravity effects
/// (Pinocchio's nonLinearEffects), in one Newton–Euler pass; rnea with q̈ = 0. Fills data.tau.
const Eigen::VectorXd& compute_nonlinear_effects(const Model& model, Data& data,
                                                 const Eigen::Ref<const Eigen::VectorXd>& v,
                                                 const Eigen::Vector3d& gravity = kStandardGravity);
/// Kinetic energy ½ q̇ᵀ A(q) q̇, J (computed from body velocities, not from data.mass_matrix).
double kinetic_energy(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v);

/// Potential energy −Σ m_i gravity·c_i of the moving bodies, J (zero at the base origin).
double potential_energy(const Model& model, const Data& data,
                        const Eigen::Vector3d& gravity = kStandardGravity);

}  // namespace nsq::core
