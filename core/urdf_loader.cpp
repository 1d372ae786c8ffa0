#include "core/urdf_loader.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

namespace nsq::core {
namespace {

namespace fs = std::filesystem;

// urdfdom reports parse problems through console_bridge; collect them for our error message.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& parser_mutex() {
  static std::mutex mutex;
  return mutex;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

std::vector<fs::path> split_path_list(const char* value) {
  std::vector<fs::path> out;
  if (value == nullptr) return out;
  std::stringstream stream(value);
  std::string item;
  while (std::getline(stream, item, ':')) {
    if (!item.empty()) out.emplace_back(item);
  }
  return out;
}

// The deepest element nesting of an XML text, found by a scan that skips comments, processing
// instructions, declarations, CDATA and quoted attribute values; stops counting past `limit`.
// TinyXML-2 (under urdfdom) parses recursively, so a deep document must be refused first.
int element_depth(const std::string& xml, int limit) {
  int depth = 0, deepest = 0;
  size_t i = 0;
  const auto skip_past = [&](const char* end) {
    const size_t at = xml.find(end, i);
    i = at == std::string::npos ? xml.size() : at + std::strlen(end);
  };
  while (i < xml.size() && deepest <= limit) {
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      skip_past("-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      skip_past("]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      skip_past("?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      skip_past(">");
    } else if (xml.compare(i, 2, "</") == 0) {
      depth = std::max(0, depth - 1);
      skip_past(">");
    } else {
      // A start tag: find its end outside quoted attribute values.
      char quote = 0;
      size_t j = i + 1;
      for (; j < xml.size(); ++j) {
        const char c = xml[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      const bool empty = j < xml.size() && j > i + 1 && xml[j - 1] == '/';
      if (!empty) deepest = std::max(deepest, ++depth);
      i = j + 1;
    }
  }
  return deepest;
}

class Builder {
 public:
  Builder(const std::string& source, fs::path base_dir, const UrdfOptions& options)
      : source_(source), base_dir_(std::move(base_dir)), options_(options) {}

  Model build(const urdf::ModelInterface& urdf) {
    model_.name = urdf.getName();
    model_.source = source_;
    const urdf::LinkConstSharedPtr root = urdf.getRoot();
    if (!root) fail("the URDF has no root link");
    add_link(*root, -1, Eigen::Isometry3d::Identity());
    if (model_.joints.empty()) fail("the robot has no movable joint");
    for (int i = 0; i < model_.nq(); ++i) {
      std::vector<int> path;
      for (int j = i; j >= 0; j = model_.joints[j].parent)
        path.insert(path.begin(), j);
      model_.supports.push_back(std::move(path));
    }
    return std::move(model_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw ModelError(source_ + ": " + what); }

  void add_link(const urdf::Link& urdf_link, int joint, const Eigen::Isometry3d& placement) {
    // urdfdom does not reject every closed chain: a link reached twice is one.
    if (!visited_.insert(urdf_link.name).second) {
      fail("link '" + urdf_link.name +
           "' is reached twice from the root: a kinematic loop (URDF describes a tree)");
    }
    Link link;
    link.name = urdf_link.name;
    link.joint = joint;
    link.placement = placement;
    if (urdf_link.inertial) link.inertial = read_inertial(urdf_link);
    for (const urdf::CollisionSharedPtr& collision : urdf_link.collision_array) {
      if (collision && collision->geometry) {
        link.collisions.push_back(read_collision(urdf_link.name, *collision));
      }
    }
    // The body of `joint` carries this link's mass.
    const Inertial in_body = transform(link.inertial, placement);
    Inertial& body = joint >= 0 ? model_.joints[joint].body : model_.base;
    body = combine(body, in_body);
    model_.links.push_back(std::move(link));

    for (const urdf::JointSharedPtr& urdf_joint : urdf_link.child_joints) {
      const urdf::LinkConstSharedPtr child = find_child(urdf_link, urdf_joint->child_link_name);
      const Eigen::Isometry3d origin = to_isometry(urdf_joint->parent_to_joint_origin_transform);
      if (!origin.matrix().allFinite()) {
        fail("joint '" + urdf_joint->name + "': the origin must be finite (xyz and rpy)");
      }
      if (urdf_joint->type == urdf::Joint::FIXED) {
        add_link(*child, joint, placement * origin);
        continue;
      }
      const int index = add_joint(*urdf_joint, joint, placement * origin);
      add_link(*child, index, Eigen::Isometry3d::Identity());
    }
  }

  urdf::LinkConstSharedPtr find_child(const urdf::Link& link, const std::string& name) const {
    for (const urdf::LinkSharedPtr& child : link.child_links) {
      if (child && child->name == name) return child;
    }
    fail("joint child link '" + name + "' of link '" + link.name + "' is missing");
  }

  int add_joint(const urdf::Joint& urdf_joint, int parent, const Eigen::Isometry3d& placement) {
    const std::string where = "joint '" + urdf_joint.name + "': ";
    Joint joint;
    joint.name = urdf_joint.name;
    joint.parent = parent;
    joint.placement = placement;
    switch (urdf_joint.type) {
      case urdf::Joint::REVOLUTE:
        joint.type = JointType::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        joint.type = JointType::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        joint.type = JointType::kPrismatic;
        break;
      case urdf::Joint::FLOATING:
        fail(where + "floating joints are not supported (the base must be fixed)");
      case urdf::Joint::PLANAR:
        fail(where + "planar joints are not supported");
      default:
        fail(where + "unknown joint type");
    }
    if (urdf_joint.mimic) fail(where + "mimic joints are not supported");
    const Eigen::Vector3d axis(urdf_joint.axis.x, urdf_joint.axis.y, urdf_joint.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) fail(where + "the axis must be a non-zero vector");
    joint.axis = axis.normalized();
    const double inf = std::numeric_limits<double>::infinity();
    joint.lower = -inf;
    joint.upper = inf;
    if (urdf_joint.limits) {
      if (joint.type != JointType::kContinuous) {
        joint.lower = urdf_joint.limits->lower;
        joint.upper = urdf_joint.limits->upper;
        if (!(joint.lower <= joint.upper)) {
          fail(where + "limit lower=" + std::to_string(joint.lower) +
               " exceeds upper=" + std::to_string(joint.upper));
        }
      }
      joint.velocity_limit = urdf_joint.limits->velocity;
      joint.effort_limit = urdf_joint.limits->effort;
      if (!(joint.velocity_limit >= 0) || !(joint.effort_limit >= 0) ||
          !std::isfinite(joint.velocity_limit) || !std::isfinite(joint.effort_limit)) {
        fail(where + "velocity and effort limits must be finite and >= 0");
      }
      if (std::isnan(joint.lower) || std::isnan(joint.upper)) {
        fail(where + "position limits must be numbers");
      }
    }
    if (urdf_joint.dynamics) {
      joint.damping = urdf_joint.dynamics->damping;
      if (!std::isfinite(joint.damping) || joint.damping < 0) {
        fail(where + "damping must be finite and >= 0");
      }
    }
    model_.joints.push_back(std::move(joint));
    return model_.nq() - 1;
  }

  Inertial read_inertial(const urdf::Link& link) const {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "' inertial: ";
    // An <inertial> describes a body: a massless link leaves it out.
    if (!std::isfinite(in.mass) || !(in.mass > 0)) {
      fail(where + "mass must be finite and > 0 (leave <inertial> out for a massless link), got " +
           std::to_string(in.mass));
    }
    Eigen::Matrix3d tensor;
    tensor << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!tensor.allFinite()) fail(where + "inertia must be finite");
    // A physical tensor is positive definite and its principal moments satisfy the triangle
    // inequality; allow a rounding tolerance relative to the trace.
    const Eigen::Vector3d moments =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(tensor).eigenvalues();  // ascending
    const double tolerance = 1e-12 * std::max(tensor.trace(), 1e-300);
    if (moments[0] <= 0) fail(where + "inertia tensor is not positive definite");
    if (moments[0] + moments[1] < moments[2] - tolerance) {
      fail(where + "principal moments break the triangle inequality");
    }
    const Eigen::Isometry3d origin = to_isometry(in.origin);
    if (!origin.matrix().allFinite()) fail(where + "the origin must be finite (xyz and rpy)");
    Inertial out;
    out.mass = in.mass;
    out.com = origin.translation();
    out.inertia = origin.linear() * tensor * origin.linear().transpose();
    return out;
  }

  CollisionGeometry read_collision(const std::string& link, const urdf::Collision& collision) {
    const std::string where = "link '" + link + "' collision: ";
    CollisionGeometry geometry;
    geometry.name = collision.name;
    geometry.origin = to_isometry(collision.origin);
    if (!geometry.origin.matrix().allFinite()) fail(where + "the origin must be finite");
    const urdf::Geometry& g = *collision.geometry;
    switch (g.type) {
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(g);
        geometry.kind = CollisionGeometry::Kind::kMesh;
        geometry.mesh_path = resolve_mesh_uri(mesh.filename, source_, base_dir_, options_).string();
        if (options_.require_meshes && !fs::is_regular_file(geometry.mesh_path)) {
          fail(where + "mesh file '" + geometry.mesh_path + "' (from '" + mesh.filename +
               "') does not exist");
        }
        geometry.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        if (!geometry.mesh_scale.allFinite() || !(geometry.mesh_scale.array() > 0).all()) {
          fail(where + "mesh scale must be finite and > 0");
        }
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(g);
        geometry.kind = CollisionGeometry::Kind::kBox;
        geometry.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        if (!geometry.box_size.allFinite() || !(geometry.box_size.array() > 0).all()) {
          fail(where + "box size must be finite and > 0");
        }
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(g);
        geometry.kind = CollisionGeometry::Kind::kCylinder;
        geometry.radius = cylinder.radius;
        geometry.length = cylinder.length;
        if (!(geometry.radius > 0 && geometry.length > 0) || !std::isfinite(geometry.radius) ||
            !std::isfinite(geometry.length)) {
          fail(where + "cylinder radius and length must be > 0");
        }
        break;
      }
      case urdf::Geometry::SPHERE: {
        geometry.kind = CollisionGeometry::Kind::kSphere;
        geometry.radius = static_cast<const urdf::Sphere&>(g).radius;
        if (!(geometry.radius > 0) || !std::isfinite(geometry.radius)) {
          fail(where + "sphere radius must be finite and > 0");
        }
        break;
      }
      default:
        fail(where + "unsupported geometry type");
    }
    return geometry;
  }

  std::string source_;
  fs::path base_dir_;
  const UrdfOptions& options_;
  Model model_;
  std::set<std::string> visited_;
};

}  // namespace

std::filesystem::path resolve_mesh_uri(const std::string& uri, const std::string& source,
                                       const std::filesystem::path& base_dir,
                                       const UrdfOptions& options) {
  const std::string kFile = "file://";
  const std::string kPackage = "package://";
  if (uri.empty()) throw ModelError(source + ": empty mesh filename");
  if (uri.rfind(kFile, 0) == 0) return fs::path(uri.substr(kFile.size()));
  if (uri.rfind(kPackage, 0) == 0) {
    const std::string rest = uri.substr(kPackage.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
    std::vector<fs::path> roots = options.package_path;
    for (const char* variable : {"NSQ_PACKAGE_PATH", "ROS_PACKAGE_PATH"}) {
      for (fs::path& root : split_path_list(std::getenv(variable)))
        roots.push_back(root);
    }
    for (fs::path root : roots) {
      if (root.filename().empty()) root = root.parent_path();  // "dir/" names "dir"
      const fs::path candidate =
          root.filename() == package ? root / inside : root / package / inside;
      if (fs::exists(candidate)) return candidate;
    }
    throw ModelError(source + ": cannot resolve '" + uri + "': package '" + package +
                     "' not found in the package path (NSQ_PACKAGE_PATH, ROS_PACKAGE_PATH)");
  }
  const fs::path path(uri);
  return path.is_absolute() ? path : (base_dir / path).lexically_normal();
}

Model load_urdf_string(const std::string& xml, const std::string& source,
                       const std::filesystem::path& base_dir, const UrdfOptions& options) {
  constexpr int kMaxElementDepth = 64;  // a URDF nests four levels
  if (element_depth(xml, kMaxElementDepth) > kMaxElementDepth) {
    throw ModelError(source + ": XML elements nested deeper than " +
                     std::to_string(kMaxElementDepth) + " levels: not a URDF");
  }
  urdf::ModelInterfaceSharedPtr urdf;
  CollectingHandler handler;
  {
    std::lock_guard<std::mutex> lock(parser_mutex());
    console_bridge::useOutputHandler(&handler);
    urdf = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
  }
  if (!urdf) {
    throw ModelError(source + ": not a valid URDF" +
                     (handler.messages.empty() ? "" : " (" + handler.messages + ")"));
  }
  // A closed chain in the file becomes a cycle of shared_ptrs in urdfdom's links that would
  // never be freed (LeakSanitizer found it): cut the child lists whatever the outcome.
  struct CutChildLinks {
    urdf::ModelInterface& model;
    ~CutChildLinks() {
      for (auto& entry : model.links_) {
        if (!entry.second) continue;
        entry.second->child_links.clear();
        entry.second->child_joints.clear();
      }
    }
  } cut{*urdf};
  return Builder(source, base_dir, options).build(*urdf);
}

Model load_urdf(const std::filesystem::path& path, const UrdfOptions& options) {
  const std::string source = path.string();
  std::error_code error;
  if (!fs::exists(path, error)) throw ModelError(source + ": no such file");
  if (!fs::is_regular_file(path, error)) throw ModelError(source + ": not a regular file");
  const std::uintmax_t bytes = fs::file_size(path, error);
  if (error) throw ModelError(source + ": cannot read the file size: " + error.message());
  if (bytes > options.max_file_bytes) {
    throw ModelError(source + ": the file has " + std::to_string(bytes) +
                     " bytes, more than the limit of " + std::to_string(options.max_file_bytes));
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw ModelError(source + ": cannot be opened for reading");
  std::stringstream buffer;
  buffer << file.rdbuf();
  const fs::path base_dir = fs::absolute(path).parent_path();
  return load_urdf_string(buffer.str(), source, base_dir, options);
}

}  // namespace nsq::core
