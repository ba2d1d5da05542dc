// graspd/server/sim/detail/joint_space_contacts.cpp: JointSpaceSolver's contact rows.
//
// Why. Bullet sets up every multibody contact row with an articulated-body pass
// (btMultiBody::calcAccelerationDeltasMultiDof) that turns the row's Jacobian J into the joint
// velocity change per unit impulse: four passes per contact point (normal, two lateral
// directions, torsion), about 40 per step in a squeeze, the largest single cost of a trial.
// For a multibody whose base impulses do not move (graspd's fingers on a kinematic palm) that
// pass is a linear map of J's joint entries alone: the inverse joint-space mass matrix H^-1. Here
// H^-1 is found once per body per solve (n passes with unit forces, n = 2-3 joints) and each row's
// response is H^-1 J. The Jacobians come from one walk down the link's chain per contact point
// (FindColumns) rather than one per row. Everything else follows Bullet 3.24's
// btMultiBodyConstraintSolver (convertMultiBodyContact, setupMultiBodyContactConstraint,
// setupMultiBodyTorsionalFrictionConstraint): the same rows in the same order with the same
// right-hand sides, limits, friction directions and articulated warm start, so the sweeps
// (joint_space_solver.cpp) see what they would see with Bullet's rows up to rounding
// (tests/sim/trial_robustness_test.cpp compares whole trials with Bullet's).
//
// Manifolds outside that case (two multibodies, a moving base, more than 6 joints, per-contact
// ERP/CFM/stiffness, rolling friction, friction anchors, cached friction directions) go to
// Bullet's own code.
#include <algorithm>
#include <array>

#include "server/sim/detail/joint_space_solver.h"

namespace graspd::sim::detail {
namespace {

bool HasPerContactSettings(const btManifoldPoint& cp) {
  return (cp.m_contactPointFlags &
          (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP |
           BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING | BT_CONTACT_FLAG_FRICTION_ANCHOR)) != 0;
}

}  // namespace

// One side of a contact being set up: the multibody link or the rigid body it belongs to, with
// Bullet's signs (side A sees the normal, side B its opposite).
struct JointSpaceSolver::ContactSide {
  btMultiBody* body = nullptr;  // a multibody link, or
  int link = -1;
  int solver_body_id = -1;       // a solver body (rigid or fixed)
  btRigidBody* rigid = nullptr;  // null when fixed
  const btVector3* point = nullptr;
  double sign = 1.0;
  // For a multibody side, per joint: the point's world velocity (linear) and the link's world
  // angular velocity (angular) per unit joint rate, on the point's chain (in_chain).
  struct Columns {
    std::array<btVector3, kMaxFastDofs> linear, angular;
    std::array<bool, kMaxFastDofs> in_chain{};
  } columns;
};

// The columns of a point on a link, found in one walk down its chain (Bullet's
// fillConstraintJacobianMultiDof walks it again for each of the point's four rows): each joint's
// axis a and the point's offset p from the link's centre of mass in the link's frame give its
// velocity column a x p + b (b: the axis's bottom part) and angular column a, turned to world.
void JointSpaceSolver::FindColumns(ContactSide& side) {
  const btMultiBody& body = *side.body;
  std::array<int, kMaxFastDofs> chain{};
  int depth = 0;
  for (int l = side.link; l != -1; l = body.getLink(l).m_parent)
    chain[static_cast<std::size_t>(depth++)] = l;
  side.columns.in_chain.fill(false);
  btMatrix3x3 world_to_link(body.getWorldToBaseRot());
  btVector3 p_local = world_to_link * (*side.point - body.getBasePos());
  for (int d = depth - 1; d >= 0; --d) {
    const btMultibodyLink& link = body.getLink(chain[static_cast<std::size_t>(d)]);
    const btMatrix3x3 parent_to_link(link.m_cachedRotParentToThis);
    world_to_link = parent_to_link * world_to_link;
    p_local = parent_to_link * p_local - link.m_cachedRVector;
    const auto dof = static_cast<std::size_t>(link.m_dofOffset);
    const btVector3& axis = link.getAxisTop(0);
    // v * M is M^T v: from the link's frame back to world.
    side.columns.linear[dof] = (axis.cross(p_local) + link.getAxisBottom(0)) * world_to_link;
    side.columns.angular[dof] = axis * world_to_link;
    side.columns.in_chain[dof] = true;
  }
}

const btScalar* JointSpaceSolver::InverseMass(btMultiBody* body) {
  for (const BodyResponse& r : responses_) {
    if (r.body == body) return r.h_inv.data();
  }
  BodyResponse r;
  r.body = body;
  const int n = body->getNumDofs();
  // Each unit joint force's response is a column of H^-1 (the base entries stay 0).
  btAlignedObjectArray<btScalar>& force = unit_force_;
  btAlignedObjectArray<btScalar>& out = unit_response_;
  force.resize(n + 6);
  out.resize(n + 6);
  for (int i = 0; i < n + 6; ++i)
    force[i] = 0.0;
  for (int i = 0; i < n; ++i) {
    force[6 + i] = 1.0;
    body->calcAccelerationDeltasMultiDof(&force[0], &out[0], m_data.scratch_r, m_data.scratch_v);
    force[6 + i] = 0.0;
    for (int k = 0; k < n; ++k)
      r.h_inv[static_cast<std::size_t>(k * n + i)] = out[6 + k];
  }
  responses_.push_back(r);
  return responses_.back().h_inv.data();
}

bool JointSpaceSolver::FastPathApplies(const btPersistentManifold& manifold,
                                       const btContactSolverInfo& info) const {
  if ((info.m_solverMode & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING) != 0) return false;
  const auto* fa = btMultiBodyLinkCollider::upcast(manifold.getBody0());
  const auto* fb = btMultiBodyLinkCollider::upcast(manifold.getBody1());
  if ((fa == nullptr) == (fb == nullptr)) return false;  // one multibody side, exactly
  const btMultiBody& body = *(fa != nullptr ? fa : fb)->m_multiBody;
  // Revolute links only (one dof each, the kind FindColumns covers), at most kMaxFastDofs.
  if (!body.isBaseStaticOrKinematic() || body.getNumLinks() > kMaxFastDofs) return false;
  for (int i = 0; i < body.getNumLinks(); ++i) {
    if (body.getLink(i).m_jointType != btMultibodyLink::eRevolute) return false;
  }
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    const btManifoldPoint& cp = manifold.getContactPoint(j);
    if (HasPerContactSettings(cp) || cp.m_combinedRollingFriction > 0.0) return false;
  }
  return true;
}

