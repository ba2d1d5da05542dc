// graspd/server/sim/detail/joint_space_solver.cpp
//
// Compiled with -ffp-contract=off (CMakeLists.txt): Debian builds Bullet for plain x86-64, without
// fused multiply-adds, and the bit-identity with its solver needs the same roundings here.
#include "server/sim/detail/joint_space_solver.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace graspd::sim::detail {

namespace {

// One body's side of a row: the entries it spans and where its velocity changes accumulate.
struct Side {
  btMultiBody* body = nullptr;          // a multibody side, or
  btSolverBody* solver_body = nullptr;  // a rigid body's (or none: a fixed side)
  int first = 0;                        // the first entry a multibody side reads and writes
  int end = 0;                          // 6 + its dofs
  const btScalar* jacobian = nullptr;   // the row's entries for this side
  const btScalar* response = nullptr;   // its velocity change per unit impulse
  btScalar* accumulated = nullptr;      // the solver's velocity change of the body so far
  btScalar* body_delta = nullptr;       // the multibody's own copy of it (see CopyBodyDeltas)
};

// Entries 0-5 of a multibody's rows are its base's velocities, which impulses do not change
// when the base is fixed, static or kinematic (see the header).
int FirstMovingEntry(const btMultiBody& body) {
  return body.isBaseStaticOrKinematic() ? 6 : 0;
}

Side MultiBodySide(btMultiBody* body, btMultiBodyJacobianData& data, int jacobian_index,
                   int velocity_index) {
  Side s;
  s.body = body;
  s.first = FirstMovingEntry(*body);
  s.end = body->getNumDofs() + 6;
  s.jacobian = &data.m_jacobians[jacobian_index];
  s.response = &data.m_deltaVelocitiesUnitImpulse[jacobian_index];
  s.accumulated = &data.m_deltaVelocities[velocity_index];
  // Bullet hands out its delta-v buffer read-only but adds to it itself (applyDeltaVeeMultiDof2,
  // which walks all 6 + n entries); the buffer is the multibody's own, non-const storage.
  s.body_delta = const_cast<btScalar*>(body->getDeltaVelocityVector());
  return s;
}

// The side's velocity change along the row (Bullet: J dv for a multibody, n.dv + (r x n).dw for
// a rigid body).
btScalar RowVelocity(const Side& s, const btVector3& normal, const btVector3& r_cross_n) {
  btScalar v = 0.0;
  if (s.body != nullptr) {
    for (int i = s.first; i < s.end; ++i)
      v += s.jacobian[i] * s.accumulated[i];
  } else if (s.solver_body != nullptr) {
    v += normal.dot(s.solver_body->internalGetDeltaLinearVelocity()) +
         r_cross_n.dot(s.solver_body->internalGetDeltaAngularVelocity());
  }
  return v;
}

void ApplyImpulse(const Side& s, const btVector3& normal, const btVector3& angular,
                  btScalar impulse) {
  if (s.body != nullptr) {
    for (int i = s.first; i < s.end; ++i)
      s.accumulated[i] += s.response[i] * impulse;
  } else if (s.solver_body != nullptr) {
    s.solver_body->internalApplyImpulse(normal * s.solver_body->internalGetInvMass(), angular,
                                        impulse);
  }
}

// Bullet's projection of a row's accumulated impulse onto [lower, upper]: the impulse becomes the
// clamped sum, and what is left of the change delta is returned.
btScalar ClampImpulse(btMultiBodySolverConstraint& c, btScalar sum, btScalar delta, btScalar lower,
                      btScalar upper) {
  if (sum < lower) {
    delta = lower - c.m_appliedImpulse;
    c.m_appliedImpulse = lower;
  } else if (sum > upper) {
    delta = upper - c.m_appliedImpulse;
    c.m_appliedImpulse = upper;
  } else {
    c.m_appliedImpulse = sum;
  }
  return delta;
}

}  // namespace

struct JointSpaceSolver::Row {
  btMultiBodySolverConstraint* c = nullptr;
  Side a, b;

