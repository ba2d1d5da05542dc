// graspd/server/sim/detail/joint_space_solver.h: Bullet's multibody PGS sweeps, restricted to the
// joint velocities of multibodies whose base does not move under impulses.
//
// Internal to server/sim (includes Bullet). Why. Bullet's btMultiBodyConstraintSolver gives every
// multibody row 6 + n entries (the base's 6 velocities, then its n joints') and each sweep of each
// row reads and writes all of them: a dot product with the accumulated velocity change, and two
// updates (the solver's copy and the multibody's). graspd's hand is three fingers of 2-3 joints
// on a kinematic palm (hand_rig.h), so two thirds of that work is on base entries that Bullet
// itself holds at zero: btMultiBody::calcAccelerationDeltasMultiDof returns exactly 0 for the
// base of a fixed, static or kinematic base, so those entries of every row's response stay 0 and
// so do the accumulated changes. Skipping them adds and multiplies exact zeros less, so the
// result is bit-identical to Bullet's (tests/sim/joint_space_solver_test.cpp runs the same
// trials through both and compares every sample). Measured with bench/sim/sim_bench, Bullet's
// sweeps and these alternated twice in one session: the cylinder lift at 240 Hz 36.1-36.2 ->
// 40.0-41.8 trials/s (44.3 -> 38.5-40.2 us per step), the mustard bottle 45.2-45.9 -> 48.7-50.2.
// The sweeps stay latency-bound (each row waits on the last one's velocity changes), so the
// remaining cost per row is mostly its dependency chain, not the entries it reads.
//
// What is Bullet's and what is ours. solveSingleIteration below replays Bullet 3.24's
// btMultiBodyConstraintSolver::solveSingleIteration (the rigid-body rows by Bullet's own code,
// then the multibody non-contact rows, normal contacts, spinning, torsional and lateral friction
// rows in Bullet's order, with its alternating sweep direction for the non-contact rows and its
// friction limits from the normal impulses). Only the per-row arithmetic is graspd's, with
// Bullet's formulas: the projected Gauss-Seidel update clamped to the row's limits, and for the
// implicit friction cone Bullet's own clipping by atan2, sin and cos.
#pragma once

#include <memory>

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {

class JointSpaceSolver : public btMultiBodyConstraintSolver {
 public:
  JointSpaceSolver();
  ~JointSpaceSolver() override;

 protected:
  // Bullet's setup, then each row's two sides found once for the step's sweeps.
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds,
                                btTypedConstraint** constraints, int num_constraints,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override;

 private:
  struct Row;   // a Bullet row and where its two sides' entries are
  struct Rows;  // the step's rows, by kind, in Bullet's order
  Row MakeRow(const btMultiBodySolverConstraint& c);
  std::unique_ptr<Rows> rows_;
};

}  // namespace graspd::sim::detail
