#include "app/sim/world.hpp"

// Bullet conventions this file relies on (btMultiBody.cpp, btMultiBodyLink.h, Bullet 3.24):
// - Each Bullet link frame sits at the link's centre of mass; its axes must be the principal
//   axes, because the link inertia is a diagonal vector.
// - `rotParentToThis` maps parent-frame coordinates to this link's frame at q = 0, i.e. it is
//   R_parent_this⁻¹ where R_parent_this holds this frame's axes in parent coordinates.
// - Revolute: R_this←parent(q) = Rot(axis, −q)·rotParentToThis, so the child turns by +q about
//   `jointAxis` given in the child (this) frame, as core does.
// - r(q) = thisPivotToThisComOffset + R_this←parent(q)·parentComToThisPivotOffset is the
//   parent COM → this COM vector in this frame; the pivot offset is in the parent frame, the
//   COM offset in this frame. Prismatic adds q·jointAxis (this frame) to r.
// - The base frame of a fixed-base multibody is its world transform (here the model's base
//   frame, identity); links whose parent is −1 use it as their parent "COM" frame.

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btTriangleIndexVertexArray.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "collision/capsule_fit.hpp"

namespace nsq::app {
namespace {

/// Collision margin of hulls, boxes and cylinders, m. Bullet's default (0.04) inflates convex
/// shapes by the margin; with 0 contacts lie on the true surface (GJK/EPA handle it).
constexpr double kShapeMargin = 0.0;
/// A manifold point is reported as a contact when its signed distance is below this, m.
/// Bullet keeps points up to its breaking threshold (a few mm) apart; only interpenetration
/// counts as touching.
constexpr double kContactDistance = 0.0;
/// Bodies without mass get this much so that Bullet's articulated inertia stays invertible.
constexpr double kMinMass = 1e-6;          // kg
constexpr double kMinMoment = 1e-9;        // kg·m², floor of each principal moment
constexpr double kMaxJointVelocity = 1e9;  // rad/s; Bullet clamps at 100 by default
constexpr std::size_t kContactCapacity = 512;

// Collision filter groups: arm colliders meet obstacles only (not each other or the base).
constexpr int kArmGroup = 1 << 6;
constexpr int kObstacleGroup = 1 << 7;
// btCollisionObject::m_userIndex2 tags what a collision object is.
constexpr int kArmTag = 1;
constexpr int kObstacleTag = 2;

btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}

Eigen::Vector3d from_bt(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

btQuaternion to_bt_quaternion(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

btTransform to_bt(const Eigen::Isometry3d& t) {
  return btTransform(to_bt_quaternion(t.linear()), to_bt(t.translation()));
}

/// A body's inertial re-expressed for Bullet: the frame at its COM with principal axes (pose
/// in the body's joint frame), the principal moments and the mass, both floored.
struct PrincipalInertia {
  Eigen::Isometry3d joint_T_com = Eigen::Isometry3d::Identity();
  Eigen::Vector3d moments = Eigen::Vector3d::Zero();
  double mass = 0.0;
};

PrincipalInertia principal_inertia(const core::Inertial& inertial) {
  PrincipalInertia result;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertial.inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);  // a proper rotation
  result.joint_T_com.linear() = axes;
  result.joint_T_com.translation() = inertial.com;
  result.moments = eigen.eigenvalues().cwiseMax(kMinMoment);
  result.mass = std::max(inertial.mass, kMinMass);
  return result;
}

// Bullet's hull of a mesh's vertices, without margin (contacts on the true surface).
std::unique_ptr<btConvexHullShape> hull_shape(const collision::TriangleMesh& mesh) {
  auto hull = std::make_unique<btConvexHullShape>(mesh.vertices.front().data(),
                                                  static_cast<int>(mesh.vertices.size()),
                                                  static_cast<int>(sizeof(Eigen::Vector3d)));
  hull->optimizeConvexHull();
  hull->setMargin(kShapeMargin);
  hull->recalcLocalAabb();
  return hull;
}

/// A link's collision shape and where it sits in the collision element's frame (a capsule
/// found in a mesh need not be centred on the mesh frame's z axis).
struct LinkShape {
  std::unique_ptr<btCollisionShape> shape;
  Eigen::Isometry3d element_T_shape = Eigen::Isometry3d::Identity();
};

LinkShape mesh_shape(const core::CollisionGeometry& geometry, bool capsules) {
  collision::MeshLoadOptions options;
  options.scale = geometry.mesh_scale;
  const collision::TriangleMesh mesh = collision::load_mesh(geometry.mesh_path, options);
  LinkShape result;
  if (capsules) {
    if (const std::optional<collision::CapsuleFit> fit = collision::fit_capsule(mesh)) {
      // btCapsuleShapeZ's height is the distance between the hemisphere centres; its margin
      // is its radius, the surface exact.
      result.shape = std::make_unique<btCapsuleShapeZ>(fit->radius, fit->length);
      result.element_T_shape = fit->pose;
      return result;
    }
  }
  result.shape = hull_shape(mesh);
  return result;
}

LinkShape make_shape(const core::CollisionGeometry& geometry, bool capsules) {
  using Kind = core::CollisionGeometry::Kind;
  LinkShape result;
  switch (geometry.kind) {
    case Kind::kMesh:
      return mesh_shape(geometry, capsules);
    case Kind::kBox:
      result.shape = std::make_unique<btBoxShape>(to_bt(0.5 * geometry.box_size));
      result.shape->setMargin(kShapeMargin);
      break;
    case Kind::kCylinder:
      result.shape = std::make_unique<btCylinderShapeZ>(
          btVector3(geometry.radius, geometry.radius, 0.5 * geometry.length));
      result.shape->setMargin(kShapeMargin);
      break;
    case Kind::kSphere:
      result.shape = std::make_unique<btSphereShape>(geometry.radius);  // margin = its radius
      break;
  }
  return result;
}

// Counts the broadphase pairs Bullet creates (its pair cache calls the "ghost" callback for
// each pair it adds, and only then).
class PairCounter : public btOverlappingPairCallback {
 public:
  btBroadphasePair* addOverlappingPair(btBroadphaseProxy*, btBroadphaseProxy*) override {
    ++created;
    return nullptr;
  }
  void* removeOverlappingPair(btBroadphaseProxy*, btBroadphaseProxy*, btDispatcher*) override {
    return nullptr;
  }
  void removeOverlappingPairsContainingProxy(btBroadphaseProxy*, btDispatcher*) override {}
  long created = 0;
};

// Bullet's default pools hold 4 096 contact manifolds and 4 096 collision algorithms, which
// its constructor allocates and clears: about 25 ms of a short run's start-up (perf, issue
// 18). An arm and its obstacles use tens; beyond the pools Bullet takes memory from the heap.
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 512;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 512;
  return info;
}

// A soft contact's spring and damper describe the surface, not Bullet's manifold: Bullet gives
// every manifold point the full stiffness and damping, so the force on a link doubles, then
// halves, as its contact gains and loses points (a one-tick push of 0.2 rad/s on a joint as a
// second point appears). Before each solve, the penetrating points of one link and one obstacle
// share the pair's stiffness and damping.
class SharedStiffnessWorld : public btMultiBodyDynamicsWorld {
 public:
  using btMultiBodyDynamicsWorld::btMultiBodyDynamicsWorld;
  void solveConstraints(btContactSolverInfo& info) override {
    share_contact_stiffness();
    btMultiBodyDynamicsWorld::solveConstraints(info);
  }