// Bullet's velocity slot for the body (one per solve) and room for a row's Jacobian and response.
void JointSpaceSolver::AllocateRowSide(btMultiBody* body, int& velocity_index,
                                       int& jacobian_index) {
  const int ndof = body->getNumDofs() + 6;
  velocity_index = body->getCompanionId();
  if (velocity_index < 0) {
    velocity_index = m_data.m_deltaVelocities.size();
    body->setCompanionId(velocity_index);
    m_data.m_deltaVelocities.resize(m_data.m_deltaVelocities.size() + ndof);
  }
  jacobian_index = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(m_data.m_jacobians.size() + ndof);
  m_data.m_deltaVelocitiesUnitImpulse.resize(m_data.m_deltaVelocitiesUnitImpulse.size() + ndof);
}

void JointSpaceSolver::FillRowSide(const ContactSide& side, const btVector3& direction,
                                   bool angular, int jacobian_index) {
  // Bullet's layout: the base's angular then linear entries, then one per joint.
  btScalar* jacobian = &m_data.m_jacobians[jacobian_index];
  const btVector3 zero(0, 0, 0);
  const btVector3& n_linear = angular ? zero : direction;
  const btVector3& n_angular = angular ? direction : zero;
  const btVector3 base_angular =
      (*side.point - side.body->getBasePos()).cross(n_linear) + n_angular;
  for (int i = 0; i < 3; ++i) {
    jacobian[i] = base_angular[i];
    jacobian[3 + i] = n_linear[i];
  }
  const int n = side.body->getNumDofs();
  for (int i = 0; i < n; ++i) {
    const auto dof = static_cast<std::size_t>(i);
    jacobian[6 + i] = !side.columns.in_chain[dof] ? btScalar(0)
                      : angular                   ? n_angular.dot(side.columns.angular[dof])
                                                  : n_linear.dot(side.columns.linear[dof]);
  }
  ApplyInverseMass(InverseMass(side.body), n, jacobian,
                   &m_data.m_deltaVelocitiesUnitImpulse[jacobian_index]);
}

