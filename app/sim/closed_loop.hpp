#pragma once
// The closed loop of one run (DESIGN.md §7): the Bullet plant with its scripted obstacles, the
// FCL distance sensor and the avoidance controller, advanced one tick at a time. run_scenario
// drives it and records what it did; the benchmarks and the allocation test drive it alone, so
// they measure exactly the tick a run executes.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "app/files/scenario.hpp"
#include "app/sim/escape_supervisor.hpp"
#include "app/sim/world.hpp"
#include "collision/scene.hpp"
#include "core/avoidance_controller.hpp"

namespace nsq::app {

/// Obstacle `obstacle`'s pose at time t (s): its initial pose moved by its motion.
Eigen::Isometry3d obstacle_pose(const ObstacleSpec& obstacle, double t);

/// The distance sensor's placement of the links at q: the controller model's forward kinematics
/// at q into `kinematics` (the controller goes on from it), and every plant link's world pose
/// into `link_poses`, placed with the controller's kinematics, or with the plant's (into
/// `plant_kinematics`) where controller.urdf makes them differ.
void place_links(const Scenario& scenario, const Eigen::VectorXd& q, core::Data& kinematics,
                 core::Data& plant_kinematics, std::vector<Eigen::Isometry3d>& link_poses);

/// The controller's proximities from a scene query (`data`): every computed pair, in pair order
/// (link by link, obstacles in order), then every other element's (yield_only), on links the
/// field acts on and within ρ_0, into `out`. Returns the least distance the query computed
/// (+inf when none was within its cutoff).
double collect_proximities(const collision::SceneData& data, const std::vector<bool>& field_acts_on,
                           double rho0, std::vector<core::LinkProximity>& out);

/// The distance sensor's scene of `scenario` alone (the obstacles' effective meshes, as a run's
/// scene has them), without a Bullet world. Throws collision::MeshError for unusable meshes.
std::unique_ptr<collision::Scene> make_distance_scene(const Scenario& scenario);

class ClosedLoop {
 public:
  /// Builds the world, the scene and the controller for `scenario` in `mode`, at the
  /// scenario's initial state (t = 0). The scenario is kept by reference: it must outlive the
  /// loop. Throws collision::MeshError for unusable meshes.
  ClosedLoop(const Scenario& scenario, AvoidanceMode mode);
  ~ClosedLoop();
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// One tick at t = step() · dt: read (q, q̇) from Bullet and move the obstacles to their
  /// poses at t; forward kinematics; the scene query (cut off at ρ_0; when `sample` is set,
  /// a logged sample, it also finds every link's nearest obstacle at any distance, the time
  /// series' clearance columns); the control law (or, under safety priority, a planned escape:
  /// escape_supervisor.hpp); one Bullet step. No allocation in steady state
  /// (tests/app/tick_allocation_test.cpp), but in the ticks in which the planned escape predicts
  /// the reactive law or searches a motion.
  void tick(bool sample = false);

  /// Back to the scenario's initial state at t = 0 (same world, scene and controller), with
  /// the primary-task target re-taken at q0.
  void restart();

  /// Destroys the plant (the Bullet world) once the run is over, keeping the scene, the
  /// controller and the last tick's results: after it, only the accessors other than world()
  /// and contacts() may be called. Lets a run tear Bullet down while its files are written.
  void release_world() { world_.reset(); }

  long step() const { return step_; }  ///< ticks done since construction or restart()
  double time() const;                 ///< s, time of the next tick
  double dt() const;                   ///< s
  /// The state the last tick read (before its Bullet step), rad and rad/s.
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& v() const { return v_; }
  /// The controller's own model (the plant's unless controller.urdf or model_error say not).
  const core::Model& controller_model() const { return controller_model_; }
  /// The last tick's controller results (torques, errors, active pairs).
  const core::ControllerData& control() const { return control_; }
  /// The last tick's scene query.
  const collision::Scene& scene() const { return *scene_; }
  const collision::SceneData& scene_data() const { return scene_data_; }
  /// The last tick's link–obstacle pairs within ρ_0 on links the field acts on, as given to
  /// the controller.
  const std::vector<core::LinkProximity>& proximities() const { return proximities_; }
  /// m: the smallest link–obstacle distance the last query computed (+inf when none was
  /// within its cutoff).
  double clearance() const { return clearance_; }
  /// Bullet's arm–obstacle contacts after the last tick's step.
  const std::vector<Contact>& contacts() const;
  /// The plant.
  const World& world() const { return *world_; }
  /// Safety priority's planned escape (avoidance.escape); nullptr where it is off.
  const EscapeSupervisor* escape() const { return escape_.get(); }
  /// The last tick followed a planned escape (its torque is the motion's).
  bool escaping() const { return escaping_; }
  /// World poses at which the last tick placed every model link and every obstacle.
  const std::vector<Eigen::Isometry3d>& link_poses() const { return link_poses_; }
  const std::vector<Eigen::Isometry3d>& obstacle_poses() const { return obstacle_poses_; }

 private:
  void follow_escape(double t);  // the escape's torque in place of the reactive tick's

  const Scenario& scenario_;
  const core::Model& model_;             // the plant's (geometry, limits)
  const core::Model& controller_model_;  // the controller's own
  int ee_ = -1;
  core::ControllerOptions options_;
  std::unique_ptr<World> world_;  // built together with scene_ (same meshes)
  std::unique_ptr<collision::Scene> scene_;
  collision::SceneData scene_data_;
  collision::QueryOptions query_, sample_query_;
  std::vector<int> moving_obstacles_;  // obstacles whose motion is not static
  std::vector<Eigen::Isometry3d> link_poses_, obstacle_poses_;
  std::vector<core::LinkProximity> proximities_;
  std::vector<bool> field_acts_on_;
  core::ControllerData control_;
  core::Data plant_kinematics_;  // the plant's link poses, when the controller's model differs
  Eigen::VectorXd q_, v_;
  double clearance_ = 0.0;
  long step_ = 0;
  std::unique_ptr<EscapeSupervisor> escape_;
  bool escaping_ = false;
  bool returning_ = false;                  // the task returning after an escape
  core::ControllerOptions return_options_;  // options_ with no recovery floor, for that return
  Eigen::VectorXd tau_before_;  // the torque before this tick (the escape's rate reference)
};

}  // namespace nsq::app
