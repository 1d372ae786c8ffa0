#include "mujoco_peer.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "collision/capsule_fit.hpp"
#include "collision/mesh.hpp"
#include "core/null_space_quality.hpp"
#include "core/projected_force.hpp"
#include "core/repulsive_field.hpp"

namespace nsq::bench {
namespace {

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(17);
  out << v.x() << ' ' << v.y() << ' ' << v.z();
  return out.str();
}

// pos="x y z" quat="w x y z" of a pose.
std::string frame(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  std::ostringstream out;
  out.precision(17);
  out << "pos=\"" << vec(pose.translation()) << "\" quat=\"" << q.w() << ' ' << q.x() << ' '
      << q.y() << ' ' << q.z() << '"';
  return out.str();
}

// Arm geoms: collide with obstacles only (contype 1 against their conaffinity 1), every pair
// within ρ_0 reported (margin) and none pushing until it penetrates (gap = margin).
std::string arm_contact(double rho0) {
  std::ostringstream out;
  out.precision(17);
  out << "contype=\"1\" conaffinity=\"0\" margin=\"" << rho0 << "\" gap=\"" << rho0 << '"';
  return out.str();
}

// One <geom> for a link's collision element, in its body's (joint) frame.
std::string link_geom(const core::Model& model, int link, int element, double rho0) {
  const core::Link& l = model.links[link];
  const core::CollisionGeometry& g = l.collisions[element];
  const Eigen::Isometry3d body_T_element = l.placement * g.origin;
  std::ostringstream out;
  out.precision(17);
  out << "<geom name=\"link" << link << '_' << element << "\" " << arm_contact(rho0) << ' ';
  using Kind = core::CollisionGeometry::Kind;
  switch (g.kind) {
    case Kind::kMesh: {
      collision::MeshLoadOptions load;
      load.scale = g.mesh_scale;
      const std::optional<collision::CapsuleFit> fit =
          collision::fit_capsule(collision::load_mesh(g.mesh_path, load));
      if (!fit) {
        throw std::runtime_error("MuJoCo peer: link '" + l.name + "' mesh '" + g.mesh_path +
                                 "' is not a capsule");
      }
      out << "type=\"capsule\" size=\"" << fit->radius << ' ' << 0.5 * fit->length << "\" "
          << frame(body_T_element * fit->pose);
      break;
    }
    case Kind::kBox:
      out << "type=\"box\" size=\"" << vec(0.5 * g.box_size) << "\" " << frame(body_T_element);
      break;
    case Kind::kCylinder:
      out << "type=\"cylinder\" size=\"" << g.radius << ' ' << 0.5 * g.length << "\" "
          << frame(body_T_element);
      break;
    case Kind::kSphere:
      out << "type=\"sphere\" size=\"" << g.radius << "\" " << frame(body_T_element);
      break;
  }
  out << "/>\n";
  return out.str();
}

// Every geom of the links carried by joint `joint` (−1: the base), and the flange site.
std::string body_contents(const app::Scenario& scenario, int joint) {
  const core::Model& model = scenario.model;
  std::string text;
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    if (model.links[l].joint != joint) continue;
    for (int e = 0; e < static_cast<int>(model.links[l].collisions.size()); ++e)
      text += link_geom(model, l, e, scenario.controller.field.rho0);
    if (model.links[l].name == scenario.robot.ee) {
      text += "<site name=\"ee\" " + frame(model.links[l].placement) + "/>\n";
    }
  }
  return text;
}