void JointSpaceSolver::ApplyInverseMass(const btScalar* h_inv, int n, const btScalar* jacobian,
                                        btScalar* response) {
  for (int i = 0; i < 6; ++i)
    response[i] = 0.0;
  for (int k = 0; k < n; ++k) {
    btScalar v = 0.0;
    for (int i = 0; i < n; ++i)
      v += h_inv[k * n + i] * jacobian[6 + i];
    response[6 + k] = v;
  }
}

btScalar JointSpaceSolver::SetUpSide(btMultiBodySolverConstraint& row, const ContactSide& side,
                                     const btVector3& direction, bool angular,
                                     btScalar& relative_velocity, const btContactSolverInfo& info) {
  const bool is_a = side.sign > 0.0;
  const btVector3 along = side.sign * direction;  // this side's normal (Bullet: n for A, -n for B)
  btVector3 r;                                    // from the body's origin to the contact point
  if (side.body != nullptr) {
    r = *side.point - (side.link < 0
                           ? side.body->getBasePos()
                           : side.body->getLink(side.link).m_cachedWorldTransform.getOrigin());
    int& velocity_index = is_a ? row.m_deltaVelAindex : row.m_deltaVelBindex;
    int& jacobian_index = is_a ? row.m_jacAindex : row.m_jacBindex;
    AllocateRowSide(side.body, velocity_index, jacobian_index);
    FillRowSide(side, along, angular, jacobian_index);
  } else if (side.rigid != nullptr) {
    r = *side.point - m_tmpSolverBodyPool[side.solver_body_id].getWorldTransform().getOrigin();
  }
  const btVector3 lever = angular ? along : r.cross(along);
  (is_a ? row.m_contactNormal1 : row.m_contactNormal2) = angular ? btVector3(0, 0, 0) : along;
  (is_a ? row.m_relpos1CrossNormal : row.m_relpos2CrossNormal) = lever;

  btScalar denominator = 0.0;
  if (side.body != nullptr) {
    const int jacobian_index = is_a ? row.m_jacAindex : row.m_jacBindex;
    const btScalar* j = &m_data.m_jacobians[jacobian_index];
    const btScalar* response = &m_data.m_deltaVelocitiesUnitImpulse[jacobian_index];
    const btScalar* v = side.body->getVelocityVector();
    for (int i = 0; i < side.body->getNumDofs() + 6; ++i) {
      denominator += j[i] * response[i];
      relative_velocity += v[i] * j[i];
    }
  } else {
    btVector3& angular_component = is_a ? row.m_angularComponentA : row.m_angularComponentB;
    angular_component = side.rigid != nullptr ? side.rigid->getInvInertiaTensorWorld() * lever *
                                                    side.rigid->getAngularFactor()
                                              : btVector3(0, 0, 0);
    if (side.rigid != nullptr && angular) {
      // Bullet's torsional rows: no angular factor in the denominator, the solver body's
      // velocities for the relative velocity.
      const btSolverBody& sb = m_tmpSolverBodyPool[side.solver_body_id];
      denominator = (side.rigid->getInvInertiaTensorWorld() * lever).dot(lever);
      relative_velocity += lever.dot(sb.m_angularVelocity);  // the row has no linear part
    } else if (side.rigid != nullptr) {
      const btRigidBody& rb = *side.rigid;
      denominator = rb.getInvMass() + along.dot(angular_component.cross(r));
      relative_velocity +=
          (rb.getVelocityInLocalPoint(r) +
           (rb.getTotalTorque() * rb.getInvInertiaTensorWorld() * info.m_timeStep).cross(r) +
           rb.getTotalForce() * rb.getInvMass() * info.m_timeStep)
              .dot(along);
    }
  }
  return denominator;
}

