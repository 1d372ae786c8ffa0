#pragma once
// Forward kinematics and Jacobians over Model + Data. Allocation-free.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/data.hpp"
#include "core/model.hpp"

namespace nsq::core {

/// Computes every joint frame's world pose, the joints' motion subspaces and the bodies'
/// spatial inertias at q (size model.nq()). Every other algorithm reads these.
void forward_kinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// World pose of a link frame. Precondition: forward_kinematics at the q of interest.
Eigen::Isometry3d link_pose(const Model& model, const Data& data, int link);

/// The 6×n geometric Jacobian of a link frame: rows 0–2 map q̇ to the linear velocity of the
/// frame's origin, rows 3–5 to its angular velocity, both in the world frame.
/// Precondition: forward_kinematics; `jacobian` is 6×n. Columns of joints that do not move
/// the link are zero.
void link_jacobian(const Model& model, const Data& data, int link,
                   Eigen::Ref<Eigen::MatrixXd> jacobian);

/// The 3×n translational Jacobian of a point fixed to a link, given in the link's frame (m).
void point_jacobian(const Model& model, const Data& data, int link,
                    const Eigen::Vector3d& point_in_link, Eigen::Ref<Eigen::MatrixXd> jacobian);

/// Same for a point given in world coordinates (m), e.g. a witness point, moving with the
/// body of `link`.
void world_point_jacobian(const Model& model, const Data& data, int link,
                          const Eigen::Vector3d& point_in_world,
                          Eigen::Ref<Eigen::MatrixXd> jacobian);

/// J̇ q̇ of link_jacobian: the link origin's classical acceleration and the link's angular
/// acceleration [a_p; α] (world frame) at (q, q̇) when q̈ = 0, so that the frame's acceleration
/// is J q̈ + J̇ q̇. Fills data.velocity and data.acceleration (RNEA's forward pass without
/// gravity). Requires forward_kinematics at q.
Vector6d link_bias_acceleration(const Model& model, Data& data, int link,
                                const Eigen::Ref<const Eigen::VectorXd>& v);

/// Every body's spatial velocity and q̈ = 0 acceleration at (q, q̇) into data.velocity and
/// data.acceleration (RNEA's forward pass without gravity), for world_point_bias_acceleration.
/// Requires forward_kinematics at q.
void bias_accelerations(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v);

/// J̇ q̇ of world_point_jacobian: the classical acceleration (world frame) at q̈ = 0 of the point
/// `point_in_world` moving with the body of `link`, so that its acceleration is J q̈ + J̇ q̇.
/// Requires bias_accelerations at (q, q̇), which serves any number of points.
Eigen::Vector3d world_point_bias_acceleration(const Model& model, const Data& data, int link,
                                              const Eigen::Vector3d& point_in_world);

}  // namespace nsq::core
