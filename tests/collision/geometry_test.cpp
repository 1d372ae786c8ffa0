// Signed distance between two bodies: analytic primitives, penetration, tessellated meshes
// against their primitives, the concavity of non-convex obstacles, rotated and scaled meshes,
// and the fcl::distance reference path (with its argument-swap quirk for BVHs).

#include "collision/geometry.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "dented_sphere.hpp"
#include "test_support.hpp"

namespace nsq::collision {
namespace {

using test::CompareMatrices;
using test::source_path;

constexpr double kExact = 1e-6;  // m, the tolerance for analytic cases

Eigen::Isometry3d random_pose(std::mt19937& rng, double extent) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  pose.translation() = extent * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return pose;
}

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Geometry mesh_geometry(const std::string& relative, double scale = 1.0,
                       const GeometryOptions& options = {}) {
  MeshLoadOptions load;
  load.scale = Eigen::Vector3d::Constant(scale);
  return Geometry(Shape::from_mesh(load_mesh(source_path(relative), load)), options);
}

// Closest point of an axis-aligned box (half extents h, centred at the origin) to p.
Eigen::Vector3d box_closest(const Eigen::Vector3d& h, const Eigen::Vector3d& p) {
  return p.cwiseMax(-h).cwiseMin(h);
}

// Distance from p to the segment z ∈ [−half, half] and the closest point on it.
Eigen::Vector3d segment_closest(double half, const Eigen::Vector3d& p) {
  return Eigen::Vector3d(0, 0, std::clamp(p.z(), -half, half));
}

void expect_consistent(const SignedDistance& d) {
  ASSERT_EQ(d.status, SignedDistance::Status::kComputed);
  EXPECT_NEAR(d.nhat_BA_W.norm(), 1.0, 1e-12);
  if (std::abs(d.distance) > 1e-9) {
    EXPECT_TRUE(CompareMatrices(d.p_A_W - d.p_B_W, d.distance * d.nhat_BA_W, 1e-9));
  }
}

TEST(SignedDistance, SphereSphereIsAnalytic) {
  std::mt19937 rng{42};
  const Geometry a(Shape::sphere(0.05)), b(Shape::sphere(0.03));
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d X_WA = random_pose(rng, 0.3), X_WB = random_pose(rng, 0.3);
    const Eigen::Vector3d ca = X_WA.translation(), cb = X_WB.translation();
    const Eigen::Vector3d u = (ca - cb).normalized();
    const SignedDistance d = signed_distance(a, X_WA, b, X_WB);
    expect_consistent(d);
    EXPECT_NEAR(d.distance, (ca - cb).norm() - 0.08, kExact);
    EXPECT_TRUE(CompareMatrices(d.p_A_W, ca - 0.05 * u, kExact));
    EXPECT_TRUE(CompareMatrices(d.p_B_W, cb + 0.03 * u, kExact));
    EXPECT_TRUE(CompareMatrices(d.nhat_BA_W, u, kExact));
  }
}

TEST(SignedDistance, SphereBoxIsAnalytic) {
  std::mt19937 rng{7};
  const Eigen::Vector3d size(0.1, 0.2, 0.3);
  const Geometry sphere(Shape::sphere(0.04)), box(Shape::box(size));
  int separated = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.2);
    Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d c_B = 0.25 * random_unit(rng) * (1.0 + trial % 3);  // box frame
    const Eigen::Vector3d q_B = box_closest(0.5 * size, c_B);
    if ((c_B - q_B).norm() < 1e-3) continue;  // centre inside: covered by the penetration tests
    X_WA.translation() = X_WB * c_B;
    const Eigen::Vector3d u = X_WB.linear() * (c_B - q_B).normalized();
    const SignedDistance d = signed_distance(sphere, X_WA, box, X_WB);
    expect_consistent(d);
    EXPECT_NEAR(d.distance, (c_B - q_B).norm() - 0.04, kExact);
    EXPECT_TRUE(CompareMatrices(d.p_B_W, X_WB * q_B, kExact));
    EXPECT_TRUE(CompareMatrices(d.p_A_W, X_WA.translation() - 0.04 * u, kExact));
    separated += d.distance > 0;
  }
  EXPECT_GT(separated, 50);
}

