// graspd/server/sim/detail/joint_constraints.h: Bullet's joint motor and joint limit, with what
// JointSpaceSolver needs to build their rows itself (joint_space_joint_rows.cpp).
//
// Internal to server/sim (includes Bullet). Bullet keeps a motor's drive parameters and every
// constraint's "Jacobians set up" state protected; these subclasses read them and change
// nothing else, so Bullet's own solver treats them as the constraints they derive from.
#pragma once

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {

class JointMotor final : public btMultiBodyJointMotor {
 public:
  using btMultiBodyJointMotor::btMultiBodyJointMotor;

  bool JacobiansReady() const { return m_numDofsFinalized == m_jacSizeBoth; }
  // The joint rate the motor's row asks for, as Bullet 3.24's createConstraintRows computes it:
  // kp erp (q* - q) / h + qdot + kd (qdot* - qdot), clamped to +-rhs clamp.
  btScalar TargetRate(btScalar time_step) const;
};

class JointLimit final : public btMultiBodyJointLimitConstraint {
 public:
  using btMultiBodyJointLimitConstraint::btMultiBodyJointLimitConstraint;

  bool JacobiansReady() const { return m_numDofsFinalized == m_jacSizeBoth; }
};

}  // namespace graspd::sim::detail
