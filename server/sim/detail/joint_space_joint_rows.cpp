// graspd/server/sim/detail/joint_space_joint_rows.cpp: JointSpaceSolver's joint rows (motors and
// limits) and their warm start.
//
// Why. Bullet sets up each row of a joint motor or limit (btMultiBodyConstraint::
// fillMultiBodyConstraint) with two articulated-body passes, one for the row's Jacobian on its
// body A and one on its body B. For these constraints both are the same multibody, and the
// Jacobians are +1 or -1 at the joint on one side and all zero on the other. A squeeze has about
// 8 such rows per step (sim_bench: 6.0 motor and 2.2 limit rows), 16 passes. With the body's
// inverse joint-space mass matrix H^-1 (found once per body per solve, joint_space_contacts.cpp),
// the response to +-e_k is +-(column k), and to zero is zero, with no pass at all. That is exact,
// not up to rounding: the pass is linear in the Jacobian with no other input, and rounding to
// nearest is symmetric in sign, so it gives column k's bits for e_k and their negation for -e_k.
// Everything else follows Bullet 3.24's btMultiBodyJointMotor::createConstraintRows,
// btMultiBodyJointLimitConstraint::createConstraintRows, fillMultiBodyConstraint and the warm
// start at the end of btMultiBodyConstraintSolver::convertContacts, in the same order, so the
// rows are bit-identical to Bullet's (tests/sim/trial_robustness_test.cpp, which runs whole
// trials through both). Compiled with -ffp-contract=off for that (CMakeLists.txt).
//
// Which constraints. JointMotor and JointLimit (joint_constraints.h) on one revolute link of a
// multibody on the fast path (a static or kinematic base, at most kMaxFastDofs joints). Gears,
// plain Bullet constraints and other bodies go to Bullet's own createConstraintRows.
#include <algorithm>

#include "server/sim/detail/joint_constraints.h"
#include "server/sim/detail/joint_space_solver.h"

namespace graspd::sim::detail {

btScalar JointMotor::TargetRate(btScalar time_step) const {
  const btScalar position = m_bodyA->getJointPosMultiDof(m_linkA)[0];
  const btScalar velocity = m_bodyA->getJointVelMultiDof(m_linkA)[0];
  const btScalar stabilisation = m_erp * (m_desiredPosition - position) / time_step;
  const btScalar rate = m_kp * stabilisation + velocity + m_kd * (m_desiredVelocity - velocity);
  return std::clamp(rate, -m_rhsClamp, m_rhsClamp);
}

namespace {

// The body a joint constraint's rows can be built for here, or null.
btMultiBody* FastJointBody(btMultiBodyConstraint& c, int max_dofs) {
  btMultiBody* body = c.getMultiBodyA();
  if (body == nullptr || c.getMultiBodyB() != body || !body->isBaseStaticOrKinematic() ||
      body->getNumLinks() > max_dofs || c.getLinkA() < 0) {
    return nullptr;
  }
  for (int i = 0; i < body->getNumLinks(); ++i) {
    if (body->getLink(i).m_jointType != btMultibodyLink::eRevolute) return nullptr;
  }
  return body;
}

// The revolute joint's axis in world (Bullet: the link's cached rotation applied to its top axis).
btVector3 JointAxisInWorld(const btMultiBody& body, int link) {
  const btMultibodyLink& l = body.getLink(link);
  return quatRotate(l.m_cachedWorldTransform.getRotation(), l.m_axes[0].m_topVec);
}

}  // namespace

void JointSpaceSolver::FillJointSide(btMultiBody* body, const btScalar* jacobian,
                                     const btScalar* h_inv, int& velocity_index,
                                     int& jacobian_index) {
  const int n = body->getNumDofs();
  const int entries = n + 6;
  AllocateRowSide(body, velocity_index, jacobian_index);
  btScalar* jac = &m_data.m_jacobians[jacobian_index];
  btScalar* response = &m_data.m_deltaVelocitiesUnitImpulse[jacobian_index];
  for (int i = 0; i < entries; ++i)
    jac[i] = jacobian[i];
  // Exact for these Jacobians, fused multiply-adds or not: each term is h * 0 or h * +-1.
  ApplyInverseMass(h_inv, n, jacobian, response);
}

btScalar JointSpaceSolver::FillJointRow(btMultiBodySolverConstraint& row, btMultiBodyConstraint& c,
                                        int row_index, btScalar lower, btScalar upper,
                                        btScalar desired_velocity,
                                        const btContactSolverInfo& info) {
  btMultiBody* body = c.getMultiBodyA();
  const btScalar* h_inv = InverseMass(body);
  row.m_multiBodyA = body;
  row.m_multiBodyB = body;
  row.m_linkA = c.getLinkA();
  row.m_linkB = c.getLinkB();
  FillJointSide(body, c.jacobianA(row_index), h_inv, row.m_deltaVelAindex, row.m_jacAindex);
  FillJointSide(body, c.jacobianB(row_index), h_inv, row.m_deltaVelBindex, row.m_jacBindex);
  // Bullet's lever arms for a joint row: the zero point crossed with the zero normal.
  row.m_relpos1CrossNormal.setZero();
  row.m_contactNormal1.setZero();
  row.m_relpos2CrossNormal.setZero();
  row.m_contactNormal2.setZero();

  const int entries = body->getNumDofs() + 6;
  const btScalar* jac_a = &m_data.m_jacobians[row.m_jacAindex];
  const btScalar* jac_b = &m_data.m_jacobians[row.m_jacBindex];
  const btScalar* response_a = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  const btScalar* response_b = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacBindex];
  btScalar denominator_a = 0.0, denominator_b = 0.0;
  for (int i = 0; i < entries; ++i)
    denominator_a += jac_a[i] * response_a[i];
  for (int i = 0; i < entries; ++i)
    denominator_b += jac_b[i] * response_b[i];
  const btScalar d = denominator_a + denominator_b;
  row.m_jacDiagABInv = d > SIMD_EPSILON ? btScalar(1.0) / d : btScalar(0.0);