// Joint `joint`'s body with its inertial, joint and geoms, and its children's bodies inside.
std::string body(const app::Scenario& scenario, int joint) {
  const core::Joint& j = scenario.model.joints[joint];
  const Eigen::Matrix3d& i = j.body.inertia;
  std::ostringstream out;
  out.precision(17);
  out << "<body name=\"" << j.name << "\" " << frame(j.placement) << ">\n"
      << "<inertial pos=\"" << vec(j.body.com) << "\" mass=\"" << j.body.mass << "\" fullinertia=\""
      << i(0, 0) << ' ' << i(1, 1) << ' ' << i(2, 2) << ' ' << i(0, 1) << ' ' << i(0, 2) << ' '
      << i(1, 2) << "\"/>\n"
      << "<joint name=\"" << j.name << "\" type=\""
      << (j.type == core::JointType::kPrismatic ? "slide" : "hinge") << "\" axis=\"" << vec(j.axis)
      << "\" damping=\"" << j.damping << '"';
  if (j.type != core::JointType::kContinuous && std::isfinite(j.lower) && std::isfinite(j.upper))
    out << " limited=\"true\" range=\"" << j.lower << ' ' << j.upper << '"';
  out << "/>\n" << body_contents(scenario, joint);
  for (int c = joint + 1; c < scenario.model.nq(); ++c) {
    if (scenario.model.joints[c].parent == joint) out << body(scenario, c);
  }
  out << "</body>\n";
  return out.str();
}

std::string obstacle_assets(const app::Scenario& scenario) {
  std::ostringstream out;
  out.precision(17);
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    out << "<mesh name=\"obstacle" << o << "\" vertex=\"";
    for (const Eigen::Vector3d& v : scenario.obstacles[o].mesh.vertices)
      out << vec(v) << ' ';
    out << "\"/>\n";
  }
  return out.str();
}

std::string obstacle_bodies(const app::Scenario& scenario) {
  std::ostringstream out;
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    const app::ObstacleSpec& obstacle = scenario.obstacles[o];
    Eigen::Isometry3d pose = obstacle.pose;
    pose.translation() = obstacle.motion.position(0.0, obstacle.pose.translation());
    out << "<body name=\"obstacle" << o << "\" mocap=\"true\" " << frame(pose) << ">\n"
        << "<geom name=\"obstacle" << o << "\" type=\"mesh\" mesh=\"obstacle" << o
        << "\" contype=\"0\" conaffinity=\"1\"/>\n</body>\n";
  }
  return out.str();
}

}  // namespace

std::string panda_mjcf(const app::Scenario& scenario) {
  std::ostringstream out;
  out.precision(17);
  out << "<mujoco model=\"nsq_peer\">\n"
      << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "<option timestep=\"" << scenario.simulation.dt << "\" gravity=\""
      << vec(scenario.simulation.gravity) << "\" integrator=\"Euler\"/>\n"
      << "<size nconmax=\"200\" njmax=\"500\"/>\n"
      << "<asset>\n"
      << obstacle_assets(scenario) << "</asset>\n<worldbody>\n"
      << body_contents(scenario, -1);
  for (int j = 0; j < scenario.model.nq(); ++j) {
    if (scenario.model.joints[j].parent < 0) out << body(scenario, j);
  }
  out << obstacle_bodies(scenario) << "</worldbody>\n</mujoco>\n";
  return out.str();
}

MuJoCoPeer::MuJoCoPeer(const app::Scenario& scenario)
    : scenario_(scenario), options_(scenario.controller), n_(scenario.model.nq()) {
  options_.mode = core::AvoidanceMode::kProjected;
  // mj_loadXML reads a file: the MJCF goes to a temporary one, removed at once.
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("nsq_mujoco_peer_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(path) << panda_mjcf(scenario);
  char error[1000] = "";
  m_ = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  std::filesystem::remove(path);
  if (!m_) throw std::runtime_error(std::string("MuJoCo peer: MJCF does not compile: ") + error);
  d_ = mj_makeData(m_);
  site_ = mj_name2id(m_, mjOBJ_SITE, "ee");
  const core::Model& model = scenario.model;
  for (const core::Link& link : model.links) {
    link_body_.push_back(
        link.joint < 0 ? 0 : mj_name2id(m_, mjOBJ_BODY, model.joints[link.joint].name.c_str()));
  }
  geom_link_.assign(m_->ngeom, -1);
  geom_obstacle_.assign(m_->ngeom, -1);
  for (int g = 0; g < m_->ngeom; ++g) {
    const std::string name = mj_id2name(m_, mjOBJ_GEOM, g);
    int a = -1, b = -1;
    if (std::sscanf(name.c_str(), "link%d_%d", &a, &b) == 2) geom_link_[g] = a;
    if (std::sscanf(name.c_str(), "obstacle%d", &a) == 1) geom_obstacle_[g] = a;
  }
  for (size_t o = 0; o < scenario.obstacles.size(); ++o) {
    const int b = mj_name2id(m_, mjOBJ_BODY, ("obstacle" + std::to_string(o)).c_str());
    obstacle_mocap_.push_back(m_->body_mocapid[b]);
  }
  proximities_.reserve(model.links.size() * scenario.obstacles.size());
  pair_slot_.assign(model.links.size() * scenario.obstacles.size(), -1);
  q_.resize(n_), v_.resize(n_), tau_.resize(n_), h_plus_g_.resize(n_);
  tau_secondary_.resize(n_), scratch_.resize(n_);
  mass_.resize(n_, n_), full_m_.resize(n_, n_), j_p_.resize(6, n_), j_s_.resize(3, n_);
  jac_site_.resize(6, n_), jac_point_.resize(3, n_), weighted_jt_.resize(n_, 6);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n_);
  restart();
}