  // The unclamped impulse change (Bullet: rhs - cfm * impulse - J dv / (J M^-1 J^T)).
  btScalar UnclampedDelta() const {
    btScalar delta = c->m_rhs - btScalar(c->m_appliedImpulse) * c->m_cfm;
    const btScalar velocity_a = RowVelocity(a, c->m_contactNormal1, c->m_relpos1CrossNormal);
    const btScalar velocity_b = RowVelocity(b, c->m_contactNormal2, c->m_relpos2CrossNormal);
    delta -= velocity_a * c->m_jacDiagABInv;
    delta -= velocity_b * c->m_jacDiagABInv;
    return delta;
  }
  void Apply(btScalar delta) const {
    ApplyImpulse(a, c->m_contactNormal1, c->m_angularComponentA, delta);
    ApplyImpulse(b, c->m_contactNormal2, c->m_angularComponentB, delta);
  }
  void MarkVelocitiesChanged() const {
    if (c->m_multiBodyA != nullptr) c->m_multiBodyA->setPosUpdated(false);
    if (c->m_multiBodyB != nullptr) c->m_multiBodyB->setPosUpdated(false);
  }
  // Bullet's friction limits: the row's coefficient times the contact's normal impulse.
  void SetFrictionLimits(btScalar normal_impulse) const {
    c->m_lowerLimit = -(c->m_friction * normal_impulse);
    c->m_upperLimit = c->m_friction * normal_impulse;
  }

  // Bullet's resolveSingleConstraintRowGeneric; returns the velocity change it made.
  btScalar Resolve() const {
    const btScalar unclamped = UnclampedDelta();
    const btScalar delta = ClampImpulse(*c, btScalar(c->m_appliedImpulse) + unclamped, unclamped,
                                        c->m_lowerLimit, c->m_upperLimit);
    Apply(delta);
    return delta / c->m_jacDiagABInv;
  }
};

namespace {

// Bullet's resolveConeFrictionConstraintRows: both lateral rows from the same velocities (Bullet
// computes the second's first), then clipped to the friction cone. With bullets_trigonometry the
// angle of the pair is taken by atan2 and its sine and cosine by libm, as Bullet does
// (bit-identical); otherwise the same clipping is the pair scaled onto the circle, sum / |sum| (the
// same numbers up to rounding, without three libm calls per contact per sweep: 6.5 % of a trial).
template <typename Row>
btScalar ResolveCone(const Row& r1, const Row& r2, bool bullets_trigonometry) {
  btScalar delta2 = r2.UnclampedDelta();
  const btScalar sum2 = btScalar(r2.c->m_appliedImpulse) + delta2;
  btScalar delta1 = r1.UnclampedDelta();
  const btScalar sum1 = btScalar(r1.c->m_appliedImpulse) + delta1;
  btMultiBodySolverConstraint& c1 = *r1.c;
  btMultiBodySolverConstraint& c2 = *r2.c;
  // Outside the cone (the limits are -mu times the normal impulse): Bullet's clipping, each
  // component to its share of the circle, by the angle of the pair.
  if (sum1 * sum1 + sum2 * sum2 >= c1.m_lowerLimit * c2.m_lowerLimit) {
    btScalar sine = 0.0, cosine = 1.0;  // atan2(0, 0) = 0
    if (bullets_trigonometry) {
      const btScalar angle = std::atan2(sum1, sum2);
      sine = std::sin(angle);
      cosine = std::cos(angle);
    } else if (const btScalar norm = std::sqrt(sum1 * sum1 + sum2 * sum2); norm > 0.0) {
      sine = sum1 / norm;
      cosine = sum2 / norm;
    }
    const btScalar clip1 = std::fabs(c1.m_lowerLimit * sine);
    const btScalar clip2 = std::fabs(c2.m_lowerLimit * cosine);
    delta1 = ClampImpulse(c1, sum1, delta1, -clip1, clip1);
    delta2 = ClampImpulse(c2, sum2, delta2, -clip2, clip2);
  } else {
    c1.m_appliedImpulse = sum1;
    c2.m_appliedImpulse = sum2;
  }
  r1.Apply(delta1);
  r2.Apply(delta2);
  return delta1 / c1.m_jacDiagABInv + delta2 / c2.m_jacDiagABInv;
}

}  // namespace

struct JointSpaceSolver::Rows {
  std::vector<Row> non_contact, normal, spinning, rolling, lateral;
  // One side per multibody the rows touch, for CopyBodyDeltas.
  std::vector<Side> bodies;
  // Each body's two copies at the end of the setup, when they differ (see below).
  std::vector<std::vector<btScalar>> body_at_setup, solver_at_setup;
  bool copies_equal = true;