// Where the distance grows from a capsule's end point along its axis, that end point is the
// capsule's closest point, so the answer is the sphere–box one at the end point.
TEST(SignedDistance, CapsuleBoxIsAnalytic) {
  std::mt19937 rng{3};
  const Eigen::Vector3d size(0.1, 0.1, 0.2);
  const double radius = 0.03, length = 0.12;
  const Geometry capsule(Shape::capsule(radius, length)), box(Shape::box(size));
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 60; ++trial) {
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.2);
    const Eigen::Vector3d end_B = 0.2 * random_unit(rng);
    const Eigen::Vector3d q_B = box_closest(0.5 * size, end_B);
    const Eigen::Vector3d gap = end_B - q_B;
    if (gap.norm() < 0.04) continue;
    const Eigen::Vector3d axis_B = random_unit(rng);  // from the end point into the capsule
    if (axis_B.dot(gap.normalized()) < 0.2) continue;
    // Capsule frame: z along the axis, the end point at z = −length/2.
    Eigen::Isometry3d X_BA = Eigen::Isometry3d::Identity();
    X_BA.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis_B).toRotationMatrix();
    X_BA.translation() = end_B + 0.5 * length * axis_B;
    const Eigen::Isometry3d X_WA = X_WB * X_BA;
    const SignedDistance d = signed_distance(capsule, X_WA, box, X_WB);
    expect_consistent(d);
    const Eigen::Vector3d u = X_WB.linear() * gap.normalized();
    EXPECT_NEAR(d.distance, gap.norm() - radius, kExact);
    EXPECT_TRUE(CompareMatrices(d.p_B_W, X_WB * q_B, kExact));
    EXPECT_TRUE(CompareMatrices(d.p_A_W, X_WB * end_B - radius * u, kExact));
    ++checked;
  }
  EXPECT_EQ(checked, 60);
}

TEST(SignedDistance, NegativeWhenPenetrating) {
  const Eigen::Vector3d size(0.2, 0.2, 0.2);
  const Geometry sphere(Shape::sphere(0.05)), box(Shape::box(size));
  std::mt19937 rng{5};
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.3);
    // Shallow: the centre 2 cm outside the +x face (the radius overlaps 3 cm).
    Eigen::Isometry3d X_WA = X_WB * Eigen::Translation3d(0.12, 0.01, -0.02);
    const Eigen::Vector3d face_normal = X_WB.linear().col(0);
    SignedDistance d = signed_distance(sphere, X_WA, box, X_WB);
    expect_consistent(d);
    EXPECT_NEAR(d.distance, -0.03, kExact);
    EXPECT_TRUE(CompareMatrices(d.nhat_BA_W, face_normal, kExact));
    EXPECT_TRUE(CompareMatrices(d.p_B_W, X_WB * Eigen::Vector3d(0.1, 0.01, -0.02), kExact));
    // Deep: the centre 3 cm inside the +x face (EPA on the sphere's centre).
    X_WA = X_WB * Eigen::Translation3d(0.07, 0.01, -0.02);
    d = signed_distance(sphere, X_WA, box, X_WB);
    expect_consistent(d);
    EXPECT_NEAR(d.distance, -0.08, kExact);
    EXPECT_TRUE(CompareMatrices(d.nhat_BA_W, face_normal, kExact));
    EXPECT_TRUE(CompareMatrices(d.p_A_W, X_WA.translation() - 0.05 * face_normal, kExact));
  }
}

