#pragma once
// Spatial-vector helpers for the world-frame algorithms (linear part first).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/data.hpp"

namespace nsq::core {

/// The rotation of roll, pitch, yaw about the fixed x, y, z axes (URDF's rpy):
/// R = R_z(yaw) R_y(pitch) R_x(roll).
inline Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// [v]× such that skew(v) * w = v × w.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// Motion cross product m ×ₘ n for motions [v; ω].
inline Vector6d cross_motion(const Vector6d& m, const Vector6d& n) {
  Vector6d out;
  out.head<3>() = m.tail<3>().cross(n.head<3>()) + m.head<3>().cross(n.tail<3>());
  out.tail<3>() = m.tail<3>().cross(n.tail<3>());
  return out;
}

/// Force cross product m ×* f for a motion [v; ω] and a force [f; n].
inline Vector6d cross_force(const Vector6d& m, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = m.tail<3>().cross(f.head<3>());
  out.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return out;
}

/// Spatial inertia at the world origin of a body of mass m, world COM c and rotational
/// inertia I_c about the COM (world axes).
inline Matrix6d spatial_inertia(double mass, const Eigen::Vector3d& com,
                                const Eigen::Matrix3d& inertia_com) {
  const Eigen::Matrix3d c = skew(com);
  Matrix6d out;
  out.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
  out.topRightCorner<3, 3>() = -mass * c;
  out.bottomLeftCorner<3, 3>() = mass * c;
  out.bottomRightCorner<3, 3>() = inertia_com - mass * c * c;
  return out;
}

}  // namespace nsq::core
