#include "collision/scene.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace nsq::collision {
namespace {

Shape element_shape(const core::CollisionGeometry& element) {
  using Kind = core::CollisionGeometry::Kind;
  switch (element.kind) {
    case Kind::kMesh: {
      MeshLoadOptions load;
      load.scale = element.mesh_scale;
      return Shape::from_mesh(load_mesh(element.mesh_path, load));
    }
    case Kind::kBox:
      return Shape::box(element.box_size);
    case Kind::kCylinder:
      return Shape::cylinder(element.radius, element.length);
    case Kind::kSphere:
      return Shape::sphere(element.radius);
  }
  throw std::logic_error("unknown collision geometry kind");
}

// World bounds of a box given in a body frame at pose X_WB.
Eigen::AlignedBox3d world_box(const Eigen::AlignedBox3d& box, const Eigen::Isometry3d& X_WB) {
  const Eigen::Vector3d center = X_WB * box.center();
  const Eigen::Vector3d half = X_WB.linear().cwiseAbs() * (0.5 * box.sizes());
  return Eigen::AlignedBox3d(center - half, center + half);
}

double box_gap(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  const Eigen::Vector3d gap = (a.min() - b.max()).cwiseMax(b.min() - a.max()).cwiseMax(0.0);
  return gap.norm();
}

// The square of box_gap, without its square root, for tests that only need to be
// conservative: summed in another order than box_gap's norm, it may differ from box_gap² by a
// few units in the last place, which kFarSlack covers.
inline double box_gap_squared(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double g = std::max(std::max(a.min()[i] - b.max()[i], b.min()[i] - a.max()[i]), 0.0);
    sum += g * g;
  }
  return sum;
}

// Relative slack on a squared distance: far beyond the rounding of box_gap_squared and of
// the squared threshold (a few 1e-16), far below any distance that matters.
constexpr double kFarSlack = 1e-12;

// True when what boxes with this squared gap contain is proven farther apart than `distance`
// (m): box_gap > distance, with the slack for rounding. Against a negative distance (a
// penetration) any positive gap proves it; a zero gap (overlapping boxes) proves nothing.
inline bool proven_farther(double gap_squared, double distance) {
  return distance < 0 ? gap_squared > 0 : gap_squared > distance * distance * (1 + kFarSlack);
}

}  // namespace

Scene::Scene(const core::Model& model, const std::vector<Shape>& obstacles,
             const GeometryOptions& options)
    : model_links_(static_cast<int>(model.links.size())) {
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const core::Link& link = model.links[l];
    if (link.collisions.empty()) continue;
    LinkGeometry geometry;
    geometry.link = l;
    for (const core::CollisionGeometry& element : link.collisions) {
      geometry.elements.emplace_back(element_shape(element), options);
      geometry.origins.push_back(element.origin);
      const Eigen::AlignedBox3d box = geometry.elements.back().bounds();
      geometry.bounds.extend(world_box(box, element.origin));
    }
    links_.push_back(std::move(geometry));
  }
  for (const Shape& shape : obstacles)
    obstacles_.emplace_back(shape, options);
}

SceneData::SceneData(const Scene& scene)
    : pairs(static_cast<size_t>(scene.link_count() * scene.obstacle_count())),
      nearest(static_cast<size_t>(scene.link_count())),
      link_boxes(static_cast<size_t>(scene.link_count())),
      obstacle_boxes(static_cast<size_t>(scene.obstacle_count())) {
  evaluated.reserve(pairs.size());
  size_t extra_elements = 0;  // per obstacle: the elements beyond each link's first
  for (int slot = 0; slot < scene.link_count(); ++slot)
    extra_elements += static_cast<size_t>(std::max(0, scene.element_count(slot) - 1));
  elements.reserve(extra_elements * static_cast<size_t>(scene.obstacle_count()));
  evaluated_pair.assign(pairs.size(), 0);
  near_obstacles.reserve(obstacle_boxes.size());
  candidates.reserve(obstacle_boxes.size());
  for (int slot = 0; slot < scene.link_count(); ++slot) {
    nearest[slot].link = scene.link(slot);
    for (int o = 0; o < scene.obstacle_count(); ++o) {
      LinkObstacleDistance& pair = pairs[slot * scene.obstacle_count() + o];
      pair.link = scene.link(slot);
      pair.obstacle = o;
    }
  }
}