// Translating A by the penetration depth along the normal brings the bodies to touching.
TEST(SignedDistance, PenetrationNormalSeparatesMeshes) {
  const Geometry link = mesh_geometry("assets/panda/meshes/link4.obj");
  const Geometry rock = mesh_geometry("assets/obstacles/rock.obj");
  std::mt19937 rng{9};
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.1);
    Eigen::Isometry3d X_WA = random_pose(rng, 0.0);
    X_WA.translation() = X_WB.translation() + 0.07 * random_unit(rng);
    const SignedDistance d = signed_distance(link, X_WA, rock, X_WB);
    if (d.distance >= -1e-3) continue;
    ++checked;
    expect_consistent(d);
    Eigen::Isometry3d moved = X_WA;
    moved.translation() += (-d.distance) * d.nhat_BA_W;
    const SignedDistance after = signed_distance(link, moved, rock, X_WB);
    EXPECT_NEAR(after.distance, 0.0, 1e-6) << "depth " << d.distance;
    moved.translation() += 1e-4 * d.nhat_BA_W;
    EXPECT_GT(signed_distance(link, moved, rock, X_WB).distance, 0.0);
  }
  EXPECT_GT(checked, 10);
}

// assets/panda/meshes/link4.obj is PANDA.md's link-4 capsule (r 0.06, length 0.12) with its
// vertices on the surface and a sag of at most ~1.2 mm between them.
TEST(SignedDistance, TessellatedCapsuleMatchesItsPrimitive) {
  const double kTessellation = 1.2e-3;
  const Geometry mesh = mesh_geometry("assets/panda/meshes/link4.obj");
  const Geometry capsule(Shape::capsule(0.06, 0.12));
  const Geometry box(Shape::box(Eigen::Vector3d(0.08, 0.05, 0.1)));
  const Geometry sphere = mesh_geometry("assets/obstacles/sphere.obj");
  std::mt19937 rng{11};
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Isometry3d X_WA = random_pose(rng, 0.05);
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.3);
    const Geometry& other = trial % 2 ? box : sphere;
    const SignedDistance exact = signed_distance(capsule, X_WA, other, X_WB);
    const SignedDistance d = signed_distance(mesh, X_WA, other, X_WB);
    expect_consistent(d);
    // Inscribed: never nearer than the capsule, at most the sag farther.
    EXPECT_GE(d.distance, exact.distance - 1e-9);
    EXPECT_LE(d.distance, exact.distance + kTessellation);
    const Eigen::Vector3d p_A = X_WA.inverse() * d.p_A_W;
    EXPECT_NEAR((p_A - segment_closest(0.06, p_A)).norm(), 0.06, kTessellation);
  }
}

// The bracket's bounding-box centre lies in its concavity: outside the solid, inside the hull.
// The decomposition cuts it exactly into its two arms (boxes), so distances there are exact.
TEST(SignedDistance, PointInTheBracketsConcavityIsOutside) {
  const Geometry bracket = mesh_geometry("assets/obstacles/bracket.obj");
  EXPECT_FALSE(bracket.convex());
  EXPECT_EQ(bracket.part_count(), 2);
  // The two arms: x ∈ [−.06, .06] × z ∈ [−.06, −.03] and x ∈ [−.06, −.03] × z ∈ [−.06, .06].
  const Eigen::Vector3d h1(0.06, 0.03, 0.015), c1(0, 0, -0.045);
  const Eigen::Vector3d h2(0.015, 0.03, 0.06), c2(-0.045, 0, 0);
  const double r = 0.01;
  const Geometry probe(Shape::sphere(r));
  std::mt19937 rng{13};
  std::uniform_real_distribution<double> in_concavity(-0.005, 0.05);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.2);
    const Eigen::Vector3d p_B =
        trial == 0
            ? Eigen::Vector3d(0.01, 0, 0)
            : Eigen::Vector3d(in_concavity(rng), 0.02 * in_concavity(rng), in_concavity(rng));
    const Eigen::Vector3d q1 = c1 + box_closest(h1, p_B - c1), q2 = c2 + box_closest(h2, p_B - c2);
    const Eigen::Vector3d q = (p_B - q1).norm() < (p_B - q2).norm() ? q1 : q2;
    const double expected = (p_B - q).norm() - r;
    Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
    X_WA.translation() = X_WB * p_B;
    const SignedDistance d = signed_distance(probe, X_WA, bracket, X_WB);
    expect_consistent(d);
    EXPECT_GT(d.distance, 0.0);
    EXPECT_NEAR(d.distance, expected, kExact) << p_B.transpose();
    if (std::abs((p_B - q1).norm() - (p_B - q2).norm()) > 1e-4) {
      EXPECT_TRUE(CompareMatrices(d.p_B_W, X_WB * q, kExact));
    }
  }
}

