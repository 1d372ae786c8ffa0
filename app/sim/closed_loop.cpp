#include "app/sim/closed_loop.hpp"

#include <algorithm>
#include <future>
#include <limits>

#include "collision/convex_hull.hpp"
#include "collision/mesh_preparation.hpp"
#include "core/dynamics.hpp"
#include "core/kinematics.hpp"

namespace nsq::app {
namespace {

// The obstacle's mesh as both engines should see it: its hull when the scenario says it is
// convex, else as loaded (FCL then classifies and, if need be, decomposes it).
collision::TriangleMesh effective_mesh(const ObstacleSpec& obstacle) {
  if (!obstacle.convex.value_or(false) || collision::is_convex(obstacle.mesh)) {
    return obstacle.mesh;
  }
  return collision::convex_hull_mesh(obstacle.mesh);
}

WorldOptions world_options(const Scenario& scenario) {
  WorldOptions options;
  options.time_step = scenario.simulation.dt;
  options.gravity = scenario.simulation.gravity;
  options.joint_limits = scenario.simulation.joint_limits;
  options.contact_stiffness = scenario.simulation.contact_stiffness;
  options.contact_damping = scenario.simulation.contact_damping;
  return options;
}

// The world with the scenario's obstacles (their effective meshes, in order).
std::unique_ptr<World> make_world(const Scenario& scenario,
                                  const std::vector<collision::TriangleMesh>& meshes) {
  auto world = std::make_unique<World>(scenario.model, world_options(scenario));
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    const ObstacleSpec& obstacle = scenario.obstacles[o];
    // Bullet gets the mesh the FCL parts were made from (simplified when it is large); the
    // preparation is made once per process and reused by the Scene.
    const auto prepared = collision::prepare_mesh(meshes[o]);
    world->add_obstacle(prepared->mesh, obstacle_pose(obstacle, 0.0),
                        prepared->kind == collision::PreparedMesh::Kind::kConvex,
                        obstacle.motion.kind != MotionKind::kStatic);
  }
  return world;
}

// Bullet's world and FCL's scene of the same meshes. The two are independent (they share only
// the process-wide mesh caches, which are thread-safe), so the world is built on a second thread
// while the scene is built here: each is about half of a run's set-up.
std::unique_ptr<collision::Scene> make_scene(const Scenario& scenario,
                                             std::unique_ptr<World>& world) {
  std::vector<collision::TriangleMesh> meshes;
  for (const ObstacleSpec& obstacle : scenario.obstacles)
    meshes.push_back(effective_mesh(obstacle));
  std::future<std::unique_ptr<World>> plant =
      std::async(std::launch::async, [&] { return make_world(scenario, meshes); });
  std::vector<collision::Shape> shapes;
  for (const collision::TriangleMesh& mesh : meshes)
    shapes.push_back(collision::Shape::from_mesh(mesh));
  auto scene = std::make_unique<collision::Scene>(scenario.model, shapes);
  world = plant.get();
  return scene;
}

// What the controller is given of a computed link–obstacle distance.
core::LinkProximity proximity(const collision::LinkObstacleDistance& pair, bool yield_only) {
  core::LinkProximity p{pair.link,     pair.obstacle,     pair.distance,
                        pair.p_link_W, pair.p_obstacle_W, pair.normal_W};
  p.element = pair.element;
  p.yield_only = yield_only;
  return p;
}

}  // namespace

void place_links(const Scenario& scenario, const Eigen::VectorXd& q, core::Data& kinematics,
                 core::Data& plant_kinematics, std::vector<Eigen::Isometry3d>& link_poses) {
  const core::Model& controller = scenario.controller_model;
  const core::Model& plant = scenario.model;
  core::forward_kinematics(controller, kinematics, q);
  if (scenario.controller_kinematics_differ) {
    core::forward_kinematics(plant, plant_kinematics, q);
    for (size_t l = 0; l < plant.links.size(); ++l)
      link_poses[l] = core::link_pose(plant, plant_kinematics, static_cast<int>(l));
  } else {
    for (size_t l = 0; l < plant.links.size(); ++l)
      link_poses[l] = core::link_pose(controller, kinematics, static_cast<int>(l));
  }
}