MuJoCoPeer::~MuJoCoPeer() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

int MuJoCoPeer::body_of_link(int link) const {
  return link_body_[link];
}

void MuJoCoPeer::restart() {
  mj_resetData(m_, d_);
  for (int i = 0; i < n_; ++i) {
    d_->qpos[i] = scenario_.robot.q0[i];
    d_->qvel[i] = scenario_.robot.v0[i];
  }
  mj_forward(m_, d_);
  target_.translation() = Eigen::Map<const Eigen::Vector3d>(d_->site_xpos + 3 * site_);
  target_.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->site_xmat + 9 * site_);
  mj_jacSite(m_, d_, jac_site_.data(), jac_site_.data() + 3 * n_, site_);
  j_p_previous_ = jac_site_;
  step_ = 0;
}

void MuJoCoPeer::collect_proximities() {
  const double rho0 = options_.field.rho0;
  const int obstacles = static_cast<int>(scenario_.obstacles.size());
  for (const core::LinkProximity& p : proximities_)
    pair_slot_[p.link * obstacles + p.obstacle] = -1;
  proximities_.clear();
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    if (!(con.dist < rho0)) continue;
    const bool link_first = geom_link_[con.geom1] >= 0;
    const int link = link_first ? geom_link_[con.geom1] : geom_link_[con.geom2];
    const int obstacle = link_first ? geom_obstacle_[con.geom2] : geom_obstacle_[con.geom1];
    if (link < 0 || obstacle < 0) continue;
    // frame[0..2] is the normal from geom1 to geom2; pos the midpoint of the witness points.
    const Eigen::Vector3d n = Eigen::Map<const Eigen::Vector3d>(con.frame);
    const Eigen::Vector3d mid = Eigen::Map<const Eigen::Vector3d>(con.pos);
    core::LinkProximity p;
    p.link = link;
    p.obstacle = obstacle;
    p.distance = con.dist;
    p.normal = link_first ? Eigen::Vector3d(-n) : n;
    p.p_link = mid + 0.5 * con.dist * p.normal;
    p.p_obstacle = mid - 0.5 * con.dist * p.normal;
    int& slot = pair_slot_[link * obstacles + obstacle];
    if (slot < 0) {
      slot = static_cast<int>(proximities_.size());
      proximities_.push_back(p);
    } else if (p.distance < proximities_[slot].distance) {
      proximities_[slot] = p;
    }
  }
}

void MuJoCoPeer::tick() {
  const double t = static_cast<double>(step_) * scenario_.simulation.dt;
  for (size_t o = 0; o < scenario_.obstacles.size(); ++o) {
    const app::ObstacleSpec& obstacle = scenario_.obstacles[o];
    if (obstacle.motion.kind == app::MotionKind::kStatic) continue;
    const Eigen::Vector3d p = obstacle.motion.position(t, obstacle.pose.translation());
    Eigen::Map<Eigen::Vector3d>(d_->mocap_pos + 3 * obstacle_mocap_[o]) = p;
  }
  mj_step1(m_, d_);
  collect_proximities();
  control();
  for (int i = 0; i < n_; ++i)
    d_->qfrc_applied[i] = tau_[i];
  mj_step2(m_, d_);
  ++step_;
}

