// nsq_decomposition_compare [--quick]: the plane-cut decomposition against Bullet's HACD on the
// shipped non-convex obstacles and on generated dented spheres. Per mesh and method: parts, the
// certified concavity bound (concavity_bound against the mesh itself), the volume error
// (summed part volumes over the mesh's volume, minus 1: overlaps count twice) and the time.
// Then the whole preparation (prepare_mesh_uncached, simplification included) per mesh.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "collision/concavity_bound.hpp"
#include "collision/convex_decomposition.hpp"
#include "collision/hacd_decomposition.hpp"
#include "collision/mesh_preparation.hpp"
#include "collision/surface_distance.hpp"
#include "dented_sphere.hpp"

namespace {

using namespace nsq::collision;

double seconds_of(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void report(const std::string& name, const TriangleMesh& mesh, const std::string& method,
            const std::vector<ConvexHull>& parts, double seconds) {
  double volume = 0.0;
  for (const ConvexHull& part : parts)
    volume += part.volume();
  const ConcavityBound bound = concavity_bound(parts, SurfaceDistance(mesh));
  std::printf("%-22s %9zu  %-10s %6zu %12.2f %10.2f %11.1f %9.3f\n", name.c_str(),
              mesh.triangles.size(), method.c_str(), parts.size(), bound.bound * 1e3,
              bound.largest * 1e3, 100.0 * (volume / mesh.volume() - 1.0), seconds);
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  struct Named {
    std::string name;
    TriangleMesh mesh;
  };
  std::vector<Named> meshes;
  for (const char* file : {"bracket", "torus"}) {
    meshes.push_back(
        {file, load_mesh(std::string(NSQ_SOURCE_DIR) + "/assets/obstacles/" + file + ".obj")});
  }
  meshes.push_back({"dented_sphere_1k", nsq::test::dented_sphere(36, 15)});
  meshes.push_back({"dented_sphere_2k", nsq::test::dented_sphere(50, 21)});
  std::printf("%-22s %9s  %-10s %6s %12s %10s %11s %9s\n", "mesh", "triangles", "method", "parts",
              "bound [mm]", "found [mm]", "volume [%]", "time [s]");
  const PreparationOptions defaults;
  for (const Named& m : meshes) {
    ConvexDecomposition plane, hacd;
    const double t_plane =
        seconds_of([&] { plane = convex_decomposition(m.mesh, defaults.plane_cut); });
    report(m.name, m.mesh, "plane_cut", plane.parts, t_plane);
    if (!quick || m.mesh.triangles.size() < 1500) {
      const double t_hacd = seconds_of([&] { hacd = hacd_decomposition(m.mesh, defaults.hacd); });
      report(m.name, m.mesh, "hacd", hacd.parts, t_hacd);
    }
  }
  meshes.push_back({"dented_sphere_200k", nsq::test::dented_sphere(500, 201)});
  std::printf("\nwhole preparation (prepare_mesh_uncached, default settings)\n");
  std::printf("%-22s %9s  %-10s %6s %12s %11s %9s\n", "mesh", "triangles", "kind", "parts",
              "bound [mm]", "simpl. [mm]", "time [s]");
  for (const Named& m : meshes) {
    const PreparedMesh p = prepare_mesh_uncached(m.mesh, defaults);
    std::printf("%-22s %9zu  %-10s %6zu %12.2f %11.3f %9.3f\n", m.name.c_str(),
                m.mesh.triangles.size(), p.kind_name().c_str(), p.parts.size(),
                p.concavity_bound * 1e3, p.simplification_error * 1e3, p.seconds);
  }
  return 0;
}