double collect_proximities(const collision::SceneData& data, const std::vector<bool>& field_acts_on,
                           double rho0, std::vector<core::LinkProximity>& out) {
  out.clear();
  double least = std::numeric_limits<double>::infinity();
  for (int index : data.evaluated) {
    const collision::LinkObstacleDistance& pair = data.pairs[index];
    if (!pair.computed) continue;
    least = std::min(least, pair.distance);
    if (!field_acts_on[pair.link] || !(pair.distance < rho0)) continue;
    out.push_back(proximity(pair, false));
  }
  for (const collision::LinkObstacleDistance& other : data.elements) {
    if (!other.computed || !field_acts_on[other.link] || !(other.distance < rho0)) continue;
    out.push_back(proximity(other, true));
  }
  return least;
}

Eigen::Isometry3d obstacle_pose(const ObstacleSpec& obstacle, double t) {
  Eigen::Isometry3d pose = obstacle.pose;
  pose.translation() = obstacle.motion.position(t, obstacle.pose.translation());
  return pose;
}

std::unique_ptr<collision::Scene> make_distance_scene(const Scenario& scenario) {
  std::vector<collision::Shape> shapes;
  for (const ObstacleSpec& obstacle : scenario.obstacles)
    shapes.push_back(collision::Shape::from_mesh(effective_mesh(obstacle)));
  return std::make_unique<collision::Scene>(scenario.model, shapes);
}

ClosedLoop::ClosedLoop(const Scenario& scenario, AvoidanceMode mode)
    : scenario_(scenario),
      model_(scenario.model),
      controller_model_(scenario.controller_model),
      ee_(scenario.controller_model.link_index(scenario.robot.ee)),
      options_(scenario.controller),
      scene_(make_scene(scenario, world_)),
      scene_data_(*scene_),
      link_poses_(scenario.model.links.size()),
      obstacle_poses_(scenario.obstacles.size()),
      field_acts_on_(scenario.model.links.size(), false),
      control_(scenario.controller_model),
      plant_kinematics_(scenario.model),
      q_(scenario.model.nq()),
      v_(scenario.model.nq()) {
  options_.mode = mode;
  query_.cutoff = scenario.controller.field.rho0;
  sample_query_.cutoff = scenario.controller.field.rho0;
  sample_query_.nearest_per_link = true;
  // avoidance.yield_per_element under safety priority: the yield keeps a constraint per
  // collision element of a link (the field, one per link and obstacle, is as it was).
  const bool per_element = scenario.controller.priority.priority == core::Priority::kSafety &&
                           scenario.controller.priority.per_element;
  query_.per_element = per_element;
  sample_query_.per_element = per_element;
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    if (scenario.obstacles[o].motion.kind != MotionKind::kStatic)
      moving_obstacles_.push_back(static_cast<int>(o));
  }
  size_t elements = 0;  // every link's collision elements, for a proximity per element
  for (int slot = 0; slot < scene_->link_count(); ++slot)
    elements += static_cast<size_t>(scene_->element_count(slot));
  const size_t pairs = elements * std::max<size_t>(1, scenario.obstacles.size());
  proximities_.reserve(pairs);
  control_.active.reserve(std::max(control_.active.capacity(), pairs));
  control_.active_previous.reserve(control_.active.capacity());
  for (int link : scenario.avoidance.links)
    field_acts_on_[link] = true;
  tau_before_.resize(scenario.controller_model.nq());
  return_options_ = options_;
  if (return_options_.limits.recovery_share < 1.0) return_options_.limits.recovery_share = 0.0;
  if (scenario.controller.priority.priority == core::Priority::kSafety &&
      scenario.avoidance.escape.enabled) {
    escape_ =
        std::make_unique<EscapeSupervisor>(scenario, options_, *scene_, query_, field_acts_on_);
  }
  restart();
}

ClosedLoop::~ClosedLoop() = default;

