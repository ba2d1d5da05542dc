// graspd/server/sim/detail/bullet_world.h: the Bullet world every graspd simulation runs in (a
// trial's and the servo's), and the object's rigid body in it, built alike for both so that
// both see the same contacts, solver and materials.
//
// Internal to server/sim (includes Bullet).
#pragma once

#include <Eigen/Geometry>
#include <memory>

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/narrow_phases.h"
#include "server/sim/sim_object.h"
#include "server/sim/sim_settings.h"

namespace graspd::sim::detail {

// Collision groups: the hand meets the object only (its links never collide with each other).
inline constexpr int kHandGroup = 1 << 6;
inline constexpr int kObjectGroup = 1 << 7;

// A btMultiBodyDynamicsWorld with graspd's narrow phases (narrow_phases.h) and solver settings
// (solver_info.h), no world gravity (the object carries its own), and collision pools sized for
// one object against a hand. Members in construction order; destroy what was added to `world`
// before this.
struct BulletWorld {
  explicit BulletWorld(const SolverSettings& solver);
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  std::unique_ptr<btDefaultCollisionConfiguration> configuration;
  NarrowPhases narrow_phases;  // before the dispatcher they are registered on
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
};

// The object as a rigid body at X_WO with ObjectMaterial(object_friction) (contact_materials.h),
// no restitution, rolling friction or damping, never deactivated, its gravity its own (zero
// until set), user index kObjectIndex; added to `world` in kObjectGroup, meeting kHandGroup.
std::unique_ptr<btRigidBody> AddObjectBody(btMultiBodyDynamicsWorld* world, const SimObject& object,
                                           const Eigen::Isometry3d& X_WO, double object_friction);

}  // namespace graspd::sim::detail