 private:
  void share_contact_stiffness() {
    btDispatcher* dispatcher = getDispatcher();
    const int count = dispatcher->getNumManifolds();
    for (int m = 0; m < count; ++m) {
      btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = manifold->getBody0();
      const btCollisionObject* b = manifold->getBody1();
      const int flag = btCollisionObject::CF_HAS_CONTACT_STIFFNESS_DAMPING;
      if (!(a->getCollisionFlags() & flag) && !(b->getCollisionFlags() & flag)) continue;
      int points = 0;  // penetrating points of this pair, over all its manifolds
      for (int k = 0; k < count; ++k) {
        const btPersistentManifold* other = dispatcher->getManifoldByIndexInternal(k);
        const bool same = (other->getBody0() == a && other->getBody1() == b) ||
                          (other->getBody0() == b && other->getBody1() == a);
        if (!same) continue;
        for (int p = 0; p < other->getNumContacts(); ++p)
          points += other->getContactPoint(p).getDistance() < 0 ? 1 : 0;
      }
      if (points < 2) continue;
      const btScalar stiffness = btManifoldResult::calculateCombinedContactStiffness(a, b);
      const btScalar damping = btManifoldResult::calculateCombinedContactDamping(a, b);
      for (int p = 0; p < manifold->getNumContacts(); ++p) {
        btManifoldPoint& point = manifold->getContactPoint(p);
        if (!(point.m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING)) continue;
        point.m_combinedContactStiffness1 = stiffness / points;
        point.m_combinedContactDamping1 = damping / points;
      }
    }
  }
};

}  // namespace