void ClosedLoop::restart() {
  world_->set_state(scenario_.robot.q0, scenario_.robot.v0);
  for (size_t o = 0; o < scenario_.obstacles.size(); ++o) {
    obstacle_poses_[o] = obstacle_pose(scenario_.obstacles[o], 0.0);
    world_->set_obstacle_pose(static_cast<int>(o), obstacle_poses_[o]);
  }
  core::hold_current_pose(controller_model_, ee_, control_, scenario_.robot.q0);
  core::hold_tracking_origin(controller_model_, options_.tracking, control_, scenario_.robot.q0);
  core::reset_torque_history(controller_model_, options_, control_);
  if (escape_) escape_->restart();
  escaping_ = returning_ = false;
  step_ = 0;
}

void ClosedLoop::follow_escape(double t) {
  core::Data& d = control_.dynamics;  // A of this tick's q (the tick computed it), h + g
  const Eigen::VectorXd& h_plus_g =
      core::compute_nonlinear_effects(controller_model_, d, v_, options_.gravity);
  escape_->command(t, q_, v_, d.mass_matrix, h_plus_g, control_.tau);
  control_.tau_previous = tau_before_;  // the rate from the last tick's command, not the tick's
  core::clamp_torque(controller_model_, options_, control_, scenario_.simulation.dt);
  control_.activation = 1.0;  // the task let go
  control_.tau_override.setZero();
  // The reactive law takes over from the motion's torque, as its own yield's (not re-projected).
  control_.tau_avoidance = control_.tau - control_.tau_task - control_.tau_damping;
  control_.tau_avoidance_previous = control_.tau_avoidance;
  control_.tau_direct_previous = control_.tau_avoidance;
}

double ClosedLoop::dt() const {
  return scenario_.simulation.dt;
}

double ClosedLoop::time() const {
  return static_cast<double>(step_) * scenario_.simulation.dt;
}

const std::vector<Contact>& ClosedLoop::contacts() const {
  return world_->contacts();
}

void ClosedLoop::tick(bool sample) {
  const double t = time();
  // 1. State and obstacle poses (a static obstacle stays where restart() put it).
  world_->read_state(q_, v_);
  for (int o : moving_obstacles_) {
    obstacle_poses_[o] = obstacle_pose(scenario_.obstacles[o], t);
    world_->set_obstacle_pose(o, obstacle_poses_[o]);
  }
  // 2–3. Kinematics of the controller's model at the measured q (computed once: the sensor
  // places the links with it and the controller goes on from it), and the scene query.
  place_links(scenario_, q_, control_.dynamics, plant_kinematics_, link_poses_);
  collision::compute_distances(*scene_, scene_data_, link_poses_, obstacle_poses_,
                               sample ? sample_query_ : query_);
  clearance_ = collect_proximities(scene_data_, field_acts_on_, options_.field.rho0, proximities_);
  // 4–5. Control (the tracking task's target moves with t), or under safety priority a planned
  // escape where the reactive law is predicted to touch: the reactive tick runs under it (its
  // state goes on), the escape's computed torque is commanded.
  if (escape_) escape_->update(t, q_, v_, control_, proximities_, obstacle_poses_);
  const bool escaped = escaping_;
  escaping_ = escape_ && escape_->following(t);
  if (escaping_) tau_before_ = control_.tau_previous;
  // After an escape, until the task is back within its error clamp, its return is scaled as far
  // as the joint acceleration bounds need (a recovery share of 0): the arm is handed back at rest
  // up to a metre from its target, and half the task's pull there whips a joint (variant 53 of
  // approach_directions_safety: 11x joint 3's acceleration limit).
  if (escaped && !escaping_) returning_ = true;
  if (returning_ && control_.position_error.norm() <= options_.max_position_error &&
      control_.rotation_error <= options_.max_orientation_error)
    returning_ = false;
  control_.tracking.target_offset = options_.tracking.target_offset(t);
  core::compute_control_at_kinematics(controller_model_, ee_,
                                      returning_ ? return_options_ : options_, control_, v_,
                                      proximities_, scenario_.simulation.dt);
  if (escaping_) follow_escape(t);
  // 6. Step.
  world_->step(control_.tau);
  ++step_;
}

}  // namespace nsq::app