TEST(SignedDistance, TorusHoleIsOutside) {
  const Geometry torus = mesh_geometry("assets/obstacles/torus.obj");
  EXPECT_FALSE(torus.convex());
  // The certified bound of the default preparation (plane-cut parts within 2 mm, README).
  EXPECT_LE(torus.concavity(), 5e-3);
  const Geometry probe(Shape::sphere(0.01));
  // The tube's inner surface is 0.08 − 0.025 from the axis (0.3 mm less between the 32
  // rings); the parts' hulls may reach up to the concavity into the hole.
  const double expected = 0.08 - 0.025 - 0.01;
  for (const double z : {0.0, 0.01, -0.015}) {
    Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
    X_WA.translation() = Eigen::Vector3d(0.003, -0.002, z);
    const SignedDistance d = signed_distance(probe, X_WA, torus, Eigen::Isometry3d::Identity());
    expect_consistent(d);
    EXPECT_GT(d.distance, 0.03);
    EXPECT_NEAR(d.distance, expected - 0.003 * (z == 0.0), torus.concavity() + 4e-3);
  }
}

TEST(SignedDistance, RotatedAndScaledObstacle) {
  const double scale = 2.0;  // box.obj is a 0.1 m cube: 0.2 m scaled
  const Geometry box = mesh_geometry("assets/obstacles/box.obj", scale);
  const Geometry sphere(Shape::sphere(0.03));
  std::mt19937 rng{17};
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Isometry3d X_WB = random_pose(rng, 0.5);
    const Eigen::Vector3d c_B = 0.3 * random_unit(rng);
    const Eigen::Vector3d q_B = box_closest(Eigen::Vector3d::Constant(0.1), c_B);
    Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
    X_WA.translation() = X_WB * c_B;
    const SignedDistance d = signed_distance(sphere, X_WA, box, X_WB);
    expect_consistent(d);
    // assimp's single-precision vertices: ~1e-8 m.
    EXPECT_NEAR(d.distance, (c_B - q_B).norm() - 0.03, 1e-7);
    EXPECT_TRUE(CompareMatrices(d.p_B_W, X_WB * q_B, 1e-7));
  }
}

TEST(SignedDistance, AgreesWithTheFclDistanceReferencePath) {
  const Geometry link = mesh_geometry("assets/panda/meshes/link4.obj");
  const Geometry others[] = {mesh_geometry("assets/obstacles/rock.obj"),
                             mesh_geometry("assets/obstacles/sphere.obj"),
                             Geometry(Shape::box(Eigen::Vector3d(0.1, 0.05, 0.2))),
                             mesh_geometry("assets/obstacles/bracket.obj")};
  DistanceOptions reference;
  reference.use_fcl_distance = true;
  std::mt19937 rng{19};
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Isometry3d X_WA = random_pose(rng, 0.05);
    Eigen::Isometry3d X_WB = random_pose(rng, 0.0);
    X_WB.translation() = 0.25 * random_unit(rng);
    const Geometry& other = others[trial % 4];
    const SignedDistance fast = signed_distance(link, X_WA, other, X_WB);
    const SignedDistance fcl = signed_distance(link, X_WA, other, X_WB, reference);
    ASSERT_GT(fast.distance, 0.0);
    EXPECT_NEAR(fast.distance, fcl.distance, 1e-9);
    EXPECT_TRUE(CompareMatrices(fast.nhat_BA_W, fcl.nhat_BA_W, 1e-5));
  }
}

