#include "core/model.hpp"

#include <algorithm>

#include "core/spatial.hpp"

namespace nsq::core {

Inertial combine(const Inertial& a, const Inertial& b) {
  Inertial out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0.0) return out;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  // Parallel-axis theorem: I_about_c = I_com - m [d]x [d]x with d = com - c.
  const Eigen::Vector3d da = a.com - out.com;
  const Eigen::Vector3d db = b.com - out.com;
  out.inertia = a.inertia - a.mass * skew(da) * skew(da) + b.inertia - b.mass * skew(db) * skew(db);
  return out;
}

Inertial transform(const Inertial& inertial, const Eigen::Isometry3d& a_T_b) {
  Inertial out;
  out.mass = inertial.mass;
  out.com = a_T_b * inertial.com;
  const Eigen::Matrix3d r = a_T_b.linear();
  out.inertia = r * inertial.inertia * r.transpose();
  return out;
}

int Model::link_index(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int Model::joint_index(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

double Model::total_mass() const {
  double mass = 0.0;
  for (const Link& link : links)
    mass += link.inertial.mass;
  return mass;
}

bool Model::supports_joint(int ancestor, int joint) const {
  if (joint < 0 || ancestor < 0) return false;
  const std::vector<int>& path = supports[joint];
  return std::find(path.begin(), path.end(), ancestor) != path.end();
}

int Model::last_link() const {
  if (chain_end >= 0) return chain_end;
  // Follow the chain through the first child at each joint, then take the last link
  // attached to the deepest joint reached (so a fixed flange after the last joint wins).
  int joint = -1;
  for (;;) {
    int child = -1;
    for (int j = 0; j < nq(); ++j) {
      if (joints[j].parent == joint) {
        child = j;
        break;
      }
    }
    if (child < 0) break;
    joint = child;
  }
  int last = -1;
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    if (links[l].joint == joint) last = l;
  }
  return last;
}

std::string missing_mass(const Model& model) {
  std::vector<double> moved(model.joints.size(), 0.0);
  for (int i = 0; i < model.nq(); ++i) {
    for (int j : model.supports[i])
      moved[j] += model.joints[i].body.mass;
  }
  for (int j = 0; j < model.nq(); ++j) {
    if (moved[j] > 0) continue;
    std::string link = "?";
    for (const Link& l : model.links) {
      if (l.joint == j) {
        link = l.name;
        break;
      }
    }
    return "link '" + link + "' has no mass: runs need the link masses (<inertial>); joint '" +
           model.joints[j].name + "' moves no mass, so the joint-space inertia is singular";
  }
  return "";
}

Eigen::VectorXd Model::lower_limits() const {
  Eigen::VectorXd v(nq());
  for (int i = 0; i < nq(); ++i)
    v[i] = joints[i].lower;
  return v;
}

Eigen::VectorXd Model::upper_limits() const {
  Eigen::VectorXd v(nq());
  for (int i = 0; i < nq(); ++i)
    v[i] = joints[i].upper;
  return v;
}

Eigen::VectorXd Model::velocity_limits() const {
  Eigen::VectorXd v(nq());
  for (int i = 0; i < nq(); ++i)
    v[i] = joints[i].velocity_limit;
  return v;
}

Eigen::VectorXd Model::effort_limits() const {
  Eigen::VectorXd v(nq());
  for (int i = 0; i < nq(); ++i)
    v[i] = joints[i].effort_limit;
  return v;
}

}  // namespace nsq::core
