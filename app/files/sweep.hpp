#pragma once
// Parameter sweeps: a base scenario and ranges of parameters (approach direction and speed,
// obstacle mesh, size and start offset, ρ_0, μ, initial q), expanded as a grid or a seeded
// random sample into scenario variants. scenarios/README.md ("Sweep files") documents the
// format; like scenario files it is read strictly, errors naming FILE:LINE: key.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/files/scenario.hpp"

namespace nsq::app {

/// What a sweep can vary, in the order variants are drawn and columns written.
enum class SweepParameter {
  kAzimuth,
  kElevation,
  kSpeed,
  kOffset,
  kMesh,
  kSize,
  kRho0,
  kGain,
  kQ0,
  kLink
};

/// The key of a parameter in a sweep file ("azimuth_deg", ...).
const char* parameter_key(SweepParameter parameter);

/// One value a parameter takes.
struct SweepValue {
  double number = 0.0;     ///< azimuth_deg, elevation_deg, speed, size, rho0, gain
  Eigen::VectorXd vector;  ///< offset (3), q0 (n)
  std::string path;        ///< mesh: absolute; link: the link's name (vector: the point in it)
  std::string cell;        ///< as written in summary.csv's `sweep.<key>` column
};

struct SweepRange {
  SweepParameter parameter = SweepParameter::kSpeed;
  int line = 0;                    ///< in the sweep file
  std::vector<SweepValue> values;  ///< a list, or a grid's evenly spaced values
  std::optional<double> from, to;  ///< a random sample's interval (numbers only)
};

/// A straight approach that replaces the swept obstacle's pose and motion: it starts
/// `distance` from `target` on the side given by azimuth and elevation (plus the offset) and
/// moves towards the target at `speed` from time `start`, for `travel` metres.
struct SweepApproach {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< m, base frame
  /// When set, the target is this link's point `target_point` (link frame, m) at the
  /// variant's q0 instead (`target: {link: NAME, point: [x, y, z]}`, or the `link` parameter).
  std::string target_link;
  Eigen::Vector3d target_point = Eigen::Vector3d::Zero();
  double distance = 0.3;       ///< m
  double travel = 0.3;         ///< m
  double start = 0.0;          ///< s
  double azimuth_deg = 0.0;    ///< about z from +x towards +y: the side it comes from
  double elevation_deg = 0.0;  ///< above the xy plane
  double speed = 0.05;         ///< m/s
  /// m: where the obstacle would start nearer than this to any link at the variant's q0, its
  /// start moves out along the approach line (and its travel grows alike, so that it ends
  /// where it would have); 0: off.
  double clearance = 0.0;
  /// Links (indices into core::Model::links) the obstacle must not be driven into: its travel
  /// ends where its hull would first come within `stop_distance` of one of them at the
  /// variant's q0 (`stop_before: {links: [...], distance: D}`); empty: off. For the links no
  /// joint can move out of an obstacle's way (a Panda's base and shoulder), whose contact no
  /// controller could prevent.
  std::vector<int> stop_links;
  double stop_distance = 0.0;  ///< m
};

/// The arm-and-one-obstacle scenes `approach.clearance` measures with, one per obstacle mesh,
/// built once per sweep and shared by its variants (thread-safe).
class StartClearanceScenes;

struct Sweep {
  std::string file;  ///< the sweep file as given
  std::string name;  ///< defaults to the file's stem
  std::string description;
  std::string content_hash;  ///< FNV-1a 64 of the sweep file
  Scenario base;
  std::vector<AvoidanceMode> modes;  ///< default: the base's avoidance.modes
  int obstacle = 0;                  ///< index of the obstacle the obstacle parameters change
  std::optional<SweepApproach> approach;
  /// `priority:` overrides the base's avoidance.priority in every variant (strict or safety).
  std::optional<core::Priority> priority;
  bool random = false;             ///< a random sample instead of the full grid
  int count = 0;                   ///< random: how many variants
  std::uint64_t seed = 0;          ///< random: std::mt19937_64's seed, at most kMaxSeed
  std::vector<SweepRange> ranges;  ///< in SweepParameter order
  std::shared_ptr<StartClearanceScenes> clearance_scenes;  ///< set by load_sweep
};

/// The largest seed of a random sample (sample.seed, nsq sweep --seed): seeds are read as
/// numbers, which hold every whole number below 2^53 exactly.
inline constexpr std::uint64_t kMaxSeed = (std::uint64_t{1} << 53) - 1;

/// Reads and validates a sweep file and its base scenario; every listed value (and both ends
/// of a random interval) is checked as the scenario reader would check it. Throws ScenarioError.
Sweep load_sweep(const std::filesystem::path& file);

struct ScenarioOverride;
/// load_sweep with `base_overrides` applied to the base scenario's document before it is read
/// (`nsq sweep --set KEY=VALUE`): every variant starts from the overridden base, and the sweep's
/// own parameters and `priority:` still set what they set. The sweep's content hash covers them.
Sweep load_sweep(const std::filesystem::path& file,
                 const std::vector<ScenarioOverride>& base_overrides);

/// The variants' parameter values: one SweepValue per range, in range order. A grid varies the
/// last range fastest. A random sample draws each range from its own std::mt19937_64, seeded
/// through std::seed_seq with `seed` and the parameter (so adding a range leaves the others'
/// draws alone), uniformly over an interval or a list, with the project's own mapping from
/// bits to numbers: the same file gives the same sample on every platform.
std::vector<std::vector<SweepValue>> sweep_points(const Sweep& sweep);

/// Number of variants: the grid's size or the sample's count.
size_t sweep_size(const Sweep& sweep);

/// The base scenario with one point's values applied, named `<sweep name>_<index>`.
Scenario sweep_variant(const Sweep& sweep, const std::vector<SweepValue>& point, size_t index);

/// The extra summary.csv columns: `sweep.<key>` per range, then, for a sweep with an approach,
/// `sweep.travel_m` (how far the variant's obstacle moves, after approach.clearance and
/// approach.stop_before).
std::vector<std::string> sweep_columns(const Sweep& sweep);

/// A variant's cells for sweep_columns: its point's values, then (with an approach) the
/// travel of `variant`'s approaching obstacle (m).
std::vector<std::string> sweep_cells(const Sweep& sweep, const std::vector<SweepValue>& point,
                                     const Scenario& variant);

}  // namespace nsq::app