struct World::Impl {
  /// One kinematic obstacle and the data its shape points into.
  struct Obstacle {
    std::vector<btScalar> vertices;  // x, y, z per vertex (triangle-mesh shapes)
    std::vector<int> indices;        // three per triangle
    std::unique_ptr<btTriangleIndexVertexArray> mesh_interface;
    std::unique_ptr<btCollisionShape> shape;
    std::unique_ptr<btRigidBody> body;
  };
  /// A Bullet link's (or the base's) collider; child_link maps a compound child to its model
  /// link.
  struct Collider {
    std::unique_ptr<btCompoundShape> compound;
    std::unique_ptr<btMultiBodyLinkCollider> object;
    std::vector<int> child_link;
  };

  Impl(const core::Model& m, const WorldOptions& o) : model(m), options(o) {}
  ~Impl();
  void build_multibody();
  void build_colliders();
  void build_joint_limits();
  void update_colliders();
  void collect_contacts();

  const core::Model& model;
  WorldOptions options;
  long steps = 0;

  btDefaultCollisionConfiguration collision_configuration{small_pools()};
  btCollisionDispatcher dispatcher{&collision_configuration};
  PairCounter pair_counter;  // outlives the broadphase that calls it
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> body;
  std::vector<Eigen::Isometry3d> joint_T_com;  // Bullet link frame in the model joint frame
  std::vector<std::unique_ptr<btCollisionShape>> child_shapes;
  std::vector<Collider> colliders;  // slot k: Bullet link k − 1 (slot 0 is the base)
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::vector<std::unique_ptr<Obstacle>> obstacles;
  std::vector<Contact> contacts;
  btAlignedObjectArray<btQuaternion> scratch_rotations;
  btAlignedObjectArray<btVector3> scratch_origins;
};

World::Impl::~Impl() {
  // Bullet's world touches its objects when it is destroyed: remove them first. A constructor
  // that threw (an unusable mesh) leaves some of them unbuilt.
  if (!world) return;
  for (auto& limit : limits)
    world->removeMultiBodyConstraint(limit.get());
  for (auto& obstacle : obstacles)
    world->removeRigidBody(obstacle->body.get());
  for (Collider& collider : colliders) {
    if (collider.object) world->removeCollisionObject(collider.object.get());
  }
  if (body) world->removeMultiBody(body.get());
  world.reset();
}