// The primary task as core's controller computes it (operational-space PD, J̇_P q̇ cancelled,
// Λ_P from the Cholesky factor of A), plus h + g, into tau_.
void MuJoCoPeer::primary_task(const Eigen::Vector3d& position_error, double angle,
                              const Eigen::Vector3d& axis) {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const Vector6 v_task = j_p_ * v_;
  const double position_scale =
      std::min(1.0, options_.max_position_error / std::max(position_error.norm(), 1e-300));
  Vector6 command;
  command.head<3>() = options_.kp_position * position_scale * position_error -
                      options_.kd_position * v_task.head<3>();
  command.tail<3>() =
      options_.kp_orientation * std::min(angle, options_.max_orientation_error) * axis -
      options_.kd_orientation * v_task.tail<3>();
  // J̇_P q̇ from the last tick's Jacobian (MuJoCo 2.2.2 has no Jacobian derivative).
  command -= (j_p_ - j_p_previous_) * v_ / scenario_.simulation.dt;
  llt_.compute(mass_);
  weighted_jt_ = j_p_.transpose();
  for (int c = 0; c < 6; ++c)
    llt_.matrixL().solveInPlace(weighted_jt_.col(c));
  Matrix6 lambda_inverse;
  lambda_inverse.noalias() = weighted_jt_.transpose() * weighted_jt_;
  Matrix6 l_inverse = Matrix6::Identity();
  Eigen::LLT<Matrix6>(lambda_inverse).matrixL().solveInPlace(l_inverse);
  Matrix6 lambda;
  lambda.noalias() = l_inverse.transpose() * l_inverse;
  const Vector6 force = lambda * command;
  tau_.noalias() = j_p_.transpose() * force;
  tau_ += h_plus_g_;
}

void MuJoCoPeer::control() {
  for (int i = 0; i < n_; ++i) {
    q_[i] = d_->qpos[i];
    v_[i] = d_->qvel[i];
    h_plus_g_[i] = d_->qfrc_bias[i];
  }
  mj_fullM(m_, full_m_.data(), d_->qM);
  mass_ = full_m_;
  j_p_previous_ = j_p_;
  mj_jacSite(m_, d_, jac_site_.data(), jac_site_.data() + 3 * n_, site_);
  j_p_ = jac_site_;
  if (step_ == 0) j_p_previous_ = j_p_;
  const Eigen::Vector3d position = Eigen::Map<const Eigen::Vector3d>(d_->site_xpos + 3 * site_);
  const Eigen::Matrix3d rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d_->site_xmat + 9 * site_);
  const Eigen::AngleAxisd error(target_.linear() * rotation.transpose());
  primary_task(target_.translation() - position, error.angle(), error.axis());
  // The null space: the projector, each pair's field re-directed (eq. 14), damping.
  core::ProjectorOptions projector_options = options_.projector_options;
  projector_options.task_singular_values = false;
  projector_ = core::nullspace_projector(options_.projector, j_p_, mass_, projector_options);
  tau_secondary_.setZero();
  for (const core::LinkProximity& p : proximities_) {
    const Eigen::Vector3d raw = core::repulsive_force(p.distance, p.normal, options_.field);
    mj_jac(m_, d_, jac_point_.data(), nullptr, p.p_link.data(), link_body_[p.link]);
    j_s_ = jac_point_;
    const core::NullSpaceQuality quality = core::null_space_quality(projector_, j_s_);
    const core::ProjectedForce projected = core::projected_force(quality, raw, options_.projection);
    tau_secondary_.noalias() += j_s_.transpose() * projected.force.head<3>();
  }
  scratch_.noalias() = -options_.null_inertia_damping * (mass_ * v_);
  scratch_ -= options_.null_damping * v_;
  scratch_ += tau_secondary_;
  tau_.noalias() += projector_.transpose * scratch_;
  const Eigen::VectorXd& limits = options_.torque_limits;
  for (int i = 0; i < n_; ++i)
    tau_[i] = std::clamp(tau_[i], -limits[i], limits[i]);
}

}  // namespace nsq::bench
