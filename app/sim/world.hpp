#pragma once
// The plant: a torque-controlled Panda (any fixed-base core::Model) simulated by Bullet's
// btMultiBody in double precision, and kinematic obstacles moved along scripted poses.
// Bullet types stay inside world.cpp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "collision/mesh.hpp"
#include "core/dynamics.hpp"
#include "core/model.hpp"

namespace nsq::app {

struct WorldOptions {
  double time_step = 1e-3;                           ///< s, one Bullet step per call to step()
  Eigen::Vector3d gravity = core::kStandardGravity;  ///< m/s², base frame
  bool joint_limits = true;   ///< enforce the model's position limits with Bullet constraints
  bool joint_damping = true;  ///< apply the model's viscous joint damping (URDF <dynamics>)
  /// Arm–obstacle contacts as a spring and damper (Bullet's contact stiffness and damping)
  /// instead of a rigid impulse, N/m and N·s/m: an obstacle that meets the arm pushes it rather
  /// than throwing it (a rigid contact resolves 1 cm of penetration at metres per second).
  /// 0: rigid.
  double contact_stiffness = 5e3;
  double contact_damping = 500.0;
};

/// One arm–obstacle contact point after a step.
struct Contact {
  int link = -1;       ///< model link index whose collision geometry touches
  int obstacle = -1;   ///< obstacle index (order of add_obstacle)
  double depth = 0.0;  ///< penetration depth, m (> 0 when interpenetrating)
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero();      ///< contact point on the link, world
  Eigen::Vector3d p_obstacle = Eigen::Vector3d::Zero();  ///< contact point on the obstacle
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     ///< unit, from obstacle to link
};

class World {
 public:
  /// Builds the arm from `model` (kept by reference: it must outlive the world). Link collision
  /// geometry comes from the model's collision elements (meshes through collision::load_mesh,
  /// primitives as Bullet primitives). Throws collision::MeshError for unusable meshes.
  explicit World(const core::Model& model, const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Adds an obstacle and returns its index. A convex mesh becomes a convex hull, a non-convex
  /// one a triangle-mesh shape. A moving obstacle is a kinematic body (Bullet derives its
  /// velocity from its pose change every step); one that does not move (`moves` false) is a
  /// static body, which costs a step nothing until the arm's bounds reach it.
  int add_obstacle(const collision::TriangleMesh& mesh, const Eigen::Isometry3d& pose, bool convex,
                   bool moves = true);
  /// Places an obstacle for the next step (a static one too: its broadphase bounds follow).
  void set_obstacle_pose(int obstacle, const Eigen::Isometry3d& pose);
  int obstacle_count() const;

  /// Sets joint positions and velocities (size model.nq()).
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                 const Eigen::Ref<const Eigen::VectorXd>& v);
  /// Reads joint positions and velocities into preallocated vectors (no allocation).
  void read_state(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v) const;

  /// Applies joint torques `tau` (N·m) for one time step and advances the simulation.
  /// Contacts are those after the step.
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau);

  const std::vector<Contact>& contacts() const;
  /// Broadphase pairs Bullet has created since construction: a collider's and an obstacle's
  /// bounding boxes (with Bullet's margins) started to overlap. Bullet allocates each new
  /// pair's collision algorithm, the only allocations of a step after the first one
  /// (tests/app/tick_allocation_test.cpp).
  long pairs_created() const;
  double time() const;  ///< s since construction
  const WorldOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nsq::app