void World::Impl::build_multibody() {
  const int n = model.nq();
  // Fixed base at the model's base frame; its mass does not enter the dynamics.
  body = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                       /*canSleep=*/false);
  body->setBaseWorldTransform(btTransform::getIdentity());
  joint_T_com.assign(n, Eigen::Isometry3d::Identity());
  for (int i = 0; i < n; ++i) {
    const core::Joint& joint = model.joints[i];
    const PrincipalInertia inertia = principal_inertia(joint.body);
    joint_T_com[i] = inertia.joint_T_com;
    const Eigen::Isometry3d parent_T_joint =
        (joint.parent >= 0 ? joint_T_com[joint.parent].inverse() : Eigen::Isometry3d::Identity()) *
        joint.placement;
    const Eigen::Matrix3d& com_axes = inertia.joint_T_com.linear();
    // This link's axes in parent-link coordinates at q = 0, inverted for rotParentToThis.
    const Eigen::Matrix3d parent_R_this = parent_T_joint.linear() * com_axes;
    const btQuaternion rot_parent_to_this = to_bt_quaternion(parent_R_this.transpose());
    const btVector3 axis = to_bt(com_axes.transpose() * joint.axis);
    const btVector3 parent_com_to_pivot = to_bt(parent_T_joint.translation());
    const btVector3 pivot_to_com = to_bt(com_axes.transpose() * joint.body.com);
    if (joint.type == core::JointType::kPrismatic) {
      body->setupPrismatic(i, inertia.mass, to_bt(inertia.moments), joint.parent,
                           rot_parent_to_this, axis, parent_com_to_pivot, pivot_to_com,
                           /*disableParentCollision=*/true);
    } else {
      body->setupRevolute(i, inertia.mass, to_bt(inertia.moments), joint.parent, rot_parent_to_this,
                          axis, parent_com_to_pivot, pivot_to_com,
                          /*disableParentCollision=*/true);
    }
  }
  body->finalizeMultiDof();
  // Bullet's defaults that would make it disagree with core's model.
  body->setLinearDamping(0.0);
  body->setAngularDamping(0.0);
  body->setUseGyroTerm(true);
  body->setMaxCoordinateVelocity(kMaxJointVelocity);
  body->setCanSleep(false);
  body->setHasSelfCollision(false);
  world->addMultiBody(body.get());
}

void World::Impl::build_colliders() {
  const int n = model.nq();
  colliders.resize(n + 1);
  for (Collider& collider : colliders)
    collider.compound = std::make_unique<btCompoundShape>();
  // Every collision element of every model link goes into its Bullet link's compound,
  // placed relative to that link's COM frame.
  for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
    const core::Link& link = model.links[l];
    const Eigen::Isometry3d com_T_joint =
        link.joint >= 0 ? joint_T_com[link.joint].inverse() : Eigen::Isometry3d::Identity();
    Collider& collider = colliders[link.joint + 1];
    for (const core::CollisionGeometry& geometry : link.collisions) {
      LinkShape shape = make_shape(geometry, options.capsule_links);
      child_shapes.push_back(std::move(shape.shape));
      collider.compound->addChildShape(
          to_bt(com_T_joint * link.placement * geometry.origin * shape.element_T_shape),
          child_shapes.back().get());
      collider.child_link.push_back(l);
    }
  }
  // Links without geometry still get an (empty) collider: Bullet finds a joint-limit
  // constraint's island through its link's collider.
  for (int k = 0; k <= n; ++k) {
    Collider& collider = colliders[k];
    collider.object = std::make_unique<btMultiBodyLinkCollider>(body.get(), k - 1);
    collider.object->setCollisionShape(collider.compound.get());
    collider.object->setUserIndex(k);
    collider.object->setUserIndex2(kArmTag);
    collider.object->forceActivationState(DISABLE_DEACTIVATION);
    const int mask = collider.child_link.empty() ? 0 : kObstacleGroup;
    world->addCollisionObject(collider.object.get(), kArmGroup, mask);
    if (k == 0) {
      body->setBaseCollider(collider.object.get());
    } else {
      body->getLink(k - 1).m_collider = collider.object.get();
    }
  }
}

void World::Impl::build_joint_limits() {
  if (!options.joint_limits) return;
  for (int i = 0; i < model.nq(); ++i) {
    const core::Joint& joint = model.joints[i];
    if (joint.type == core::JointType::kContinuous) continue;
    if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper) || joint.lower >= joint.upper) {
      continue;
    }
    limits.push_back(
        std::make_unique<btMultiBodyJointLimitConstraint>(body.get(), i, joint.lower, joint.upper));
    world->addMultiBodyConstraint(limits.back().get());
  }
}

void World::Impl::update_colliders() {
  body->updateCollisionObjectWorldTransforms(scratch_rotations, scratch_origins);
}