// The steps of compute_distances, with access to the scene's link geometry.
struct SceneQuery {
  using Poses = std::vector<Eigen::Isometry3d>;

  // Forgets the pairs the last query evaluated (the others were left unevaluated) and the
  // links' nearest obstacles.
  static void reset(SceneData& data) {
    for (int index : data.evaluated) {
      LinkObstacleDistance& pair = data.pairs[index];
      pair.computed = false;
      pair.degenerate = false;
      pair.distance = std::numeric_limits<double>::infinity();
      data.evaluated_pair[index] = 0;
    }
    data.evaluated.clear();
    data.elements.clear();
    for (LinkObstacleDistance& nearest : data.nearest) {
      nearest.obstacle = -1;
      nearest.computed = false;
      nearest.distance = std::numeric_limits<double>::infinity();
      nearest.degenerate = false;
    }
  }

  // World boxes of every link and obstacle, and the obstacles whose box is not proven farther
  // than `cutoff` from the box around all links. That box contains every link's box, so its
  // gap to an obstacle's box is at most any link's (its bounds are mins and maxes of the same
  // numbers, and the gap is monotone in them); with kFarSlack over the rounding, an obstacle
  // left out is one the per-link test (box_gap > cutoff) skips for every link.
  static void broadphase(const Scene& scene, SceneData& data, const Poses& link_poses_W,
                         const Poses& obstacle_poses_W, double cutoff) {
    Eigen::AlignedBox3d arm;
    for (int slot = 0; slot < scene.link_count(); ++slot) {
      const Scene::LinkGeometry& link = scene.links_[slot];
      data.link_boxes[slot] = world_box(link.bounds, link_poses_W[link.link]);
      arm.extend(data.link_boxes[slot]);
    }
    data.near_obstacles.clear();
    for (int o = 0; o < scene.obstacle_count(); ++o) {
      data.obstacle_boxes[o] = world_box(scene.obstacles_[o].bounds(), obstacle_poses_W[o]);
      if (!arm.isEmpty() && !proven_farther(box_gap_squared(arm, data.obstacle_boxes[o]), cutoff))
        data.near_obstacles.push_back(o);
    }
  }

  // The narrow phase of one pair: the minimum over the link's elements, each later element
  // only needing to beat the best so far. Records the pair as evaluated and offers it as the
  // link's nearest (the lowest obstacle index on ties).
  static void evaluate(const Scene& scene, SceneData& data, int slot, int o,
                       const Poses& link_poses_W, const Poses& obstacle_poses_W, double cutoff,
                       DistanceOptions narrow, bool per_element_wanted = false) {
    const Scene::LinkGeometry& link = scene.links_[slot];
    const Eigen::Isometry3d& X_WL = link_poses_W[link.link];
    const int index = slot * scene.obstacle_count() + o;
    LinkObstacleDistance& pair = data.pairs[index];
    data.evaluated.push_back(index);
    data.evaluated_pair[index] = 1;
    ++data.pairs_computed;
    const bool per_element = per_element_wanted && link.elements.size() > 1;
    const size_t first_element = data.elements.size();
    for (size_t e = 0; e < link.elements.size(); ++e) {
      narrow.cutoff = pair.distance > 0 && !per_element ? std::min(cutoff, pair.distance) : cutoff;
      const SignedDistance d = signed_distance(link.elements[e], X_WL * link.origins[e],
                                               scene.obstacles_[o], obstacle_poses_W[o], narrow);
      if (d.status == SignedDistance::Status::kBeyondCutoff) continue;
      LinkObstacleDistance result = pair;
      result.computed = true;
      result.distance = d.distance;
      result.p_link_W = d.p_A_W;
      result.p_obstacle_W = d.p_B_W;
      result.normal_W = d.nhat_BA_W;
      result.degenerate = d.status == SignedDistance::Status::kDegenerate;
      result.element = static_cast<int>(e);
      if (per_element) data.elements.push_back(result);
      if (d.distance < pair.distance) pair = result;
    }
    if (per_element) {  // the nearest element is the pair itself
      auto begin = data.elements.begin() + static_cast<std::ptrdiff_t>(first_element);
      data.elements.erase(
          std::remove_if(begin, data.elements.end(),
                         [&](const LinkObstacleDistance& r) { return r.element == pair.element; }),
          data.elements.end());
    }
    if (pair.degenerate) ++data.degenerate_total;
    LinkObstacleDistance& nearest = data.nearest[slot];
    if (pair.computed &&
        (pair.distance < nearest.distance ||
         (pair.distance == nearest.distance && nearest.obstacle >= 0 && o < nearest.obstacle)))
      nearest = pair;
  }

