#include "core/urdf_loader.hpp"

#include <console_bridge/console.h>

#include "core/notes.hpp"

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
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

// urdfdom reads a mass it cannot parse ("nan", "inf", "heavy") as 0, which is a massless
// link since issue 15: check every <mass value="..."> of the text is a finite number first.
void check_mass_texts(const std::string& xml, const std::string& source) {
  for (size_t at = xml.find("<mass"); at != std::string::npos; at = xml.find("<mass", at + 5)) {
    const size_t end = xml.find('>', at);
    const std::string tag = xml.substr(at, end == std::string::npos ? std::string::npos : end - at);
    const size_t key = tag.find("value");
    const size_t open = key == std::string::npos ? key : tag.find_first_of("\"'", key);
    if (open == std::string::npos) continue;  // urdfdom reports a <mass> without a value
    const size_t close = tag.find(tag[open], open + 1);
    const std::string text =
        tag.substr(open + 1, close == std::string::npos ? close : close - open - 1);
    char* stop = nullptr;
    const double value = std::strtod(text.c_str(), &stop);
    const bool whole =
        stop != text.c_str() && std::string(stop).find_first_not_of(" \t\n\r") == std::string::npos;
    if (whole && std::isfinite(value)) continue;
    // Name the link: the last <link name="..."> before the mass.
    const size_t link = xml.rfind("<link", at);
    std::string name = "?";
    if (link != std::string::npos) {
      const size_t q1 = xml.find_first_of("\"'", xml.find("name", link));
      const size_t q2 = q1 == std::string::npos ? q1 : xml.find(xml[q1], q1 + 1);
      if (q2 != std::string::npos) name = xml.substr(q1 + 1, q2 - q1 - 1);
    }
    throw ModelError(source + ": link '" + name +
                     "' inertial: mass must be finite and >= 0, got '" + text + "'");
  }
}