// The pruned search over part pairs (bounds in B's frame, then projections on the best
// normal or on GJK's proof of a pair beyond the cutoff) gives the distance that evaluating
// every part pair gives, bit for bit: pairs are left out only when proven unable to beat the
// best. Decomposed obstacles of 2 to 40 parts, a decomposed body as A (the torus against the
// dented sphere: more part pairs than the sorted path takes), penetration, with and without a
// cutoff.
TEST(SignedDistance, PrunedPartSearchEqualsEveryPartPair) {
  TriangleMesh dented = test::dented_sphere(50, 21);  // 2 000 triangles, as in scene_bench
  for (Eigen::Vector3d& v : dented.vertices)
    v *= 0.5;
  const Geometry dented_parts(Shape::from_mesh(dented));
  const Geometry torus = mesh_geometry("assets/obstacles/torus.obj");
  const Geometry bracket = mesh_geometry("assets/obstacles/bracket.obj");
  const Geometry link = mesh_geometry("assets/panda/meshes/link4.obj");
  const Geometry capsule(Shape::capsule(0.04, 0.1));
  ASSERT_GT(dented_parts.part_count(), 8);
  ASSERT_GT(torus.part_count() * dented_parts.part_count(), 512);
  const std::pair<const Geometry*, const Geometry*> cases[] = {
      {&link, &dented_parts}, {&capsule, &dented_parts}, {&link, &torus},
      {&link, &bracket},      {&torus, &dented_parts},   {&dented_parts, &link}};
  std::mt19937 rng{22};
  std::uniform_real_distribution<double> reach(0.0, 0.25);
  int computed = 0, beyond = 0, penetrating = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const auto [a, b] = cases[trial % 6];
    const Eigen::Isometry3d X_WA = random_pose(rng, 0.02);
    Eigen::Isometry3d X_WB = random_pose(rng, 0.0);
    X_WB.translation() = reach(rng) * random_unit(rng);
    DistanceOptions pruned;
    pruned.cutoff = trial % 3 == 0 ? 0.05 : std::numeric_limits<double>::infinity();
    DistanceOptions every = pruned;
    every.every_part_pair = true;
    const SignedDistance p = signed_distance(*a, X_WA, *b, X_WB, pruned);
    const SignedDistance e = signed_distance(*a, X_WA, *b, X_WB, every);
    ASSERT_EQ(p.status, e.status) << "trial " << trial;
    if (p.status == SignedDistance::Status::kBeyondCutoff) {
      ++beyond;
      continue;
    }
    EXPECT_EQ(p.distance, e.distance) << "trial " << trial;
    EXPECT_TRUE(CompareMatrices(p.p_A_W, e.p_A_W, 1e-9)) << "trial " << trial;
    ++computed;
    penetrating += p.distance < 0;
  }
  EXPECT_GT(computed, 300);
  EXPECT_GT(beyond, 20);
  EXPECT_GT(penetrating, 20);
}

// Regression: FCL 0.7 evaluates a (shape, BVH) pair as (BVH, shape) and returns the nearest
// points in that order, i.e. swapped.
TEST(SignedDistance, BvhWitnessPointsAreNotSwapped) {
  GeometryOptions bvh;
  bvh.non_convex = NonConvexMesh::kBvh;
  const Geometry bracket = mesh_geometry("assets/obstacles/bracket.obj", 1.0, bvh);
  const Geometry decomposed = mesh_geometry("assets/obstacles/bracket.obj");
  const Geometry link = mesh_geometry("assets/panda/meshes/link4.obj");
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.15, 0.02, 0.03);  // vertical arm's face at x = 0.09
  const SignedDistance a = signed_distance(link, Eigen::Isometry3d::Identity(), bracket, X_WB);
  const SignedDistance b = signed_distance(bracket, X_WB, link, Eigen::Isometry3d::Identity());
  const SignedDistance c = signed_distance(link, Eigen::Isometry3d::Identity(), decomposed, X_WB);
  EXPECT_NEAR(a.distance, 0.03, 1e-6);
  EXPECT_NEAR(a.p_A_W.x(), 0.06, 1e-6);  // on the capsule
  EXPECT_NEAR(a.p_B_W.x(), 0.09, 1e-6);  // on the bracket
  EXPECT_NEAR(b.p_A_W.x(), 0.09, 1e-6);
  EXPECT_NEAR(b.p_B_W.x(), 0.06, 1e-6);
  EXPECT_TRUE(CompareMatrices(a.nhat_BA_W, -Eigen::Vector3d::UnitX(), 1e-9));
  EXPECT_NEAR(c.distance, a.distance, 1e-9);
}

