// The assimp mesh loader: the shipped meshes in both formats, scaling, and bad files.

#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "collision/mesh.hpp"
#include "collision/mesh_file.hpp"
#include "test_support.hpp"

namespace nsq::collision {
namespace {

using test::CompareMatrices;
using test::source_path;

std::string error_of(const std::string& path, const MeshLoadOptions& options = {}) {
  try {
    load_mesh(path, options);
  } catch (const MeshError& error) {
    return error.what();
  }
  return "";
}

class TempFile {
 public:
  TempFile(const std::string& name, const std::string& content) {
    path_ = std::filesystem::temp_directory_path() /
            ("nsq_mesh_test_" + std::to_string(::getpid()) + "_" + name);
    std::ofstream(path_, std::ios::binary) << content;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

TEST(MeshLoader, ObjAndStlGiveTheSameBody) {
  for (const std::string name : {"sphere", "box", "cylinder", "rock", "torus", "bracket"}) {
    const TriangleMesh obj = load_mesh(source_path("assets/obstacles/" + name + ".obj"));
    const TriangleMesh stl = load_mesh(source_path("assets/obstacles/" + name + ".stl"));
    EXPECT_EQ(obj.triangles.size(), stl.triangles.size()) << name;
    EXPECT_EQ(obj.dropped_degenerate, 0) << name;
    EXPECT_GT(obj.volume(), 0) << name << " is wound outward";
    EXPECT_NEAR(obj.volume(), stl.volume(), 1e-6 * obj.volume()) << name;
    EXPECT_TRUE(CompareMatrices(obj.min_corner(), stl.min_corner(), 1e-7)) << name;
    EXPECT_TRUE(CompareMatrices(obj.max_corner(), stl.max_corner(), 1e-7)) << name;
  }
}

// assimp stores vertices in single precision: coordinates carry relative errors near 6e-8.
TEST(MeshLoader, BoxHasItsDimensions) {
  const TriangleMesh box = load_mesh(source_path("assets/obstacles/box.obj"));
  EXPECT_EQ(box.vertices.size(), 8u);
  EXPECT_EQ(box.triangles.size(), 12u);
  EXPECT_NEAR(box.volume(), 1e-3, 1e-9);
  EXPECT_TRUE(CompareMatrices(box.max_corner(), Eigen::Vector3d::Constant(0.05), 1e-8));
}

TEST(MeshLoader, ScaleAppliesPerAxis) {
  MeshLoadOptions options;
  options.scale = Eigen::Vector3d(2, 1, 0.5);
  const TriangleMesh box = load_mesh(source_path("assets/obstacles/box.obj"), options);
  EXPECT_NEAR(box.volume(), 1e-3, 1e-9);
  EXPECT_TRUE(CompareMatrices(box.max_corner(), Eigen::Vector3d(0.1, 0.05, 0.025), 1e-8));
}

TEST(MeshLoader, CapsuleMeshesHaveTheirRadius) {
  const TriangleMesh capsule = load_mesh(source_path("assets/panda/meshes/link4.obj"));
  EXPECT_NEAR(capsule.max_corner().x(), 0.06, 1e-8);
  EXPECT_NEAR(capsule.max_corner().z(), 0.06 + 0.06, 1e-8);  // half length + radius
}

TEST(MeshErrors, MissingFileIsNamed) {
  const std::string message = error_of("/no/such/mesh.stl");
  EXPECT_NE(message.find("/no/such/mesh.stl"), std::string::npos) << message;
}

TEST(MeshErrors, EmptyFileIsNamed) {
  TempFile empty("empty.obj", "");
  const std::string message = error_of(empty.path());
  EXPECT_NE(message.find(empty.path()), std::string::npos) << message;
  EXPECT_NE(message.find("empty"), std::string::npos) << message;
}

TEST(MeshErrors, GarbageIsNamed) {
  TempFile garbage("garbage.stl", std::string(300, '\x07'));
  const std::string message = error_of(garbage.path());
  EXPECT_NE(message.find(garbage.path()), std::string::npos) << message;
}

TEST(MeshErrors, LinesAreNotTriangles) {
  TempFile lines("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  const std::string message = error_of(lines.path());
  EXPECT_NE(message.find(lines.path()), std::string::npos) << message;
  EXPECT_FALSE(message.empty());
}

// Issue 15: an exporter's OBJ with 19 line elements among its triangles was refused ("not a
// triangle mesh"); the triangles are the mesh, the lines and the vertices only they use go.
TEST(MeshLoader, LineElementsAmongTrianglesAreDroppedAndCounted) {
  const TriangleMesh plain = load_mesh(source_path("tests/data/panda_hand/meshes/hand_palm.obj"));
  const TriangleMesh mixed =
      load_mesh(source_path("tests/data/panda_hand/meshes/hand_palm_lines.obj"));
  EXPECT_EQ(mixed.dropped_non_triangles, 19);
  EXPECT_EQ(plain.dropped_non_triangles, 0);
  EXPECT_EQ(mixed.triangles.size(), plain.triangles.size());
  EXPECT_EQ(mixed.vertices.size(), plain.vertices.size());
  EXPECT_NEAR(mixed.volume(), plain.volume(), 1e-15);
  EXPECT_TRUE(is_convex(mixed));
  // Lines with vertices of their own: those vertices leave with the lines.
  TempFile extra("extra.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 5 5 5\nv 6 6 6\n"
                 "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nl 5 6\np 5\n");
  const TriangleMesh tetra = load_mesh(extra.path());
  EXPECT_EQ(tetra.vertices.size(), 4u);
  EXPECT_EQ(tetra.dropped_non_triangles, 2);
  EXPECT_TRUE(CompareMatrices(tetra.max_corner(), Eigen::Vector3d(1, 1, 1), 0.0));
}

bool same_bits(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::memcmp(a.vertices.data(), b.vertices.data(), a.vertices.size() * 24) == 0 &&
         std::memcmp(a.triangles.data(), b.triangles.data(), a.triangles.size() * 12) == 0 &&
         a.dropped_non_triangles == b.dropped_non_triangles && a.source == b.source;
}

// The disk cache of read meshes: the second read of a file comes from it (assimp is not run)
// with the same bits as assimp's, the dropped line elements still counted; a damaged cache
// file is ignored and rewritten; another file of the same bytes and kind shares the entry.
TEST(MeshLoader, ReadCacheGivesBitIdenticalMeshes) {
  namespace fs = std::filesystem;
  const fs::path folder =
      fs::temp_directory_path() / ("nsq_mesh_read_cache_" + std::to_string(::getpid()));
  fs::remove_all(folder);
  const std::string file = source_path("tests/data/panda_hand/meshes/hand_palm_lines.obj");
  ::setenv("NSQ_CACHE_DIR", "off", 1);
  const TriangleMesh assimp = read_unscaled_mesh(file, {});
  ::setenv("NSQ_CACHE_DIR", folder.c_str(), 1);
  const TriangleMesh first = read_unscaled_mesh(file, {});  // assimp, then written
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(folder))
    entries.push_back(entry.path());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].filename().string().rfind("mesh-", 0), 0u);
  const TriangleMesh second = read_unscaled_mesh(file, {});  // from the cache file
  EXPECT_EQ(assimp.dropped_non_triangles, 19);
  EXPECT_TRUE(same_bits(assimp, first));
  EXPECT_TRUE(same_bits(assimp, second));
  {
    std::fstream damage(entries[0], std::ios::in | std::ios::out | std::ios::binary);
    damage.seekp(30);
    damage.put('\x7f');
  }
  EXPECT_TRUE(same_bits(assimp, read_unscaled_mesh(file, {})));
  EXPECT_TRUE(same_bits(assimp, read_unscaled_mesh(file, {})));
  // The same bytes under another name: the same entry, the source its own name.
  std::ifstream in(file, std::ios::binary);
  TempFile copy("palm_copy.obj", std::string((std::istreambuf_iterator<char>(in)),
                                             std::istreambuf_iterator<char>()));
  TriangleMesh copied = read_unscaled_mesh(copy.path(), {});
  EXPECT_EQ(copied.source, copy.path());
  copied.source = assimp.source;
  EXPECT_TRUE(same_bits(assimp, copied));
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
  // The triangle limit speaks on a cached read too.
  MeshLoadOptions small;
  small.max_triangles = 10;
  EXPECT_THROW(read_unscaled_mesh(file, small), MeshError);
  ::unsetenv("NSQ_CACHE_DIR");
  fs::remove_all(folder);
}

TEST(MeshErrors, LinesOnlyIsNoTriangleMesh) {
  const std::string message = error_of(source_path("tests/data/panda_hand/meshes/lines_only.obj"));
  EXPECT_NE(message.find("the file holds no triangles, only 19 points or lines"), std::string::npos)
      << message;
}

TEST(MeshErrors, FlatMeshIsDegenerate) {
  TempFile flat("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  const std::string message = error_of(flat.path());
  EXPECT_NE(message.find("degenerate"), std::string::npos) << message;
}

TEST(MeshErrors, ZeroAreaTrianglesOnlyIsDegenerate) {
  TempFile collinear("collinear.obj",
                     "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 0 1\nv 0 0 2\nf 1 2 3\nf 1 4 5\n");
  const std::string message = error_of(collinear.path());
  EXPECT_NE(message.find("degenerate"), std::string::npos) << message;
}

TEST(MeshErrors, NonFiniteVertexIsRejected) {
  TempFile nan("nan.obj",
               "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  const std::string message = error_of(nan.path());
  EXPECT_NE(message.find(nan.path()), std::string::npos) << message;
  EXPECT_FALSE(message.empty());
}

// Found by fuzz_mesh: assimp 5.2's PLY reader looped for ever on a header with no end_header
// line (tests/data/mesh/bad/ply_no_end_header.ply, ply_end_header_glued.ply); the loader now
// refuses it first, whatever the file's extension, and still reads a PLY file whose header ends.
TEST(MeshErrors, PlyHeaderWithoutEndIsRefused) {
  const std::string frozen = source_path("tests/data/mesh/bad/ply_no_end_header.ply");
  const std::string message = error_of(frozen);
  EXPECT_NE(message.find(frozen), std::string::npos) << message;
  EXPECT_NE(message.find("no end_header"), std::string::npos) << message;
  const std::string glued = source_path("tests/data/mesh/bad/ply_end_header_glued.ply");
  EXPECT_NE(error_of(glued).find("no end_header"), std::string::npos) << error_of(glued);
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar int vertex_indices\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  TempFile unnamed("no_end.bin", header + body);
  EXPECT_NE(error_of(unnamed.path()).find("no end_header"), std::string::npos);
  TempFile good("tetra.ply", header + "end_header\n" + body);
  const TriangleMesh tetra = load_mesh(good.path());
  EXPECT_EQ(tetra.triangles.size(), 4u);
  EXPECT_NEAR(tetra.volume(), 1.0 / 6.0, 1e-9);
}

// Found by fuzz_mesh: a PLY face list that trips an internal check of assimp's (ai_assert in its
// triangulation), whose handler aborted the process; the check now throws and the file is
// refused (collision/mesh.cpp replaces the handler). A leak inside assimp's PLY reader on a
// malformed body, also found by fuzz_mesh, is assimp's own (tests/lsan.supp); the file fails.
TEST(MeshErrors, AssimpInternalCheckIsAnError) {
  const std::string frozen = source_path("tests/data/mesh/bad/ply_face_list_assert.ply");
  const std::string message = error_of(frozen);
  EXPECT_NE(message.find(frozen), std::string::npos) << message;
  EXPECT_NE(message.find("assimp's check"), std::string::npos) << message;
  const std::string leak = source_path("tests/data/mesh/bad/ply_binary_in_ascii_body_leak.ply");
  EXPECT_NE(error_of(leak).find(leak), std::string::npos);
}

// Found by fuzz_mesh: a letter in a COLLADA <p> index list made assimp 5.2's reader loop for ever
// (tests/data/mesh/bad/collada_p_letter.dae); COLLADA is refused, by extension or by content.
TEST(MeshErrors, ColladaIsRefused) {
  const std::string frozen = source_path("tests/data/mesh/bad/collada_p_letter.dae");
  const std::string message = error_of(frozen);
  EXPECT_NE(message.find(frozen), std::string::npos) << message;
  EXPECT_NE(message.find("COLLADA files are not read"), std::string::npos) << message;
  std::ifstream in(frozen, std::ios::binary);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TempFile unnamed("collada.bin", content);
  EXPECT_NE(error_of(unnamed.path()).find("COLLADA files are not read"), std::string::npos);
  // A polylist without its <vcount> made the same reader crash (a segmentation fault).
  const std::string crash = source_path("tests/data/mesh/bad/collada_polylist_no_vcount.dae");
  EXPECT_NE(error_of(crash).find("COLLADA files are not read"), std::string::npos);
}

TEST(MeshErrors, OversizedFileIsRefused) {
  MeshLoadOptions options;
  options.max_file_bytes = 100;
  const std::string message = error_of(source_path("assets/obstacles/sphere.stl"), options);
  EXPECT_NE(message.find("limit"), std::string::npos) << message;
}

}  // namespace
}  // namespace nsq::collision