  // After the setup (and its warm starts) the two copies are equal unless a multibody already
  // had velocity changes this step, from an earlier solve (Bullet solves islands in batches of
  // SolverSettings::island_batch_size; with the default a trial's world is one batch). Then what
  // the sweeps add to the solver's copy is added to the multibody's at the end.
  void CollectBodies() {
    bodies.clear();
    copies_equal = true;
    for (const std::vector<Row>* kind : {&non_contact, &normal, &spinning, &rolling, &lateral}) {
      for (const Row& row : *kind) {
        for (const Side* side : {&row.a, &row.b}) {
          if (side->body == nullptr) continue;
          const bool known = std::any_of(bodies.begin(), bodies.end(),
                                         [&](const Side& b) { return b.body == side->body; });
          if (known) continue;
          bodies.push_back(*side);
          copies_equal = copies_equal &&
                         std::equal(side->body_delta + side->first, side->body_delta + side->end,
                                    side->accumulated + side->first);
        }
      }
    }
    if (copies_equal) return;
    body_at_setup.resize(bodies.size());
    solver_at_setup.resize(bodies.size());
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const Side& side = bodies[b];
      body_at_setup[b].assign(side.body_delta, side.body_delta + side.end);
      solver_at_setup[b].assign(side.accumulated, side.accumulated + side.end);
    }
  }

  // Bullet adds every velocity change to two copies, the solver's (read by the sweeps) and the
  // multibody's own (applied to its velocities after the solve): the same increments in the same
  // order, both from zero (the multibody's is cleared after each step, the solver's allocated
  // cleared). The sweeps add to the solver's copy only, and the multibody's is set from it once,
  // here: the same numbers with half the writes of the sweeps' inner loop. When the copies
  // differed after the setup, the sweeps' share is added instead (equal to Bullet's up to
  // rounding, in that case only).
  void CopyBodyDeltas() const {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const Side& side = bodies[b];
      for (int i = side.first; i < side.end; ++i) {
        const auto k = static_cast<std::size_t>(i);
        side.body_delta[i] =
            copies_equal ? side.accumulated[i]
                         : body_at_setup[b][k] + (side.accumulated[i] - solver_at_setup[b][k]);
      }
    }
  }
};

JointSpaceSolver::JointSpaceSolver(Code code) : code_(code), rows_(std::make_unique<Rows>()) {}
JointSpaceSolver::~JointSpaceSolver() = default;

JointSpaceSolver::Row JointSpaceSolver::MakeRow(btMultiBodySolverConstraint& c) {
  Row row;
  row.c = &c;
  if (c.m_multiBodyA != nullptr) {
    row.a = MultiBodySide(c.m_multiBodyA, m_data, c.m_jacAindex, c.m_deltaVelAindex);
  } else if (c.m_solverBodyIdA >= 0) {
    row.a.solver_body = &m_tmpSolverBodyPool[c.m_solverBodyIdA];
  }
  if (c.m_multiBodyB != nullptr) {
    row.b = MultiBodySide(c.m_multiBodyB, m_data, c.m_jacBindex, c.m_deltaVelBindex);
  } else if (c.m_solverBodyIdB >= 0) {
    row.b.solver_body = &m_tmpSolverBodyPool[c.m_solverBodyIdB];
  }
  return row;
}

btScalar JointSpaceSolver::solveGroupCacheFriendlySetup(
    btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds, int num_manifolds,
    btTypedConstraint** constraints, int num_constraints, const btContactSolverInfo& info,
    btIDebugDraw* debug) {
  const btScalar result = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug);
  // Bullet's row arrays and pools stay put from here to the end of the step's sweeps.
  const auto collect = [this](btMultiBodyConstraintArray& from, std::vector<Row>& to) {
    to.clear();
    for (int j = 0; j < from.size(); ++j)
      to.push_back(MakeRow(from[j]));
  };
  collect(m_multiBodyNonContactConstraints, rows_->non_contact);
  collect(m_multiBodyNormalContactConstraints, rows_->normal);
  collect(m_multiBodySpinningFrictionContactConstraints, rows_->spinning);
  collect(m_multiBodyTorsionalFrictionContactConstraints, rows_->rolling);
  collect(m_multiBodyFrictionContactConstraints, rows_->lateral);
  rows_->CollectBodies();
  return result;
}

