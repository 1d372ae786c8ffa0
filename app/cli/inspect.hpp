#pragma once
// `nsq inspect`: a robot model's summary and, at a configuration, a frame's pose and
// Jacobian, the joint-space inertia and the gravity torques.

#include <Eigen/Core>
#include <map>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace nsq::app {

/// An obstacle for the distance report: `--obstacle MESH --obstacle-pose x,y,z[,r,p,y]
/// [--obstacle-scale s]`.
struct InspectObstacle {
  std::string mesh;    ///< mesh file (OBJ, STL, DAE, PLY)
  std::string pose;    ///< x,y,z[,roll,pitch,yaw] in the base frame, m and rad
  double scale = 1.0;  ///< uniform scale of the mesh
};

struct InspectOptions {
  std::string urdf;  ///< robot description file
  std::string q;     ///< comma-separated joint positions, one per movable joint (rad or m)
  std::string ee;    ///< frame (link name) to report; empty: the chain's last link
  /// JOINT=VALUE: joints off the chain to `ee` held at a value (rad, m); the model is reduced
  /// to the chain whatever is given here.
  std::vector<std::string> locks;
  bool json = false;             ///< machine-readable output instead of text
  std::string point;             ///< link carrying the secondary-task point; empty: no NSQ report
  std::string offset = "0,0,0";  ///< the point in the link's frame, m
  std::string projector = "kinematic";  ///< kinematic | dynamic | stiffness
  std::string stiffness;  ///< K_q for the stiffness projector: n values (diagonal) or n·n
  std::vector<InspectObstacle> obstacles;  ///< obstacles for the distance report
};

/// A bad command-line value; the message names the option and what was expected.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses `--lock JOINT=VALUE` entries; UsageError for a malformed one.
std::map<std::string, double> parse_locks(const std::vector<std::string>& locks);

/// Parses "a,b,c" into numbers; `what` names the option in errors.
Eigen::VectorXd parse_vector(const std::string& text, const std::string& what);

/// Runs the inspection and writes it to `out`. Throws core::ModelError for an unusable URDF,
/// UsageError for bad options.
void run_inspect(const InspectOptions& options, std::ostream& out);

}  // namespace nsq::app