void JointSpaceSolver::SetUpContactRow(btMultiBodySolverConstraint& row, const ContactSide& a,
                                       const ContactSide& b, const btVector3& direction,
                                       btManifoldPoint& cp, bool is_friction,
                                       const btContactSolverInfo& info) {
  const btScalar relaxation = info.m_sor;
  const btScalar cfm =
      (is_friction ? info.m_frictionCFM : info.m_globalCfm) * (btScalar(1) / info.m_timeStep);
  const btScalar erp = is_friction ? info.m_frictionERP : info.m_erp2;
  btScalar relative_velocity = 0.0;
  const btScalar d0 = SetUpSide(row, a, direction, false, relative_velocity, info);
  const btScalar d1 = SetUpSide(row, b, direction, false, relative_velocity, info);
  const btScalar d = d0 + d1 + cfm;
  row.m_jacDiagABInv = d > SIMD_EPSILON ? relaxation / d : btScalar(0);  // 0: a redundant row
  row.m_friction = cp.m_combinedFriction;

  btScalar restitution = 0.0;
  if (!is_friction) {
    restitution =
        std::max(btScalar(0), restitutionCurve(relative_velocity, cp.m_combinedRestitution,
                                               info.m_restitutionVelocityThreshold));
  }
  // A normal row closes a gap in one step and pushes out a penetration by erp per step; a
  // lateral row has no position error (no friction anchors here).
  const btScalar distance = is_friction ? btScalar(0) : cp.getDistance() + info.m_linearSlop;
  btScalar position_error = 0.0;
  btScalar velocity_error = restitution - relative_velocity;
  if (!is_friction && distance > 0.0) {
    velocity_error -= distance / info.m_timeStep;
  } else {
    position_error = -distance * erp / info.m_timeStep;
  }
  row.m_rhs = position_error * row.m_jacDiagABInv + velocity_error * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0.0;
  row.m_lowerLimit = is_friction ? -row.m_friction : btScalar(0);
  row.m_upperLimit = is_friction ? row.m_friction : btScalar(1e10f);
  row.m_cfm = cfm * row.m_jacDiagABInv;

  row.m_appliedPushImpulse = 0.0;
  if ((info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) == 0) {
    row.m_appliedImpulse = 0.0;
    return;
  }
  // Bullet's articulated warm start: last step's normal impulse, scaled by how this step's
  // right-hand side compares with last step's when the two are within a factor of two.
  row.m_appliedImpulse = 0.0;
  if (!is_friction && std::fabs(cp.m_prevRHS) > 1e-5 && cp.m_prevRHS < 2 * row.m_rhs &&
      row.m_rhs < 2 * cp.m_prevRHS) {
    row.m_appliedImpulse = std::max(btScalar(0), cp.m_appliedImpulse / cp.m_prevRHS * row.m_rhs *
                                                     info.m_articulatedWarmstartingFactor);
  }
  const btScalar impulse = row.m_appliedImpulse;
  if (impulse == 0.0) return;
  for (const ContactSide* side : {&a, &b}) {
    const bool is_a = side == &a;
    if (side->body != nullptr) {
      WarmStartSide(side->body, is_a ? row.m_jacAindex : row.m_jacBindex,
                    is_a ? row.m_deltaVelAindex : row.m_deltaVelBindex, impulse);
    } else if (side->rigid != nullptr) {
      btSolverBody& sb = m_tmpSolverBodyPool[side->solver_body_id];
      const btVector3& normal = is_a ? row.m_contactNormal1 : row.m_contactNormal2;
      const btVector3& angular = is_a ? row.m_angularComponentA : row.m_angularComponentB;
      sb.internalApplyImpulse(normal * sb.internalGetInvMass() * side->rigid->getLinearFactor(),
                              angular, impulse);
    }
  }
}

void JointSpaceSolver::SetUpTorsionRow(btMultiBodySolverConstraint& row, const ContactSide& a,
                                       const ContactSide& b, const btVector3& axis,
                                       btScalar torsional_friction,
                                       const btContactSolverInfo& info) {
  btScalar relative_velocity = 0.0;
  const btScalar d0 = SetUpSide(row, a, axis, true, relative_velocity, info);
  const btScalar d1 = SetUpSide(row, b, axis, true, relative_velocity, info);
  const btScalar d = d0 + d1 + info.m_globalCfm;
  row.m_jacDiagABInv = d > SIMD_EPSILON ? info.m_sor / d : btScalar(0);
  row.m_friction = torsional_friction;
  row.m_appliedImpulse = 0.0;
  row.m_appliedPushImpulse = 0.0;
  row.m_rhs = -relative_velocity * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0.0;
  row.m_lowerLimit = -row.m_friction;
  row.m_upperLimit = row.m_friction;
  row.m_cfm = info.m_globalCfm * row.m_jacDiagABInv;
}

btMultiBodySolverConstraint& JointSpaceSolver::NewRow(btMultiBodyConstraintArray& rows,
                                                      const ContactSide& a, const ContactSide& b,
                                                      btManifoldPoint& cp) {
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_orgConstraint = nullptr;
  row.m_orgDofIndex = -1;
  row.m_solverBodyIdA = a.solver_body_id;
  row.m_solverBodyIdB = b.solver_body_id;
  row.m_multiBodyA = a.body;
  row.m_multiBodyB = b.body;
  if (a.body != nullptr) row.m_linkA = a.link;
  if (b.body != nullptr) row.m_linkB = b.link;
  row.m_originalContactPoint = &cp;
  return row;
}