// Here, in this -ffp-contract=off file, for the two copies to get the same roundings: built with
// joint_space_contacts.cpp's fused multiply-adds, the inline applyDeltaVeeMultiDof2 rounded the
// multibody's copy differently from Bullet's own applyDeltaVee, and one solve in ten then found
// the copies unequal (Rows::CollectBodies).
void JointSpaceSolver::WarmStartSide(btMultiBody* body, int jacobian_index, int velocity_index,
                                     btScalar impulse) {
  btScalar* response = &m_data.m_deltaVelocitiesUnitImpulse[jacobian_index];
  body->applyDeltaVeeMultiDof2(response, impulse);
  applyDeltaVee(response, impulse, velocity_index, body->getNumDofs() + 6);
}

btScalar JointSpaceSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                                         const btContactSolverInfo& info) {
  rows_->CopyBodyDeltas();
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, num_bodies, info);
}

btScalar JointSpaceSolver::solveSingleIteration(int iteration, btCollisionObject** bodies,
                                                int num_bodies, btPersistentManifold** manifolds,
                                                int num_manifolds, btTypedConstraint** constraints,
                                                int num_constraints,
                                                const btContactSolverInfo& info,
                                                btIDebugDraw* debug) {
  // Rigid-body rows (none in graspd's worlds, whose hand is a multibody): Bullet's own code.
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info,
      debug);
  const auto track = [&residual](btScalar r) { residual = btMax(residual, r * r); };

  // Motors, limits, gears: swept forwards and backwards in turn.
  btScalar non_contact = 0.0;
  const std::vector<Row>& joints = rows_->non_contact;
  const int n = static_cast<int>(joints.size());
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact = 0.0;
    for (int j = 0; j < n; ++j) {
      const Row& row = joints[static_cast<std::size_t>((iteration & 1) != 0 ? j : n - 1 - j)];
      const btScalar r = row.Resolve();
      non_contact = btMax(non_contact, r * r);
      row.MarkVelocitiesChanged();
    }
  }
  residual = btMax(residual, non_contact);

  const bool contacts = iteration < info.m_numIterations;
  for (const Row& row : rows_->normal) {
    track(contacts ? row.Resolve() : btScalar(0));
    row.MarkVelocitiesChanged();
  }
  if (!contacts) return residual;

  const auto normal_impulse = [this](const Row& row) {
    return btScalar(
        rows_->normal[static_cast<std::size_t>(row.c->m_frictionIndex)].c->m_appliedImpulse);
  };
  // Rows one by one, each within its friction limit, skipped while its contact does not push.
  const auto sweep_singly = [&](const std::vector<Row>& rows) {
    for (const Row& row : rows) {
      const btScalar impulse = normal_impulse(row);
      if (impulse > 0.0) {
        row.SetFrictionLimits(impulse);
        track(row.Resolve());
        row.MarkVelocitiesChanged();
      }
    }
  };
  const bool cone = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0 &&
                    (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION) == 0;
  if (cone) {
    sweep_singly(rows_->spinning);
    // Rolling friction rows, then the lateral ones, come in pairs solved on their cone.
    for (const std::vector<Row>* pairs : {&rows_->rolling, &rows_->lateral}) {
      const bool rolling = pairs == &rows_->rolling;
      for (std::size_t j = 0; j + 1 < pairs->size(); j += 2) {
        const Row& r1 = (*pairs)[j];
        const Row& r2 = (*pairs)[j + 1];
        const btScalar impulse = normal_impulse(r1);
        // Bullet skips a rolling pair without normal impulse; lateral pairs always run.
        if (r1.c->m_frictionIndex != r2.c->m_frictionIndex || (rolling && !(impulse > 0.0))) {
          continue;
        }
        r1.SetFrictionLimits(impulse);
        r2.SetFrictionLimits(impulse);
        track(ResolveCone(r1, r2, code_ == Code::kBulletRows));
        r1.MarkVelocitiesChanged();
        r2.MarkVelocitiesChanged();
      }
    }
  } else {
    sweep_singly(rows_->lateral);
  }
  return residual;
}

}  // namespace graspd::sim::detail