void World::Impl::collect_contacts() {
  contacts.clear();
  const int manifold_count = dispatcher.getNumManifolds();
  for (int m = 0; m < manifold_count; ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool link_is_a = a->getUserIndex2() == kArmTag && b->getUserIndex2() == kObstacleTag;
    const bool link_is_b = b->getUserIndex2() == kArmTag && a->getUserIndex2() == kObstacleTag;
    if (!link_is_a && !link_is_b) continue;
    const Collider& collider = colliders[(link_is_a ? a : b)->getUserIndex()];
    const int obstacle = (link_is_a ? b : a)->getUserIndex();
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& point = manifold->getContactPoint(p);
      if (point.getDistance() >= kContactDistance) continue;
      // For a compound, the point's shape index is the child shape's index.
      const int child = link_is_a ? point.m_index0 : point.m_index1;
      const bool valid_child = child >= 0 && child < static_cast<int>(collider.child_link.size());
      Contact contact;
      contact.link = collider.child_link[valid_child ? child : 0];
      contact.obstacle = obstacle;
      contact.depth = -point.getDistance();
      // m_normalWorldOnB points from B towards A.
      const Eigen::Vector3d normal_b = from_bt(point.m_normalWorldOnB);
      contact.p_link =
          from_bt(link_is_a ? point.getPositionWorldOnA() : point.getPositionWorldOnB());
      contact.p_obstacle =
          from_bt(link_is_a ? point.getPositionWorldOnB() : point.getPositionWorldOnA());
      contact.normal = link_is_a ? normal_b : Eigen::Vector3d(-normal_b);
      contacts.push_back(contact);
    }
  }
}

World::World(const core::Model& model, const WorldOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {
  Impl& s = *impl_;
  if (!(options.time_step > 0.0)) {
    throw std::invalid_argument("WorldOptions::time_step must be positive, got " +
                                std::to_string(options.time_step));
  }
  s.broadphase.getOverlappingPairCache()->setInternalGhostPairCallback(&s.pair_counter);
  s.world = std::make_unique<SharedStiffnessWorld>(&s.dispatcher, &s.broadphase, &s.solver,
                                                   &s.collision_configuration);
  s.world->setGravity(to_bt(options.gravity));
  // Bounds of sleeping objects (static obstacles) are not recomputed every step.
  s.world->setForceUpdateAllAabbs(false);
  s.build_multibody();
  s.build_colliders();
  s.build_joint_limits();
  s.contacts.reserve(kContactCapacity);
  const int n = model.nq();
  s.scratch_rotations.resize(n + 1);
  s.scratch_origins.resize(n + 1);
  s.update_colliders();
}

World::~World() = default;

int World::add_obstacle(const collision::TriangleMesh& mesh, const Eigen::Isometry3d& pose,
                        bool convex, bool moves) {
  Impl& s = *impl_;
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw collision::MeshError("obstacle mesh '" + mesh.source + "' has no triangles");
  }
  auto obstacle = std::make_unique<Impl::Obstacle>();
  if (convex) {
    obstacle->shape = hull_shape(mesh);
  } else {
    obstacle->vertices.reserve(3 * mesh.vertices.size());
    for (const Eigen::Vector3d& v : mesh.vertices) {
      obstacle->vertices.insert(obstacle->vertices.end(), {v.x(), v.y(), v.z()});
    }
    obstacle->indices.reserve(3 * mesh.triangles.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      obstacle->indices.insert(obstacle->indices.end(), {t.x(), t.y(), t.z()});
    }
    obstacle->mesh_interface = std::make_unique<btTriangleIndexVertexArray>(
        static_cast<int>(mesh.triangles.size()), obstacle->indices.data(),
        static_cast<int>(3 * sizeof(int)), static_cast<int>(mesh.vertices.size()),
        obstacle->vertices.data(), static_cast<int>(3 * sizeof(btScalar)));
    auto triangles = std::make_unique<btBvhTriangleMeshShape>(obstacle->mesh_interface.get(),
                                                              /*useQuantizedAabbCompression=*/true);
    triangles->setMargin(kShapeMargin);
    obstacle->shape = std::move(triangles);
  }
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, obstacle->shape.get());
  obstacle->body = std::make_unique<btRigidBody>(info);
  btRigidBody& body = *obstacle->body;
  // A moving obstacle is kinematic: Bullet derives its velocity from the pose change. A static
  // one stays static and asleep, so that a step neither computes its velocity nor updates its
  // bounds (the world updates only active objects' bounds); the arm, always active, still
  // collides with it.
  if (moves) {
    body.setCollisionFlags((body.getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                           btCollisionObject::CF_KINEMATIC_OBJECT);
    body.forceActivationState(DISABLE_DEACTIVATION);
  }
  if (s.options.contact_stiffness > 0) {
    body.setContactStiffnessAndDamping(s.options.contact_stiffness, s.options.contact_damping);
  }
  body.setWorldTransform(to_bt(pose));
  body.setInterpolationWorldTransform(body.getWorldTransform());
  const int index = static_cast<int>(s.obstacles.size());
  body.setUserIndex(index);
  body.setUserIndex2(kObstacleTag);
  s.world->addRigidBody(&body, kObstacleGroup, kArmGroup);
  if (!moves) body.setActivationState(ISLAND_SLEEPING);  // its bounds, set here, stay
  s.obstacles.push_back(std::move(obstacle));
  return index;
}