// Regression: FCL 0.7's libccd distance stops at a vertex when a support point is as far from
// the origin as the current closest point (FCL issue #508: unit boxes 3 m apart along y gave
// 3.162 m). Symmetric placements are common (an obstacle straight ahead of the robot).
TEST(SignedDistance, SymmetricPlacementsAreExact) {
  const Geometry box(Shape::box(Eigen::Vector3d::Ones()));
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  X_WA.translation() = Eigen::Vector3d(0, 4, 0);
  SignedDistance d = signed_distance(box, X_WA, box, Eigen::Isometry3d::Identity());
  expect_consistent(d);
  EXPECT_NEAR(d.distance, 3.0, kExact);
  EXPECT_TRUE(CompareMatrices(d.nhat_BA_W, Eigen::Vector3d::UnitY(), kExact));
  const Geometry point(Shape::sphere(0.05)), cube(Shape::box(Eigen::Vector3d::Constant(0.1)));
  X_WA.translation() = Eigen::Vector3d(1, 0, 0);
  d = signed_distance(point, X_WA, cube, Eigen::Isometry3d::Identity());
  EXPECT_NEAR(d.distance, 0.9, kExact);
  EXPECT_TRUE(CompareMatrices(d.p_B_W, Eigen::Vector3d(0.05, 0, 0), kExact));
  const Geometry link = mesh_geometry("assets/panda/meshes/link4.obj");
  d = signed_distance(link, Eigen::Isometry3d::Identity(), cube, X_WA);
  EXPECT_NEAR(d.distance, 1.0 - 0.05 - 0.06, 1e-7);
}

TEST(SignedDistance, BeyondTheCutoffIsNotComputed) {
  const Geometry a(Shape::sphere(0.05)), b(Shape::box(Eigen::Vector3d::Constant(0.1)));
  Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  X_WA.translation().x() = 1.0;
  DistanceOptions options;
  options.cutoff = 0.5;
  const SignedDistance d = signed_distance(a, X_WA, b, Eigen::Isometry3d::Identity(), options);
  EXPECT_EQ(d.status, SignedDistance::Status::kBeyondCutoff);
  EXPECT_TRUE(std::isinf(d.distance));
  EXPECT_LE(distance_lower_bound(a, X_WA, b, Eigen::Isometry3d::Identity()), 1.0 - 0.1);
  options.cutoff = 1.0;
  EXPECT_NEAR(signed_distance(a, X_WA, b, Eigen::Isometry3d::Identity(), options).distance,
              1.0 - 0.05 - 0.05, kExact);
}

TEST(Geometry, DescribesItself) {
  EXPECT_TRUE(Geometry(Shape::cylinder(0.04, 0.15)).convex());
  const Geometry sphere = mesh_geometry("assets/obstacles/sphere.obj");
  EXPECT_TRUE(sphere.convex());
  EXPECT_EQ(sphere.part_count(), 1);
  EXPECT_NE(sphere.description().find("642"), std::string::npos) << sphere.description();
  EXPECT_TRUE(CompareMatrices(sphere.bounds().max(), Eigen::Vector3d::Constant(0.05), 1e-7));
  EXPECT_THROW(Geometry(Shape::sphere(0.0)), std::invalid_argument);
  EXPECT_THROW(Geometry(Shape::box(Eigen::Vector3d(0.1, -1, 0.1))), std::invalid_argument);
}

}  // namespace
}  // namespace nsq::collision