// The <name> of a package.xml, or empty when the file has none (comments skipped).
std::string package_xml_name(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string text(64 * 1024, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  for (size_t open = text.find("<!--"); open != std::string::npos; open = text.find("<!--")) {
    const size_t close = text.find("-->", open);
    text.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  const size_t start = text.find("<name>");
  if (start == std::string::npos) return "";
  const size_t end = text.find("</name>", start);
  if (end == std::string::npos) return "";
  std::string name = text.substr(start + 6, end - start - 6);
  const auto space = [](unsigned char c) { return std::isspace(c) != 0; };
  name.erase(name.begin(), std::find_if_not(name.begin(), name.end(), space));
  name.erase(std::find_if_not(name.rbegin(), name.rend(), space).base(), name.end());
  return name;
}

// A folder under `root` (depth <= kPackageSearchDepth) whose package.xml names `package`, as
// ROS's package crawl finds it (it does not descend into a package).
std::optional<fs::path> find_package_xml(const fs::path& root, const std::string& package,
                                         int depth = 0) {
  std::error_code error;
  if (!fs::is_directory(root, error)) return std::nullopt;
  const fs::path manifest = root / "package.xml";
  if (fs::is_regular_file(manifest, error)) {
    if (package_xml_name(manifest) == package) return root;
    return std::nullopt;
  }
  if (depth >= kPackageSearchDepth) return std::nullopt;
  std::vector<fs::path> children;
  for (fs::directory_iterator it(root, fs::directory_options::skip_permission_denied, error), end;
       !error && it != end; it.increment(error)) {
    if (it->is_directory(error) && !it->is_symlink(error)) children.push_back(it->path());
  }
  std::sort(children.begin(), children.end());  // the same answer on every file system
  for (const fs::path& child : children) {
    if (auto found = find_package_xml(child, package, depth + 1)) return found;
  }
  return std::nullopt;
}

fs::path resolve_package_uri(const std::string& uri, const std::string& source,
                             const fs::path& base_dir, const UrdfOptions& options) {
  const std::string rest = uri.substr(std::strlen("package://"));
  const size_t slash = rest.find('/');
  const std::string package = rest.substr(0, slash);
  const std::string inside = slash == std::string::npos ? "" : rest.substr(slash + 1);
  std::vector<fs::path> roots = options.package_path;
  for (const char* variable : {"NSQ_PACKAGE_PATH", "ROS_PACKAGE_PATH"}) {
    for (fs::path& root : split_path_list(std::getenv(variable)))
      roots.push_back(root);
  }
  const std::vector<fs::path> prefixes = split_path_list(std::getenv("AMENT_PREFIX_PATH"));
  std::error_code error;
  // 1. package.xml names the package; 2. an ament prefix's share/NAME; 3. a folder named NAME.
  for (const fs::path& root : roots) {
    if (auto found = find_package_xml(root, package)) return *found / inside;
  }
  for (const fs::path& prefix : prefixes) {
    if (fs::is_directory(prefix / "share" / package, error))
      return prefix / "share" / package / inside;
  }
  for (fs::path root : roots) {
    if (root.filename().empty()) root = root.parent_path();  // "dir/" names "dir"
    const fs::path candidate = root.filename() == package ? root / inside : root / package / inside;
    if (fs::exists(candidate, error)) return candidate;
  }
  // 4. As PyBullet: the rest of the path relative to the URDF's folder and its parents.
  std::vector<fs::path> relative;
  for (fs::path dir = base_dir; !dir.empty(); dir = dir.parent_path()) {
    relative.push_back(dir);
    for (const fs::path& candidate : {dir / inside, dir / package / inside}) {
      if (!inside.empty() && fs::is_regular_file(candidate, error)) {
        say_once(source + ": package '" + package + "' is in no package path: its files are " +
                 "taken relative to the URDF's folder or a parent, as PyBullet does (found under " +
                 dir.string() + ")");
        return candidate.lexically_normal();
      }
    }
    if (dir == dir.parent_path()) break;
  }
  std::string looked;
  const auto list = [&](const std::string& what, const std::vector<fs::path>& paths) {
    looked += "; " + what + ": ";
    if (paths.empty()) looked += "(none)";
    for (size_t i = 0; i < paths.size(); ++i)
      looked += (i ? ", " : "") + paths[i].string();
  };
  list("package.xml <name> or a folder '" + package +
           "' under (options, NSQ_PACKAGE_PATH, "
           "ROS_PACKAGE_PATH, depth " +
           std::to_string(kPackageSearchDepth) + ")",
       roots);
  list("share/" + package + " under AMENT_PREFIX_PATH", prefixes);
  list("'" + inside + "' relative to the URDF's folder and its parents", relative);
  throw ModelError(source + ": cannot resolve '" + uri + "': package '" + package + "' not found" +
                   looked);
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
    if (options_.ee) plan_reduction(urdf, *root);
    add_link(*root, -1, Eigen::Isometry3d::Identity());
    if (model_.joints.empty()) fail("the robot has no movable joint");
    if (options_.ee) model_.chain_end = model_.link_index(ee_);
    if (!massless_.empty()) {
      note(std::to_string(massless_count_) + " link(s) with mass 0 taken as massless (their " +
           "inertia is ignored): " + massless_);
    }
    if (!model_.has_masses()) {
      note(
          "no link has a mass (<inertial>): kinematics only; runs and the dynamic projector "
          "need the link masses");
    }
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

  void note(const std::string& what) {
    model_.notes.push_back(source_ + ": " + what);
    say_once(model_.notes.back());
  }

  static bool movable(const urdf::Joint& joint) {
    return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
           joint.type == urdf::Joint::PRISMATIC;
  }

  // The default chain end: follow the tree while each body has exactly one movable joint
  // below it (through fixed joints), and take the last link of the body where it branches.
  static std::string default_chain_end(const urdf::Link& root) {
    const urdf::Link* body = &root;
    for (int guard = 0; guard < 4096; ++guard) {
      std::vector<const urdf::Link*> links{body};
      const urdf::Link* next = nullptr;
      int moving = 0;
      for (size_t i = 0; i < links.size() && links.size() < 4096; ++i) {
        for (const urdf::JointSharedPtr& joint : links[i]->child_joints) {
          const urdf::Link* child = nullptr;
          for (const urdf::LinkSharedPtr& l : links[i]->child_links) {
            if (l && l->name == joint->child_link_name) child = l.get();
          }
          if (child == nullptr) continue;  // add_link reports it
          if (joint->type == urdf::Joint::FIXED) {
            links.push_back(child);
          } else if (++moving == 1) {
            next = child;
          }
        }
      }
      if (moving != 1) return links.back()->name;
      body = next;
    }
    return body->name;
  }

  // Reduced model: the joints from the root to the end effector stay, every other one is
  // locked at its value (options.locked, 0 clamped into the limits, or its master's).
  void plan_reduction(const urdf::ModelInterface& urdf, const urdf::Link& root) {
    ee_ = options_.ee->empty() ? default_chain_end(root) : *options_.ee;
    urdf::LinkConstSharedPtr link = urdf.getLink(ee_);
    if (!link) fail("no link named '" + ee_ + "' (the end effector)");
    for (int guard = 0; link && link->parent_joint && guard < 100000; ++guard) {
      chain_.insert(link->parent_joint->name);
      link = link->getParent();
    }
    for (const auto& [name, value] : options_.locked) {
      const auto it = urdf.joints_.find(name);
      const std::string where = "locked joint '" + name + "': ";
      if (it == urdf.joints_.end() || !it->second) fail(where + "no joint of that name");
      const urdf::Joint& joint = *it->second;
      if (chain_.count(name)) {
        fail(where + "it is on the chain to '" + ee_ + "'; only joints off the chain are locked");
      }
      if (!movable(joint)) fail(where + "not a revolute, continuous or prismatic joint");
      if (joint.mimic)
        fail(where + "a mimic joint of '" + joint.mimic->joint_name + "': lock that");
      check_within_limits(joint, value, where);
    }
    for (const auto& [name, joint] : urdf.joints_) {
      if (!joint || !movable(*joint)) continue;
      if (chain_.count(name)) {
        if (joint->mimic) {
          fail("joint '" + name + "' is on the chain to '" + ee_ + "' and is a mimic joint of '" +
               joint->mimic->joint_name + "': the chain's joints must move independently");
        }
        continue;
      }
      const double value = locked_value(urdf, *joint, 0);
      locked_[name] = value;
      model_.locked.push_back({name, value, joint->mimic ? joint->mimic->joint_name : ""});
    }
  }

  void check_within_limits(const urdf::Joint& joint, double value, const std::string& where) {
    if (!std::isfinite(value)) fail(where + "the value must be finite");
    if (joint.type != urdf::Joint::CONTINUOUS && joint.limits &&
        (value < joint.limits->lower || value > joint.limits->upper)) {
      fail(where + std::to_string(value) + " is outside its limits [" +
           std::to_string(joint.limits->lower) + ", " + std::to_string(joint.limits->upper) + "]");
    }
  }

  double locked_value(const urdf::ModelInterface& urdf, const urdf::Joint& joint, int depth) {
    if (depth > 64) fail("joint '" + joint.name + "': mimic joints form a cycle");
    if (joint.mimic) {
      const std::string& master = joint.mimic->joint_name;
      const auto it = urdf.joints_.find(master);
      if (it == urdf.joints_.end() || !it->second || !movable(*it->second)) {
        fail("joint '" + joint.name + "' mimics '" + master + "', which is not a movable joint");
      }
      if (chain_.count(master)) {
        fail("joint '" + joint.name + "' mimics '" + master + "', which is on the chain to '" +
             ee_ + "': a joint off the chain coupled to it is not supported");
      }
      const double value = joint.mimic->multiplier * locked_value(urdf, *it->second, depth + 1) +
                           joint.mimic->offset;
      if (!std::isfinite(value)) fail("joint '" + joint.name + "': mimic value is not finite");
      return value;
    }
    const auto given = options_.locked.find(joint.name);
    if (given != options_.locked.end()) return given->second;
    if (joint.type == urdf::Joint::CONTINUOUS || !joint.limits) return 0.0;
    return std::clamp(0.0, joint.limits->lower, std::max(joint.limits->lower, joint.limits->upper));
  }

  // The motion of a locked joint at `value`, in its joint frame.
  Eigen::Isometry3d locked_motion(const urdf::Joint& joint, double value) const {
    const Eigen::Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-9) {
      fail("joint '" + joint.name + "': the axis must be a non-zero vector");
    }
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.type == urdf::Joint::PRISMATIC) {
      motion.translation() = value * axis.normalized();
    } else {
      motion.linear() = Eigen::AngleAxisd(value, axis.normalized()).toRotationMatrix();
    }
    return motion;
  }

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
      const auto locked = locked_.find(urdf_joint->name);
      if (locked != locked_.end()) {
        add_link(*child, joint, placement * origin * locked_motion(*urdf_joint, locked->second));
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
    if (urdf_joint.mimic) {
      fail(where + "a mimic joint of '" + urdf_joint.mimic->joint_name +
           "' in a full tree: name the end effector (robot.ee, --ee) so that it is locked");
    }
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

  Inertial read_inertial(const urdf::Link& link) {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "' inertial: ";
    // Mass 0 is a common way of writing a massless frame: its inertia means nothing.
    if (in.mass == 0.0) {
      massless_ += (massless_.empty() ? "'" : ", '") + link.name + "'";
      ++massless_count_;
      return Inertial{};
    }
    if (!std::isfinite(in.mass) || !(in.mass > 0)) {
      fail(where + "mass must be finite and >= 0 (0 or no <inertial> for a massless link), got " +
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
  std::string ee_;                        // reduced model: the end-effector link
  std::set<std::string> chain_;           // reduced model: joints from the root to ee_
  std::map<std::string, double> locked_;  // reduced model: locked joint -> value
  std::string massless_;                  // links with mass 0, quoted, comma-separated
  int massless_count_ = 0;                // how many
};

}  // namespace

std::filesystem::path resolve_mesh_uri(const std::string& uri, const std::string& source,
                                       const std::filesystem::path& base_dir,
                                       const UrdfOptions& options) {
  const std::string kFile = "file://";
  const std::string kPackage = "package://";
  if (uri.empty()) throw ModelError(source + ": empty mesh filename");
  if (uri.rfind(kFile, 0) == 0) return fs::path(uri.substr(kFile.size()));
  if (uri.rfind(kPackage, 0) == 0) return resolve_package_uri(uri, source, base_dir, options);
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
  check_mass_texts(xml, source);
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
