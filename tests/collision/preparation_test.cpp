// Mesh preparation (collision/mesh_preparation.hpp): distances to the prepared parts against
// the exact distance to the triangles, the disk cache's bytes, and concurrent cache writers.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "collision/geometry.hpp"
#include "collision/mesh_preparation.hpp"
#include "collision/surface_distance.hpp"
#include "dented_sphere.hpp"

namespace nsq::collision {
namespace {

namespace fs = std::filesystem;

TriangleMesh shipped(const std::string& name) {
  return load_mesh(std::string(NSQ_SOURCE_DIR) + "/assets/obstacles/" + name + ".obj");
}

// Exact distance from p to the mesh's solid, by brute force over every triangle (no tree).
double brute_force_distance(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d q =
        closest_point_on_triangle(p, mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    best = std::min(best, (q - p).norm());
  }
  return best;
}

PreparationOptions no_disk(PreparationOptions options = {}) {
  options.disk_cache = false;
  return options;
}

// At seeded random poses 0.5–8 cm from the surface, a sphere "link" of radius 4 cm: the distance
// to the prepared obstacle never exceeds the exact one and falls short by at most the bound.
void expect_bounded_distances(const TriangleMesh& mesh, const PreparationOptions& options) {
  const Geometry obstacle(Shape::from_mesh(mesh), {NonConvexMesh::kConvexDecomposition, options});
  const double bound = obstacle.concavity();
  ASSERT_NE(obstacle.preparation(), nullptr);
  const Geometry link(Shape::sphere(0.04));
  const SurfaceDistance surface(mesh);
  const Eigen::Vector3d lo = mesh.min_corner(), hi = mesh.max_corner();
  std::mt19937 rng{42};
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 4000 && checked < 300; ++trial) {
    const Eigen::Vector3d c(lo.x() + (hi.x() - lo.x() + 0.2) * unit(rng) - 0.1,
                            lo.y() + (hi.y() - lo.y() + 0.2) * unit(rng) - 0.1,
                            lo.z() + (hi.z() - lo.z() + 0.2) * unit(rng) - 0.1);
    if (surface.inside(c)) continue;
    const double exact = brute_force_distance(mesh, c) - 0.04;
    if (exact < 0.005 || exact > 0.08) continue;
    Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
    X_WL.translation() = c;
    const SignedDistance d = signed_distance(link, X_WL, obstacle, Eigen::Isometry3d::Identity());
    if (d.distance <= 0) continue;  // inside the parts: the bound speaks of bodies outside
    ++checked;
    EXPECT_LE(d.distance, exact + 1e-9) << mesh.source << " at " << c.transpose();
    EXPECT_GE(d.distance, exact - bound - 1e-9) << mesh.source << " at " << c.transpose();
  }
  EXPECT_GE(checked, 100) << mesh.source;
}

TEST(Preparation, DecomposedDistanceIsBoundedByExactDistanceAndConcavity) {
  expect_bounded_distances(shipped("torus"), no_disk());
  expect_bounded_distances(shipped("bracket"), no_disk());
  expect_bounded_distances(test::dented_sphere(36, 15), no_disk());
}

TEST(Preparation, HacdDistanceIsBoundedByExactDistanceAndConcavity) {
  PreparationOptions options = no_disk();
  options.decomposer = Decomposer::kHacd;
  expect_bounded_distances(shipped("torus"), options);
}

TEST(Preparation, SimplifiedDistanceIsBoundedByExactDistanceAndConcavity) {
  const TriangleMesh mesh = test::dented_sphere(100, 41);  // 8 000 triangles
  const PreparedMesh p = prepare_mesh_uncached(mesh, no_disk());
  EXPECT_TRUE(p.simplified);
  EXPECT_LE(static_cast<int>(p.mesh.triangles.size()),
            PreparationOptions{}.simplification.target_triangles);
  EXPECT_GT(p.simplification_error, 0.0);
  expect_bounded_distances(mesh, no_disk());
}

TEST(Preparation, ConvexMeshIsItsHull) {
  const PreparedMesh p = prepare_mesh_uncached(shipped("sphere"), no_disk());
  EXPECT_EQ(p.kind_name(), "convex");
  ASSERT_EQ(p.parts.size(), 1u);
  EXPECT_LT(p.concavity_bound, 1e-3);
}

bool same_bytes(const PreparedMesh& a, const PreparedMesh& b) {
  if (a.parts.size() != b.parts.size() || a.margins != b.margins ||
      a.mesh.vertices.size() != b.mesh.vertices.size() || a.mesh.triangles != b.mesh.triangles ||
      a.concavity_bound != b.concavity_bound)
    return false;
  const auto same = [](const std::vector<Eigen::Vector3d>& x,
                       const std::vector<Eigen::Vector3d>& y) {
    return x.size() == y.size() &&
           (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof x[0]) == 0);
  };
  if (!same(a.mesh.vertices, b.mesh.vertices)) return false;
  for (size_t i = 0; i < a.parts.size(); ++i) {
    if (!same(a.parts[i].vertices, b.parts[i].vertices) ||
        a.parts[i].triangles != b.parts[i].triangles)
      return false;
  }
  return true;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path folder =
      fs::temp_directory_path() / ("nsq_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

TEST(Preparation, CacheGivesBitIdenticalGeometry) {
  const fs::path folder = fresh_folder("cache");
  ::setenv("NSQ_CACHE_DIR", folder.c_str(), 1);
  const TriangleMesh mesh = test::dented_sphere(30, 13);
  PreparationOptions options;
  options.bound.tolerance = 3.1e-4;  // settings no other test uses: not in this process's memory
  const PreparedMesh computed = prepare_mesh_uncached(mesh, options);
  write_prepared(computed, folder / (computed.key + ".bin"));
  const auto loaded = prepare_mesh(mesh, options);
  EXPECT_EQ(loaded->origin, "disk cache");
  EXPECT_TRUE(same_bytes(computed, *loaded));
  // The memory cache hands out the same object.
  EXPECT_EQ(prepare_mesh(mesh, options).get(), loaded.get());
  // Other settings, other key.
  PreparationOptions other = options;
  other.plane_cut.max_concavity = 4e-3;
  EXPECT_NE(preparation_key(mesh, other), computed.key);
  ::unsetenv("NSQ_CACHE_DIR");
  fs::remove_all(folder);
}

TEST(Preparation, DamagedCacheFileIsIgnored) {
  const fs::path folder = fresh_folder("damaged");
  const PreparedMesh p = prepare_mesh_uncached(shipped("bracket"), no_disk());
  const fs::path file = folder / "x.bin";
  write_prepared(p, file);
  PreparedMesh out;
  EXPECT_TRUE(read_prepared(file, p.key, out));
  EXPECT_FALSE(read_prepared(file, "another key", out));
  fs::resize_file(file, fs::file_size(file) - 3);
  EXPECT_FALSE(read_prepared(file, p.key, out));
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('\x7f');
  }
  EXPECT_FALSE(read_prepared(file, p.key, out));
  fs::remove_all(folder);
}

// Six processes write the same key forty times each while this one reads it: every read
// either fails (not there yet) or gives exactly the written geometry, and no temporary file is
// left behind.
TEST(Preparation, ConcurrentWritersDoNotCorruptTheCache) {
  const fs::path folder = fresh_folder("concurrent");
  const PreparedMesh p = prepare_mesh_uncached(test::dented_sphere(30, 13), no_disk());
  const fs::path file = folder / (p.key + ".bin");
  std::vector<pid_t> children;
  for (int c = 0; c < 6; ++c) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      for (int k = 0; k < 40; ++k)
        write_prepared(p, file);
      ::_exit(0);
    }
    children.push_back(pid);
  }
  // Read while any writer runs.
  int reads = 0, running = static_cast<int>(children.size());
  while (running > 0) {
    PreparedMesh out;
    if (read_prepared(file, p.key, out)) {
      ++reads;
      EXPECT_TRUE(same_bytes(p, out));
    }
    for (pid_t& pid : children) {
      int status = 0;
      if (pid > 0 && ::waitpid(pid, &status, WNOHANG) == pid) {
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        pid = -1;
        --running;
      }
    }
  }
  PreparedMesh out;
  ASSERT_TRUE(read_prepared(file, p.key, out));
  EXPECT_TRUE(same_bytes(p, out));
  int files = 0;
  for (const auto& entry : fs::directory_iterator(folder)) {
    ++files;
    EXPECT_EQ(entry.path(), file);
  }
  EXPECT_EQ(files, 1);
  EXPECT_GT(reads, 0);
  fs::remove_all(folder);
}

TEST(Preparation, ClosestPointOnTriangleMatchesDenseSampling) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0.2, 0), c(0.3, 1, 0.1);
  std::mt19937 rng{7};
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double d = (closest_point_on_triangle(p, a, b, c) - p).norm();
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; i + j <= 200; ++j)
        sampled = std::min(sampled, (a + (b - a) * (i / 200.0) + (c - a) * (j / 200.0) - p).norm());
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GE(d, sampled - 6e-3);  // the grid's spacing
  }
}

TEST(Preparation, TriangleLimitIsNamed) {
  EXPECT_EQ(MeshLoadOptions{}.max_triangles, 1000000);
  const fs::path folder = fresh_folder("limit");
  const std::string file = (folder / "dented.stl").string();
  test::write_binary_stl(test::dented_sphere(20, 9), file);  // 320 triangles
  MeshLoadOptions options;
  options.max_triangles = 300;
  try {
    load_mesh(file, options);
    ADD_FAILURE() << "loaded a mesh over the limit";
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("more than the limit of 300"), std::string::npos)
        << e.what();
  }
  fs::remove_all(folder);
}

}  // namespace
}  // namespace nsq::collision
