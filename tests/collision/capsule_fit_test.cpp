// collision::fit_capsule: the shipped capsule meshes are recognised with the numbers they were
// generated from (PANDA.md §3.1), and what is not a capsule is not.

#include "collision/capsule_fit.hpp"

#include <gtest/gtest.h>

#include "collision/mesh.hpp"
#include "test_support.hpp"

namespace nsq::collision {
namespace {

TEST(CapsuleFit, RecognisesThePandaCapsules) {
  struct Expected {
    const char* file;
    double radius, length;
  };
  // PANDA.md §3.1 (radius, length between the hemisphere centres), meshes along z, centred.
  const Expected table[] = {{"link0", 0.06, 0.03},    {"link1", 0.06, 0.283},
                            {"link2", 0.06, 0.12},    {"link3", 0.06, 0.15},
                            {"link4", 0.06, 0.12},    {"link5_a", 0.06, 0.10},
                            {"link5_b", 0.025, 0.14}, {"link6", 0.05, 0.08},
                            {"link7_a", 0.04, 0.14},  {"link7_b", 0.03, 0.01}};
  for (const Expected& e : table) {
    SCOPED_TRACE(e.file);
    const TriangleMesh mesh =
        load_mesh(test::source_path(std::string("assets/panda/meshes/") + e.file + ".obj"));
    const std::optional<CapsuleFit> fit = fit_capsule(mesh);
    ASSERT_TRUE(fit.has_value());
    EXPECT_NEAR(fit->radius, e.radius, 1e-8);  // the OBJ files carry 9 digits
    EXPECT_NEAR(fit->length, e.length, 1e-8);
    EXPECT_TRUE(fit->pose.isApprox(Eigen::Isometry3d::Identity(), 1e-9));
    // The tessellation's sag (assets/generate_assets.py: 1.2 mm at most for r = 0.06).
    EXPECT_GT(fit->gap, 0.0);
    EXPECT_LT(fit->gap, 1.2e-3 * e.radius / 0.06);
  }
}

TEST(CapsuleFit, FindsTheAxisAndCentreOfAMovedCapsule) {
  TriangleMesh mesh = load_mesh(test::source_path("assets/panda/meshes/link4.obj"));
  // Turned so that its axis is x, and moved.
  const Eigen::Isometry3d pose = Eigen::Translation3d(0.1, -0.2, 0.3) *
                                 Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY());
  for (Eigen::Vector3d& v : mesh.vertices)
    v = pose * v;
  const std::optional<CapsuleFit> fit = fit_capsule(mesh);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->radius, 0.06, 1e-8);
  EXPECT_NEAR(fit->length, 0.12, 1e-8);
  EXPECT_TRUE(test::CompareMatrices(fit->pose.translation(), pose.translation(), 1e-9));
  EXPECT_GT(std::abs(fit->pose.linear().col(2).dot(Eigen::Vector3d::UnitX())), 1.0 - 1e-12);
}

TEST(CapsuleFit, RefusesWhatIsNoCapsule) {
  for (const char* file : {"box", "cylinder", "rock", "torus", "bracket"}) {
    SCOPED_TRACE(file);
    const TriangleMesh mesh =
        load_mesh(test::source_path(std::string("assets/obstacles/") + file + ".obj"));
    EXPECT_FALSE(fit_capsule(mesh).has_value());
  }
  // One vertex pushed 1 mm out of the surface.
  TriangleMesh bumped = load_mesh(test::source_path("assets/panda/meshes/link4.obj"));
  bumped.vertices[100] *= 1.0 + 1e-3 / bumped.vertices[100].norm();
  EXPECT_FALSE(fit_capsule(bumped).has_value());
  // Vertices on the surface but too few to fill it: the two poles and one ring.
  TriangleMesh sparse = load_mesh(test::source_path("assets/panda/meshes/link4.obj"));
  sparse.vertices.resize(1 + 24);
  sparse.vertices.push_back(Eigen::Vector3d(0, 0, 0.12));
  EXPECT_FALSE(fit_capsule(sparse).has_value());
}

TEST(CapsuleFit, ASphereIsACapsuleOfLengthZero) {
  const TriangleMesh mesh = load_mesh(test::source_path("assets/obstacles/sphere.obj"));
  const std::optional<CapsuleFit> fit = fit_capsule(mesh);
  ASSERT_TRUE(fit.has_value());
  EXPECT_NEAR(fit->length, 0.0, 1e-9);
  EXPECT_GT(fit->radius, 0.0);
}

}  // namespace
}  // namespace nsq::collision
