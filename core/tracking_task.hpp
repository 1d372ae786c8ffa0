#pragma once
// The secondary tracking task of the paper's Fig. 3 and Fig. 4: a point fixed to a link follows
// a target that moves along one axis (a step or a sine), driven through the primary task's null
// space by the force of eq. 14,
//     F = K_p (x_d − x) − K_v ẋ                          (mode unprojected)
//     F = K_p V sgn(V·(x_d − x)) ‖x_d − x‖ − K_v ẋ       (mode projected, eq. 14)
// acting as τ = N_Pᵀ J_Sᵀ F. The target constrains the point along the axis only:
// x_d − x = ((x_0 + s(t) a − x)·a) a, with x_0 the point's position at the start of the run,
// a the unit axis and s(t) the target's offset. The other two directions are left free because
// with one redundant degree of freedom (the Panda under a 6-D primary task) the point moves on
// a curve and cannot reach an arbitrary 3-D point; along the axis it can.

#include <Eigen/Core>

namespace nsq::core {

enum class TargetProfile {
  kStep,  ///< s(t) = amplitude for t ≥ start_time, else 0
  kSine,  ///< s(t) = amplitude · sin(2π (t − start_time) / period) for t ≥ start_time, else 0
};

/// "step" or "sine".
const char* profile_name(TargetProfile profile);

struct TrackingTaskOptions {
  int link = -1;  ///< model link index carrying the point; < 0: no tracking task
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< the point in the link's frame, m
  Eigen::Vector3d axis =
      Eigen::Vector3d::UnitZ();  ///< unit, world frame: the target moves along it
  TargetProfile profile = TargetProfile::kStep;
  double amplitude = 0.05;  ///< m (signed)
  double period = 2.0;      ///< s, sine only
  double start_time = 0.5;  ///< s
  double kp = 100.0;        ///< K_p, N/m
  double kv = 10.0;         ///< K_v, N·s/m

  bool enabled() const { return link >= 0; }
  /// s(t), the target's offset along the axis from the point's initial position, m.
  double target_offset(double t) const;
};

/// What the tracking task did in the last tick.
struct TrackingState {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();    ///< x_0, the point at t = 0, m (world)
  double target_offset = 0.0;                          ///< s(t), m; set by the caller each tick
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< x, m (world)
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< ẋ, m/s
  double offset = 0.0;  ///< (x − x_0)·a, the point's progress along the axis, m
  double error = 0.0;   ///< s(t) − (x − x_0)·a, m
  Eigen::Vector3d raw_force = Eigen::Vector3d::Zero();      ///< K_p (x_d − x) − K_v ẋ, N
  Eigen::Vector3d applied_force = Eigen::Vector3d::Zero();  ///< F for the mode, N
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();      ///< V_1X
  double quality = 0.0;                                     ///< Q at the point (eq. 12)
  double manipulability = 0.0;                              ///< w of the point's J_S
  /// rad, between the axis (the direction of K_p (x_d − x)) and the controllable span
  double angle = 0.0;
  /// |z_1ᵀ v_j|, j = 1…3: the first projector basis vector against J_S's right singular
  /// vectors (Fig. 3b, 3d); NaN where J_S has fewer than j of them.
  Eigen::Vector3d basis_dots = Eigen::Vector3d::Constant(NAN);
  double principal_cosine = 0.0;  ///< largest cosine of the principal angles between the bases
};

}  // namespace nsq::core
