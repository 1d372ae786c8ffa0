#pragma once
// Safety priority's last resort (avoidance.escape, README "The planned escape"): where the
// reactive yield is predicted to let an obstacle touch the arm, a short planned motion of the
// whole arm out of its way, the end-effector task let go.
//
// While a link is within the critical distance (or the yield is active), every `check`
// seconds the supervisor predicts the next `horizon` seconds of the reactive controller itself:
// a copy of the controller's state, closed on the controller's own model (q̈ = A⁻¹(τ − h − g),
// no contact), against the obstacles moved on at the velocity their last two poses show, with
// the run's own scene query and proximities. Where the least clearance of that prediction falls
// below `margin`, it searches a motion from the arm's measured state over the same horizon and
// the same extrapolated obstacles (plan_escape, the cross-entropy search of `nsq escape`, within
// the controller's share of the velocity and acceleration limits, its torque limits and rate,
// first tried at the reactive law's own predicted accelerations, braking to rest after the
// horizon), and follows it only if it keeps every limit and more clearance than the reactive
// law over the same window.
// Following, the command is computed torque on the controller's model, τ = A (q̈_r + K_d (q̇_r −
// q̇) + K_p (q_r − q)) + h + g, through the torque limits and rate; the reactive tick still runs
// under it, so that its state (distance rates, τ̂_ext, the last torque) goes on, and takes over
// from the motion's last torque once it has come to rest (ClosedLoop then lets the task return
// scaled to the joint acceleration bounds, without a floor).
// This is model-predictive safety in its plainest form (a prediction of the nominal law and a
// fallback plan, as in Wabersich & Zeilinger's predictive safety filters, "A predictive safety
// filter for learning-based control of constrained nonlinear dynamical systems", Automatica
// 129, 2021), with the fallback found by sampling rather than by an optimiser.
//
// What it assumes: the obstacles keep the velocity they show (a constant-velocity prediction;
// an obstacle that turns within the horizon is seen at the next check, but a motion being
// followed is not revised); the controller's model (its errors make the prediction and the plan
// inexact, the tracking's feedback makes up for some of it).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/sim/escape_search.hpp"
#include "collision/scene.hpp"
#include "core/avoidance_controller.hpp"

namespace nsq::app {

class EscapeSupervisor {
 public:
  /// For a run of `scenario` with the controller's `options` (its mode set), the loop's scene
  /// and query and the links the field acts on; all kept by reference.
  EscapeSupervisor(const Scenario& scenario, const core::ControllerOptions& options,
                   const collision::Scene& scene, const collision::QueryOptions& query,
                   const std::vector<bool>& field_acts_on);

  /// Back to the start of a run (no motion followed, no obstacle velocity seen).
  void restart();

  /// Before the control tick at time t: the measured state, the last tick's controller data,
  /// this tick's proximities and obstacle poses. Predicts and plans when a check is due.
  void update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
              const core::ControllerData& control,
              const std::vector<core::LinkProximity>& proximities,
              const std::vector<Eigen::Isometry3d>& obstacle_poses);

  /// A planned motion is being followed at t.
  bool following(double t) const;

  /// The motion's computed torque at t (following(t)): into `tau`, before the torque limits
  /// and rate. `a` and `h_plus_g` are the controller model's A and h + g at (q, q̇).
  void command(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
               const Eigen::MatrixXd& a, const Eigen::VectorXd& h_plus_g,
               Eigen::VectorXd& tau) const;

  int predictions() const { return predictions_; }  ///< predictions of the reactive law made
  int plans() const { return plans_; }              ///< motions searched
  int escapes() const { return escapes_; }          ///< motions followed

  /// m: the least clearance the last prediction of the reactive law showed (+inf: none made).
  double last_prediction() const { return last_prediction_; }

 private:
  // A prediction step by step: its period (s), and per step the clearance and q̈ (rad/s²).
  struct Prediction {
    double step = 0.0;
    std::vector<double> clearance;
    std::vector<Eigen::VectorXd> acceleration;
  };
  // The reactive law's least clearance from t to `end` (stopping where it falls below the
  // margin, if asked; with `record`, every step of it).
  double predict(double t, double end, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                 const core::ControllerData& control, bool stop_below_margin,
                 Prediction* record = nullptr);
  void obstacles_at(double t, std::vector<Eigen::Isometry3d>& poses) const;

  const Scenario& scenario_;
  const core::ControllerOptions& options_;
  const collision::Scene& scene_;
  const collision::QueryOptions& query_;
  const std::vector<bool>& field_acts_on_;
  const core::Model& model_;  // the controller's
  int ee_ = -1;
  collision::SceneData scene_data_;
  core::Data dynamics_;
  core::Data plant_kinematics_;  // places the links where controller.urdf's kinematics differ
  std::vector<Eigen::Isometry3d> link_poses_, poses_;
  std::vector<core::LinkProximity> proximities_;
  // The obstacles as last seen: their poses at seen_time_ and their velocities.
  std::vector<Eigen::Isometry3d> seen_;
  std::vector<Eigen::Vector3d> velocity_;
  double seen_time_ = 0.0;
  bool seen_once_ = false;
  double next_check_ = 0.0;  // s: the next prediction
  double next_plan_ = 0.0;   // s: the next search allowed
  EscapeResult motion_;      // the motion followed (its reference), if any
  bool has_motion_ = false;
  int predictions_ = 0, plans_ = 0, escapes_ = 0;
  double last_prediction_ = INFINITY;
};

}  // namespace nsq::app
