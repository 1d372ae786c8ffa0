#include "collision/hacd_decomposition.hpp"

#include <HACD/hacdHACD.h>

#include <algorithm>
#include <map>
#include <vector>

namespace nsq::collision {

ConvexDecomposition hacd_decomposition(const TriangleMesh& mesh, const HacdOptions& options) {
  std::vector<HACD::Vec3<HACD::Real>> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices)
    points.emplace_back(v.x(), v.y(), v.z());
  std::vector<HACD::Vec3<long>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    triangles.emplace_back(t[0], t[1], t[2]);

  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetCompacityWeight(options.compacity_weight);
  hacd.SetVolumeWeight(0.0);
  hacd.SetNClusters(static_cast<size_t>(options.min_clusters));
  hacd.SetNVerticesPerCH(1u << 20);  // no vertex limit: the hull must cover the cluster
  hacd.SetAddExtraDistPoints(false);
  hacd.SetAddNeighboursDistPoints(false);
  hacd.SetAddFacesPoints(false);
  // HACD works on data normalised to a bounding-box diagonal of 2 × its scale factor (1000),
  // and its concavity limit is in those units.
  const double diagonal = (mesh.max_corner() - mesh.min_corner()).norm();
  hacd.SetConcavity(options.max_concavity * 2.0 * hacd.GetScaleFactor() / diagonal);
  hacd.NormalizeData();
  if (!hacd.Compute(/*fullCH=*/true, /*exportDistPoints=*/false)) {
    throw DegenerateHullError(mesh.source + ": HACD failed");
  }
  // The clusters' vertices, at their original positions (HACD normalised its copy in place).
  // The clusters' vertices, at their original positions (HACD normalised its copy in place),
  // and each cluster's area-weighted normal.
  const long* partition = hacd.GetPartition();
  std::map<long, std::vector<int>> clusters;
  std::map<long, Eigen::Vector3d> normals;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    std::vector<int>& cluster = clusters[partition[t]];
    cluster.insert(cluster.end(), {f[0], f[1], f[2]});
    const Eigen::Vector3d n = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                                  .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    auto [it, fresh] = normals.emplace(partition[t], n);
    if (!fresh) it->second += n;
  }
  ConvexDecomposition result;
  result.concavity = options.max_concavity;
  for (auto& [id, indices] : clusters) {
    std::sort(indices.begin(), indices.end());
    indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
    std::vector<Eigen::Vector3d> cluster_points;
    for (int i : indices)
      cluster_points.push_back(mesh.vertices[i]);
    try {
      result.parts.push_back(convex_hull(cluster_points));
    } catch (const DegenerateHullError&) {
      // A planar patch spans no volume: it is given a thickness of 10⁻³ of the diagonal
      // towards the inside (against its outward normal), which the concavity bound measures.
      const Eigen::Vector3d inward = -normals[id].normalized() * (1e-3 * diagonal);
      const size_t n = cluster_points.size();
      for (size_t i = 0; i < n; ++i)
        cluster_points.push_back(cluster_points[i] + inward);
      result.parts.push_back(convex_hull(cluster_points));
    }
  }
  return result;
}

}  // namespace nsq::collision