void JointSpaceSolver::ConvertHandContact(btPersistentManifold& manifold,
                                          const btContactSolverInfo& info) {
  auto* object0 = const_cast<btCollisionObject*>(manifold.getBody0());
  auto* object1 = const_cast<btCollisionObject*>(manifold.getBody1());
  const auto side_of = [&](btCollisionObject* object, double sign) {
    ContactSide side;
    side.sign = sign;
    if (const auto* link = btMultiBodyLinkCollider::upcast(object)) {
      side.body = link->m_multiBody;
      side.link = link->m_link;
    } else {
      side.solver_body_id = getOrInitSolverBody(*object, info.m_timeStep);
      side.rigid = m_tmpSolverBodyPool[side.solver_body_id].m_originalBody;
    }
    return side;
  };
  ContactSide a = side_of(object0, 1.0), b = side_of(object1, -1.0);

  const bool two_directions = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
  int spinning_left = 4;  // Bullet gives torsional friction to a manifold's first 4 points only
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    btManifoldPoint& cp = manifold.getContactPoint(j);
    if (cp.getDistance() > manifold.getContactProcessingThreshold()) {
      cp.m_appliedImpulse = 0.0;  // out of reach: nothing to warm-start from
      cp.m_prevRHS = 0.0;
      continue;
    }
    a.point = &cp.getPositionWorldOnA();
    b.point = &cp.getPositionWorldOnB();
    for (ContactSide* side : {&a, &b}) {
      if (side->body != nullptr) FindColumns(*side);
    }
    const int friction_index = m_multiBodyNormalContactConstraints.size();
    btMultiBodySolverConstraint& normal = NewRow(m_multiBodyNormalContactConstraints, a, b, cp);
    SetUpContactRow(normal, a, b, cp.m_normalWorldOnB, cp, /*is_friction=*/false, info);
    normal.m_frictionIndex = m_multiBodyFrictionContactConstraints.size();

    btPlaneSpace1(cp.m_normalWorldOnB, cp.m_lateralFrictionDir1, cp.m_lateralFrictionDir2);
    cp.m_lateralFrictionDir1.normalize();
    cp.m_lateralFrictionDir2.normalize();
    if (spinning_left > 0) {
      if (cp.m_combinedSpinningFriction > 0.0) {
        btMultiBodySolverConstraint& spin =
            NewRow(m_multiBodySpinningFrictionContactConstraints, a, b, cp);
        spin.m_frictionIndex = friction_index;
        SetUpTorsionRow(spin, a, b, cp.m_normalWorldOnB, cp.m_combinedSpinningFriction, info);
      }
      --spinning_left;
    }
    for (btVector3* direction : {&cp.m_lateralFrictionDir1, &cp.m_lateralFrictionDir2}) {
      if (direction == &cp.m_lateralFrictionDir2 && !two_directions) break;
      applyAnisotropicFriction(object0, *direction, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      applyAnisotropicFriction(object1, *direction, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      btMultiBodySolverConstraint& lateral =
          NewRow(m_multiBodyFrictionContactConstraints, a, b, cp);
      lateral.m_frictionIndex = friction_index;
      SetUpContactRow(lateral, a, b, *direction, cp, /*is_friction=*/true, info);
    }
    if (two_directions &&
        (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION)) {
      cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    }
  }
}

void JointSpaceSolver::convertContacts(btPersistentManifold** manifolds, int num_manifolds,
                                       const btContactSolverInfo& info) {
  responses_.clear();  // H^-1 belongs to this solve's joint state
  for (int i = 0; i < num_manifolds; ++i) {
    btPersistentManifold& manifold = *manifolds[i];
    if (code_ == Code::kGraspd && FastPathApplies(manifold, info)) {
      ConvertHandContact(manifold, info);
    } else if (btMultiBodyLinkCollider::upcast(manifold.getBody0()) == nullptr &&
               btMultiBodyLinkCollider::upcast(manifold.getBody1()) == nullptr) {
      convertContact(&manifold, info);
    } else {
      convertMultiBodyContact(&manifold, info);
    }
  }
  // The joint rows (motors, limits, gears) and their warm start, after the contacts as in
  // Bullet.
  ConvertJointRows(info);
}

}  // namespace graspd::sim::detail