  const btScalar* velocity = body->getVelocityVector();
  btScalar relative_velocity = 0.0;
  for (int i = 0; i < entries; ++i)
    relative_velocity += velocity[i] * jac_a[i];
  for (int i = 0; i < entries; ++i)
    relative_velocity += velocity[i] * jac_b[i];
  row.m_friction = 0.0;
  row.m_appliedImpulse = 0.0;
  row.m_appliedPushImpulse = 0.0;

  // Bullet's right-hand side for a joint row: no position error, damping 1.
  const btScalar positional_error = -btScalar(0.0) * info.m_erp / info.m_timeStep;
  const btScalar velocity_error = (desired_velocity - relative_velocity) * btScalar(1.0);
  row.m_rhs = positional_error * row.m_jacDiagABInv + velocity_error * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0.0;
  row.m_cfm = 0.0;
  row.m_lowerLimit = lower;
  row.m_upperLimit = upper;
  return relative_velocity;
}

bool JointSpaceSolver::CreateJointRows(btMultiBodyConstraint& c, const btContactSolverInfo& info) {
  btMultiBody* body = FastJointBody(c, kMaxFastDofs);
  if (body == nullptr) return false;
  if (auto* motor = dynamic_cast<JointMotor*>(&c)) {
    if (!motor->JacobiansReady()) return false;  // Bullet's code sets them up
    if (motor->getMaxAppliedImpulse() == 0.0) return true;
    const btScalar max_impulse = motor->getMaxAppliedImpulse();
    btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints.expandNonInitializing();
    FillJointRow(row, c, 0, -max_impulse, max_impulse, motor->TargetRate(info.m_timeStep), info);
    row.m_orgConstraint = &c;
    row.m_orgDofIndex = 0;
    const btVector3 axis = JointAxisInWorld(*body, c.getLinkA());
    row.m_relpos1CrossNormal = axis;
    row.m_relpos2CrossNormal = -axis;
    return true;
  }
  auto* limit = dynamic_cast<JointLimit*>(&c);
  if (limit == nullptr || !limit->JacobiansReady()) return false;
  // Row 0 is the lower bound, row 1 the upper; a row exists while its joint is at or past it.
  const btScalar position = body->getJointPos(c.getLinkA());
  limit->setPosition(0, position - limit->getLowerBound());
  limit->setPosition(1, limit->getUpperBound() - position);
  for (int r = 0; r < 2; ++r) {
    const btScalar penetration = limit->getPosition(r);
    if (penetration > 0) continue;
    btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints.expandNonInitializing();
    row.m_orgConstraint = &c;
    row.m_orgDofIndex = r;
    const btScalar relative_velocity =
        FillJointRow(row, c, r, 0.0, limit->getMaxAppliedImpulse(), 0.0, info);
    const btVector3 axis = btScalar(r != 0 ? -1.0 : 1.0) * JointAxisInWorld(*body, c.getLinkA());
    row.m_relpos1CrossNormal = axis;
    row.m_relpos2CrossNormal = -axis;
    // Bullet's limit rows replace the right-hand side: the penetration pushed out at erp.
    const bool combined =
        !info.m_splitImpulse || penetration > info.m_splitImpulsePenetrationThreshold;
    const btScalar erp = combined ? info.m_erp : info.m_erp2;
    const btScalar positional_impulse = -penetration * erp / info.m_timeStep * row.m_jacDiagABInv;
    const btScalar velocity_impulse = -relative_velocity * row.m_jacDiagABInv;
    row.m_rhs = combined ? positional_impulse + velocity_impulse : velocity_impulse;
    row.m_rhsPenetration = combined ? 0.0 : positional_impulse;
  }
  return true;
}

void JointSpaceSolver::ConvertJointRows(const btContactSolverInfo& info) {
  for (int i = 0; i < m_tmpNumMultiBodyConstraints; ++i) {
    btMultiBodyConstraint* c = m_tmpMultiBodyConstraints[i];
    m_data.m_solverBodyPool = &m_tmpSolverBodyPool;
    m_data.m_fixedBodyId = m_fixedBodyId;
    if (!CreateJointRows(*c, info)) {
      c->createConstraintRows(m_multiBodyNonContactConstraints, m_data, info);
    }
  }
  // Bullet's warm start of the joint rows: the factor times each row's last impulse, applied.
  const bool warm = (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) != 0;
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[i];
    if (!warm) {
      row.m_appliedImpulse = 0.0;
      continue;
    }
    row.m_appliedImpulse = row.m_orgConstraint->getAppliedImpulse(row.m_orgDofIndex) *
                           info.m_articulatedWarmstartingFactor;
    if (row.m_appliedImpulse == 0.0) continue;
    if (row.m_multiBodyA != nullptr) {
      WarmStartSide(row.m_multiBodyA, row.m_jacAindex, row.m_deltaVelAindex, row.m_appliedImpulse);
    }
    if (row.m_multiBodyB != nullptr) {
      WarmStartSide(row.m_multiBodyB, row.m_jacBindex, row.m_deltaVelBindex, row.m_appliedImpulse);
    }
  }
}

}  // namespace graspd::sim::detail