  // Every link's nearest obstacle beyond the cutoff: the pairs the cutoff skipped, nearest box
  // first, until a box is proven farther than the nearest distance found (a box's gap is a
  // lower bound of the pair's distance, so the pairs left are farther; a gap equal to it is
  // still evaluated, for the tie rule).
  static void nearest_beyond(const Scene& scene, SceneData& data, const Poses& link_poses_W,
                             const Poses& obstacle_poses_W, const DistanceOptions& narrow) {
    const double unbounded = std::numeric_limits<double>::infinity();
    for (int slot = 0; slot < scene.link_count(); ++slot) {
      data.candidates.clear();
      const int first = slot * scene.obstacle_count();
      for (int o = 0; o < scene.obstacle_count(); ++o) {
        if (data.evaluated_pair[first + o]) continue;  // within the cutoff
        const double gap_squared = box_gap_squared(data.link_boxes[slot], data.obstacle_boxes[o]);
        if (!proven_farther(gap_squared, data.nearest[slot].distance))
          data.candidates.emplace_back(gap_squared, o);
      }
      // Nearest box first (on equal gaps the lower obstacle), taken out one at a time: the
      // first one or two evaluated usually leave every other box farther.
      while (!data.candidates.empty()) {
        const auto next = std::min_element(data.candidates.begin(), data.candidates.end());
        if (proven_farther(next->first, data.nearest[slot].distance)) break;
        const int o = next->second;
        *next = data.candidates.back();
        data.candidates.pop_back();
        evaluate(scene, data, slot, o, link_poses_W, obstacle_poses_W, unbounded, narrow);
      }
    }
    std::sort(data.evaluated.begin(), data.evaluated.end());
  }
};

void compute_distances(const Scene& scene, SceneData& data,
                       const std::vector<Eigen::Isometry3d>& link_poses_W,
                       const std::vector<Eigen::Isometry3d>& obstacle_poses_W,
                       const QueryOptions& options) {
  const int links = scene.link_count(), obstacles = scene.obstacle_count();
  if (static_cast<int>(link_poses_W.size()) != scene.model_link_count() ||
      static_cast<int>(obstacle_poses_W.size()) != obstacles ||
      static_cast<int>(data.pairs.size()) != links * obstacles) {
    throw std::invalid_argument(
        "compute_distances: expected " + std::to_string(scene.model_link_count()) +
        " link poses and " + std::to_string(obstacles) + " obstacle poses, got " +
        std::to_string(link_poses_W.size()) + " and " + std::to_string(obstacle_poses_W.size()) +
        " (or SceneData built for another Scene)");
  }
  SceneQuery::reset(data);
  data.pairs_computed = 0;
  SceneQuery::broadphase(scene, data, link_poses_W, obstacle_poses_W, options.cutoff);
  // Pairs within the cutoff: slot by slot, obstacles in order, so `evaluated` increases. With
  // nearest_per_link they are computed as an infinite cutoff computes them (the result does
  // not depend on the order in which pairs are visited).
  const double cutoff =
      options.nearest_per_link ? std::numeric_limits<double>::infinity() : options.cutoff;
  for (int slot = 0; slot < links; ++slot) {
    for (int o : data.near_obstacles) {
      if (box_gap(data.link_boxes[slot], data.obstacle_boxes[o]) > options.cutoff) continue;
      SceneQuery::evaluate(scene, data, slot, o, link_poses_W, obstacle_poses_W, cutoff,
                           options.distance, options.per_element);
    }
  }
  if (options.nearest_per_link) {
    SceneQuery::nearest_beyond(scene, data, link_poses_W, obstacle_poses_W, options.distance);
  }
  data.pairs_culled = links * obstacles - data.pairs_computed;
}

void check_link_meshes(const core::Model& model) {
  for (const core::Link& link : model.links) {
    for (const core::CollisionGeometry& g : link.collisions) {
      if (g.kind != core::CollisionGeometry::Kind::kMesh) continue;
      MeshLoadOptions options;
      options.scale = g.mesh_scale;
      try {
        load_mesh(g.mesh_path, options);
      } catch (const MeshError& e) {
        throw MeshError(model.source + ": link '" + link.name + "': " + e.what());
      }
    }
  }
}

}  // namespace nsq::collision
