#pragma once
// The MuJoCo peer of app::ClosedLoop (issue 18): the closed loop a user would write with MuJoCo
// 2.2.2 (Debian's libmujoco-dev) in place of Bullet and FCL, doing the work one of our ticks
// does, so that `make bench` compares the two in the same run (BM_MuJoCoPeerTick against
// BM_ClosedLoopTick). Benchmark code only: the project builds and tests without MuJoCo.
//
// The model is an MJCF written from the scenario's own numbers (panda_mjcf): the same joints,
// inertials, limits and damping as core::Model, the links' capsules recognised in their capsule
// meshes (collision::fit_capsule), the obstacles as mocap bodies with their (hull) meshes. Arm
// geoms carry margin = gap = ρ_0: MuJoCo reports every link–obstacle pair within ρ_0 as a
// contact with its distance, and only a penetrating one pushes (includemargin = 0), as Bullet's
// contacts do.
//
// One tick: the obstacles' poses at t (mocap), mj_step1 (kinematics, inertia, collision, bias
// forces), the contacts within ρ_0 reduced to one per link and obstacle (the smallest
// distance, as the scene query reports), the flange Jacobian (mj_jacSite), the inertia
// (mj_fullM), each pair's Jacobian at its link witness point (mj_jac), the controller's maths
// from core on them, and mj_step2 with the torques.

#include <mujoco/mujoco.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"
#include "core/avoidance_controller.hpp"
#include "core/nullspace_projector.hpp"

namespace nsq::bench {

/// The MJCF text of the scenario's robot and obstacles (see the header comment). Throws
/// std::runtime_error naming the link when a link's collision mesh is not a capsule.
std::string panda_mjcf(const app::Scenario& scenario);

class MuJoCoPeer {
 public:
  /// Compiles panda_mjcf(scenario) and starts at the scenario's initial state. Throws
  /// std::runtime_error with MuJoCo's message when the model does not compile.
  explicit MuJoCoPeer(const app::Scenario& scenario);
  ~MuJoCoPeer();
  MuJoCoPeer(const MuJoCoPeer&) = delete;
  MuJoCoPeer& operator=(const MuJoCoPeer&) = delete;

  /// One tick (see the header comment), projected mode.
  void tick();
  /// Back to the initial state at t = 0, the flange target re-taken there.
  void restart();
  long step() const { return step_; }

  const mjModel& model() const { return *m_; }
  mjData& data() { return *d_; }
  /// The last tick's link–obstacle pairs within ρ_0, as given to the controller's maths.
  const std::vector<core::LinkProximity>& proximities() const { return proximities_; }
  /// The last tick's torques, N·m.
  const Eigen::VectorXd& tau() const { return tau_; }
  /// MuJoCo body id of model link `link`'s body.
  int body_of_link(int link) const;
  /// Contacts within ρ_0 reduced to one per link and obstacle, from the current mjData (after
  /// mj_step1 or mj_forward), into proximities().
  void collect_proximities();

 private:
  void control();
  void primary_task(const Eigen::Vector3d& position_error, double angle,
                    const Eigen::Vector3d& axis);

  const app::Scenario& scenario_;
  core::ControllerOptions options_;
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int n_ = 0, site_ = -1;
  std::vector<int> link_body_;      // per model link: MuJoCo body id
  std::vector<int> geom_link_;      // per geom: model link (−1: none)
  std::vector<int> geom_obstacle_;  // per geom: obstacle (−1: none)
  std::vector<int> obstacle_mocap_;
  std::vector<core::LinkProximity> proximities_;
  std::vector<int> pair_slot_;  // per link × obstacle: index in proximities_ (−1: none)
  Eigen::Isometry3d target_ = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_, v_, tau_, h_plus_g_, tau_secondary_, scratch_;
  Eigen::MatrixXd mass_, j_p_, j_p_previous_, j_s_, weighted_jt_;
  Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor> jac_site_;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac_point_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full_m_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  core::NullSpaceProjector projector_;
  long step_ = 0;
};

}  // namespace nsq::bench
