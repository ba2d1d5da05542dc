// graspd/server/sim/detail/bullet_world.cpp: the shared Bullet world and the object's body.
#include "server/sim/detail/bullet_world.h"

#include "server/sim/detail/contact_materials.h"
#include "server/sim/detail/hand_rig.h"
#include "server/sim/detail/joint_space_solver.h"
#include "server/sim/detail/object_shape.h"
#include "server/sim/detail/solver_info.h"

namespace graspd::sim::detail {
namespace {

btDefaultCollisionConstructionInfo SmallPools() {
  // Bullet's default pools (4096 manifolds and algorithms, megabytes zeroed per world) dwarf a
  // grasp's needs: one object against nine links uses a few dozen; beyond the pool Bullet
  // falls back to the heap.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 64;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  return pools;
}

std::unique_ptr<btMultiBodyConstraintSolver> MakeSolver(const SolverSettings& settings) {
  switch (settings.code) {
    case SolverSettings::Code::kBullet:
      return std::make_unique<btMultiBodyConstraintSolver>();
    case SolverSettings::Code::kGraspdSweeps:
      return std::make_unique<JointSpaceSolver>(JointSpaceSolver::Code::kBulletRows);
    case SolverSettings::Code::kGraspd:
      break;
  }
  return std::make_unique<JointSpaceSolver>(JointSpaceSolver::Code::kGraspd);
}

}  // namespace

BulletWorld::BulletWorld(const SolverSettings& settings)
    : configuration(std::make_unique<btDefaultCollisionConfiguration>(SmallPools())),
      dispatcher(std::make_unique<btCollisionDispatcher>(configuration.get())),
      broadphase(std::make_unique<btDbvtBroadphase>()),
      solver(MakeSolver(settings)),
      world(std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                       solver.get(), configuration.get())) {
  narrow_phases.RegisterOn(dispatcher.get());
  world->setGravity(btVector3(0, 0, 0));
  ApplySolverSettings(settings, world->getSolverInfo());
}

std::unique_ptr<btRigidBody> AddObjectBody(btMultiBodyDynamicsWorld* world, const SimObject& object,
                                           const Eigen::Isometry3d& X_WO, double object_friction) {
  btRigidBody::btRigidBodyConstructionInfo info(object.mass_kg(), nullptr, object.shape().root(),
                                                ToBt(object.inertia_B()));
  const ContactMaterial material = ObjectMaterial(object_friction);
  info.m_friction = material.friction;
  info.m_restitution = 0.0;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = material.spinning_friction;  // the hand's pads twist (trial.h)
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_startWorldTransform = ToBt(Eigen::Isometry3d(X_WO * object.X_OB()));
  auto body = std::make_unique<btRigidBody>(info);
  body->setFlags(body->getFlags() | BT_DISABLE_WORLD_GRAVITY);
  body->setGravity(btVector3(0, 0, 0));
  body->setActivationState(DISABLE_DEACTIVATION);
  body->setUserIndex(kObjectIndex);
  world->addRigidBody(body.get(), kObjectGroup, kHandGroup);
  return body;
}

}  // namespace graspd::sim::detail
