// graspd/server/sim/detail/bullet.h: the one include of Bullet, for server/sim's .cpp files.
//
// Bullet comes from Debian's double-precision build (bullet-float64.pc, which defines
// BT_USE_DOUBLE_PRECISION). Its headers reach us as system headers (the imported pkg-config
// target), so graspd's warning flags do not apply to them. Mixing them with the float build
// (bullet.pc) compiles and links but every btScalar has the wrong size: the static_assert
// below refuses that at compile time.
#pragma once

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btConvexHullComputer.h>
#include <LinearMath/btPoolAllocator.h>
#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

#include <Eigen/Geometry>

static_assert(sizeof(btScalar) == sizeof(double),
              "graspd's simulator needs Bullet's double-precision build (bullet-float64)");

namespace graspd::sim::detail {

inline btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
inline Eigen::Vector3d FromBt(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

inline btMatrix3x3 ToBt(const Eigen::Matrix3d& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}
inline Eigen::Matrix3d FromBt(const btMatrix3x3& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c)
      out(r, c) = m[r][c];
  }
  return out;
}

inline btTransform ToBt(const Eigen::Isometry3d& X) {
  return btTransform(ToBt(Eigen::Matrix3d(X.linear())), ToBt(Eigen::Vector3d(X.translation())));
}
inline Eigen::Isometry3d FromBt(const btTransform& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = FromBt(X.getBasis());
  out.translation() = FromBt(X.getOrigin());
  return out;
}

}  // namespace graspd::sim::detail
