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
  for (int slot = 0; slot < scene.link_count(); ++slot) {
    nearest[slot].link = scene.link(slot);
    for (int o = 0; o < scene.obstacle_count(); ++o) {
      LinkObstacleDistance& pair = pairs[slot * scene.obstacle_count() + o];
      pair.link = scene.link(slot);
      pair.obstacle = o;
    }
  }
}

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
  data.pairs_computed = 0;
  data.pairs_culled = 0;
  // Broadphase: world boxes of every link and obstacle.
  for (int slot = 0; slot < links; ++slot) {
    data.link_boxes[slot] =
        world_box(scene.links_[slot].bounds, link_poses_W[scene.links_[slot].link]);
  }
  for (int o = 0; o < obstacles; ++o)
    data.obstacle_boxes[o] = world_box(scene.obstacles_[o].bounds(), obstacle_poses_W[o]);

  DistanceOptions narrow = options.distance;
  for (int slot = 0; slot < links; ++slot) {
    const Scene::LinkGeometry& link = scene.links_[slot];
    const Eigen::Isometry3d& X_WL = link_poses_W[link.link];
    LinkObstacleDistance& nearest = data.nearest[slot];
    nearest.obstacle = -1;
    nearest.computed = false;
    nearest.distance = std::numeric_limits<double>::infinity();
    nearest.degenerate = false;
    for (int o = 0; o < obstacles; ++o) {
      LinkObstacleDistance& pair = data.pairs[slot * obstacles + o];
      pair.computed = false;
      pair.degenerate = false;
      pair.distance = std::numeric_limits<double>::infinity();
      if (box_gap(data.link_boxes[slot], data.obstacle_boxes[o]) > options.cutoff) {
        ++data.pairs_culled;
        continue;
      }
      ++data.pairs_computed;
      // The minimum over the link's elements; each later element only needs to beat it.
      for (size_t e = 0; e < link.elements.size(); ++e) {
        narrow.cutoff =
            pair.distance > 0 ? std::min(options.cutoff, pair.distance) : options.cutoff;
        const SignedDistance d = signed_distance(link.elements[e], X_WL * link.origins[e],
                                                 scene.obstacles_[o], obstacle_poses_W[o], narrow);
        if (d.status == SignedDistance::Status::kBeyondCutoff || !(d.distance < pair.distance))
          continue;
        pair.computed = true;
        pair.distance = d.distance;
        pair.p_link_W = d.p_A_W;
        pair.p_obstacle_W = d.p_B_W;
        pair.normal_W = d.nhat_BA_W;
        pair.degenerate = d.status == SignedDistance::Status::kDegenerate;
      }
      if (pair.degenerate) ++data.degenerate_total;
      if (pair.computed && pair.distance < nearest.distance) nearest = pair;
    }
  }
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
