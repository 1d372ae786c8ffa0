#include "collision/mesh_simplification.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <vector>

#include "collision/surface_distance.hpp"

namespace nsq::collision {
namespace {

// The largest distance from a vertex of `from` to the surface of `to`.
double vertex_distance(const TriangleMesh& from, const TriangleMesh& to) {
  const SurfaceDistance surface(to);
  double largest = 0.0;
  for (const Eigen::Vector3d& v : from.vertices)
    largest = std::max(largest, surface.distance(v));
  return largest;
}

}  // namespace

SimplifiedMesh simplify_mesh(const TriangleMesh& mesh, const SimplificationOptions& options) {
  SimplifiedMesh result;
  if (static_cast<int>(mesh.triangles.size()) <= options.target_triangles) {
    result.mesh = mesh;
    return result;
  }
  std::vector<float> positions;
  positions.reserve(3 * mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices)
    positions.insert(positions.end(), {static_cast<float>(v.x()), static_cast<float>(v.y()),
                                       static_cast<float>(v.z())});
  std::vector<unsigned> indices;
  indices.reserve(3 * mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles)
    indices.insert(indices.end(), {static_cast<unsigned>(t[0]), static_cast<unsigned>(t[1]),
                                   static_cast<unsigned>(t[2])});
  // meshoptimizer's error is relative to the mesh's extent.
  const float scale =
      meshopt_simplifyScale(positions.data(), mesh.vertices.size(), 3 * sizeof(float));
  std::vector<unsigned> kept(indices.size());
  float relative_error = 0.0f;
  kept.resize(meshopt_simplify(kept.data(), indices.data(), indices.size(), positions.data(),
                               mesh.vertices.size(), 3 * sizeof(float),
                               3 * static_cast<size_t>(options.target_triangles),
                               static_cast<float>(options.max_error / scale), 0, &relative_error));
  // Keep the vertices still used, at their original (double) positions, in first-use order.
  std::vector<int> remap(mesh.vertices.size(), -1);
  TriangleMesh& out = result.mesh;
  out.source = mesh.source + " (simplified)";
  for (size_t i = 0; i + 2 < kept.size(); i += 3) {
    Eigen::Vector3i t;
    for (int k = 0; k < 3; ++k) {
      int& index = remap[kept[i + k]];
      if (index < 0) {
        index = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[kept[i + k]]);
      }
      t[k] = index;
    }
    out.triangles.push_back(t);
  }
  if (out.triangles.size() < 4) {
    throw MeshError(mesh.source + ": simplification left " + std::to_string(out.triangles.size()) +
                    " triangles");
  }
  result.error = std::max(vertex_distance(mesh, out), vertex_distance(out, mesh));
  return result;
}

}  // namespace nsq::collision