void World::set_obstacle_pose(int obstacle, const Eigen::Isometry3d& pose) {
  assert(obstacle >= 0 && obstacle < obstacle_count());
  // Only the world transform: the interpolation transform still holds the previous step's
  // pose, so Bullet's saveKinematicState gives the obstacle its velocity for contacts.
  btRigidBody& body = *impl_->obstacles[obstacle]->body;
  body.setWorldTransform(to_bt(pose));
  if (body.isStaticObject()) {
    // A step leaves a static body's bounds alone.
    body.setInterpolationWorldTransform(body.getWorldTransform());
    impl_->world->updateSingleAabb(&body);
  }
}

int World::obstacle_count() const {
  return static_cast<int>(impl_->obstacles.size());
}

void World::set_state(const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& v) {
  Impl& s = *impl_;
  assert(q.size() == s.model.nq() && v.size() == s.model.nq());
  for (int i = 0; i < s.model.nq(); ++i) {
    s.body->setJointPos(i, q[i]);
    s.body->setJointVel(i, v[i]);
  }
  s.update_colliders();
}

void World::read_state(Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v) const {
  const Impl& s = *impl_;
  assert(q.size() == s.model.nq() && v.size() == s.model.nq());
  for (int i = 0; i < s.model.nq(); ++i) {
    q[i] = s.body->getJointPos(i);
    v[i] = s.body->getJointVel(i);
  }
}

void World::step(const Eigen::Ref<const Eigen::VectorXd>& tau) {
  Impl& s = *impl_;
  assert(tau.size() == s.model.nq());
  // Bullet 3.24 clears joint torques after its velocity update (TorquesDoNotAccumulateAcross-
  // Steps passes without this line); clearing here as well keeps each step's torque exactly
  // `tau` whatever else touched the body.
  s.body->clearForcesAndTorques();
  for (int i = 0; i < s.model.nq(); ++i) {
    double torque = tau[i];
    // Viscous joint damping, evaluated at the velocity the step starts from.
    if (s.options.joint_damping) torque -= s.model.joints[i].damping * s.body->getJointVel(i);
    s.body->addJointTorque(i, torque);
  }
  // maxSubSteps = 0: exactly one step of time_step, no interpolation.
  s.world->stepSimulation(s.options.time_step, 0, s.options.time_step);
  ++s.steps;
  s.collect_contacts();
}

const std::vector<Contact>& World::contacts() const {
  return impl_->contacts;
}

long World::pairs_created() const {
  return impl_->pair_counter.created;
}

double World::time() const {
  return static_cast<double>(impl_->steps) * impl_->options.time_step;
}

const WorldOptions& World::options() const {
  return impl_->options;
}

}  // namespace nsq::app
