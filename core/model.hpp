#pragma once
// The robot model: an immutable kinematic tree with inertias and collision geometry.
//
// Conventions (Pinocchio-like): the model has n movable joints, each moving one rigid body.
// URDF links joined by fixed joints are merged into the body of their nearest movable
// ancestor (or the base), keeping their placement as a link frame. Joints are stored in
// topological order: a joint's parent index is always smaller than its own.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace nsq::core {

/// Mass properties of a rigid body, expressed in the frame of the body they belong to.
struct Inertial {
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass, m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the COM, axes of the frame, kg·m²
};

/// Combines two inertials given in the same frame (masses add, parallel-axis theorem).
Inertial combine(const Inertial& a, const Inertial& b);

/// Re-expresses an inertial given in frame B in frame A, where `a_T_b` maps B coordinates to A.
Inertial transform(const Inertial& inertial, const Eigen::Isometry3d& a_T_b);

/// One collision element of a link, in the link's frame.
struct CollisionGeometry {
  enum class Kind { kMesh, kBox, kCylinder, kSphere };
  Kind kind = Kind::kMesh;
  std::string name;  ///< the URDF element's name, may be empty
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< element frame in the link frame
  std::string mesh_path;  ///< kMesh: absolute path of the resolved file
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< kMesh: per-axis scale
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();    ///< kBox: full edge lengths, m
  double radius = 0.0;                                   ///< kCylinder, kSphere: m
  double length = 0.0;  ///< kCylinder: full length along the element's z axis, m
};

enum class JointType { kRevolute, kContinuous, kPrismatic };

/// A movable joint and the rigid body it moves.
struct Joint {
  std::string name;
  JointType type = JointType::kRevolute;
  int parent = -1;  ///< index of the parent joint, -1 for the fixed base
  /// Pose of this joint's frame in the parent joint's frame (or the base frame) at q = 0.
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint frame
  double lower = 0.0;  ///< position limits, rad or m (±inf for continuous joints)
  double upper = 0.0;
  double velocity_limit = 0.0;  ///< rad/s or m/s, 0 when the URDF gives none
  double effort_limit = 0.0;    ///< N·m or N, 0 when the URDF gives none
  double damping = 0.0;         ///< viscous friction from <dynamics>, N·m·s/rad
  Inertial body;                ///< all links rigidly moved by this joint, in the joint frame
};

/// A URDF link: a frame rigidly attached to a joint's body (or to the base).
struct Link {
  std::string name;
  int joint = -1;  ///< the movable joint whose body carries this link, -1 for the base
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  ///< link frame in joint frame
  Inertial inertial;  ///< the link's own inertial, in the link frame (mass 0 when absent)
  std::vector<CollisionGeometry> collisions;
};

/// A URDF joint off the chain of a reduced model, held at one value (its links are rigid parts
/// of the chain body they hang from).
struct LockedJoint {
  std::string name;
  double value = 0.0;  ///< rad or m
  std::string mimics;  ///< the master joint when it is a mimic joint, else empty
};

/// The immutable robot model. Build one with `load_urdf` and share it between runs.
struct Model {
  std::string name;
  std::string source;  ///< the file the model was loaded from
  std::vector<Joint> joints;
  std::vector<Link> links;
  /// supports[i]: the joints from the root to joint i inclusive, in order.
  std::vector<std::vector<int>> supports;
  /// Base body inertial (links attached to the base), in the base frame; no effect on dynamics.
  Inertial base;
  /// Reduced model (UrdfOptions::ee): the end-effector link of the chain, else -1 (a tree).
  int chain_end = -1;
  /// Reduced model: the URDF joints held fixed, in file order.
  std::vector<LockedJoint> locked;
  /// What the loader noticed and accepted (mass 0 links, no inertials, meshes found relative
  /// to the URDF): each also said once on stderr.
  std::vector<std::string> notes;

  int nq() const { return static_cast<int>(joints.size()); }
  /// Index of the link with this name, or -1.
  int link_index(const std::string& link_name) const;
  /// Index of the joint with this name, or -1.
  int joint_index(const std::string& joint_name) const;
  /// Sum of the masses of all links, kg.
  double total_mass() const;
  /// True when some link has a mass (the model carries dynamics, not only kinematics).
  bool has_masses() const { return total_mass() > 0.0; }
  /// True when joint `ancestor` is `joint` or lies on the path from the root to it.
  bool supports_joint(int ancestor, int joint) const;
  /// The end-effector link of a reduced model; else the link farthest from the base along the
  /// first chain (the default end-effector frame).
  int last_link() const;
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  Eigen::VectorXd velocity_limits() const;
  Eigen::VectorXd effort_limits() const;
};

/// What keeps the model from dynamics, or empty: a joint that moves no mass (no link after it
/// has an <inertial>) makes the joint-space inertia singular. The text names the joint's own
/// link: "link 'L' has no mass: runs need the link masses (<inertial>); ...".
std::string missing_mass(const Model& model);

}  // namespace nsq::core
