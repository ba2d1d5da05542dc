// graspd/server/sim/detail/joint_space_solver.h: Bullet's multibody solver, its contact rows and
// its PGS sweeps worked in the joint space of multibodies whose base impulses do not move.
//
// Three parts. The contact rows (joint_space_contacts.cpp, which says why) take each row's joint
// response from the inverse joint-space mass matrix instead of an articulated-body pass per
// row; they equal Bullet's up to rounding. The joint rows of motors and limits
// (joint_space_joint_rows.cpp) take theirs from the same matrix, bit-identical to Bullet's. The
// sweeps (below and joint_space_solver.cpp) skip the base entries of every row; on the same
// rows they are bit-identical to Bullet's.
//
// Internal to server/sim (includes Bullet). Why. Bullet's btMultiBodyConstraintSolver gives every
// multibody row 6 + n entries (the base's 6 velocities, then its n joints') and each sweep of each
// row reads and writes all of them: a dot product with the accumulated velocity change, and two
// updates (the solver's copy and the multibody's). graspd's hand is three fingers of 2-3 joints
// on a kinematic palm (hand_rig.h), so two thirds of that work is on base entries that Bullet
// itself holds at zero: btMultiBody::calcAccelerationDeltasMultiDof returns exactly 0 for the
// base of a fixed, static or kinematic base, so those entries of every row's response stay 0 and
// so do the accumulated changes. Skipping them adds and multiplies exact zeros less, so the
// result is bit-identical to Bullet's (tests/sim/trial_robustness_test.cpp runs the same
// trials through both and compares every sample). Of the two updates, the sweeps make the
// solver's only and copy it to the multibody's once at the end (Rows::CopyBodyDeltas): both get
// the same increments from zero, so they are equal. Measured with bench/sim/sim_bench, builds
// alternated twice in one session, cylinder lift at 240 Hz: Bullet 36.1-36.2 trials/s (44.3 us
// per step); these sweeps 40.0-41.8 (38.5-40.2 us); and these rows 44.2-45.6 (35.4-36.4 us);
// with the cone clipped by length 45.4-45.8; with one Jacobian walk per contact point
// 50.2-50.4 (31.9-32.1 us, the machine busy). Later, another session: with eps1 from the nearest
// facet (metrics) 56.1-56.7; with the joint rows from H^-1 58.5-58.6; with one copy of the
// velocity changes 61.8-63.2 (25.5-26.0 us). The mustard bottle, whose time goes to
// collision, 45.2-45.9 -> 48.7-50.2 -> 50.2-51.0 -> 53.7-54.0. The
// sweeps stay latency-bound (each row waits on the last one's velocity changes), so the
// remaining cost per row is mostly its dependency chain, not the entries it reads.
//
// What is Bullet's and what is ours. solveSingleIteration below replays Bullet 3.24's
// btMultiBodyConstraintSolver::solveSingleIteration (the rigid-body rows by Bullet's own code,
// then the multibody non-contact rows, normal contacts, spinning, torsional and lateral friction
// rows in Bullet's order, with its alternating sweep direction for the non-contact rows and its
// friction limits from the normal impulses). Only the per-row arithmetic is graspd's, with
// Bullet's formulas: the projected Gauss-Seidel update clamped to the row's limits, and for the
// implicit friction cone Bullet's clipping of the pair onto the circle, by atan2, sin and cos
// with Bullet's rows (Code::kBulletRows) and by the pair's length with graspd's (the same up to
// rounding, without three libm calls per contact per sweep).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {

class JointSpaceSolver : public btMultiBodyConstraintSolver {
 public:
  enum class Code {
    kGraspd,      // graspd's contact rows (joint_space_contacts.cpp), joint rows and sweeps
    kBulletRows,  // Bullet's contact rows and cone clipping, graspd's joint rows (which are
                  // bit-identical to Bullet's) and sweeps: bit-identical to Bullet
  };
  explicit JointSpaceSolver(Code code = Code::kGraspd);
  ~JointSpaceSolver() override;

 protected:
  // The contact rows (joint_space_contacts.cpp), then the joint rows
  // (joint_space_joint_rows.cpp).
  void convertContacts(btPersistentManifold** manifolds, int num_manifolds,
                       const btContactSolverInfo& info) override;
  // Bullet's setup, then each row's two sides found once for the step's sweeps.
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* debug) override;
  // The multibodies' own velocity changes from the solver's (Rows::CopyBodyDeltas), then
  // Bullet's finish.
  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                         const btContactSolverInfo& info) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds,
                                btTypedConstraint** constraints, int num_constraints,
                                const btContactSolverInfo& info, btIDebugDraw* debug) override;

 private:
  struct Row;   // a Bullet row and where its two sides' entries are
  struct Rows;  // the step's rows, by kind, in Bullet's order
  Row MakeRow(btMultiBodySolverConstraint& c);

  // Contact rows (joint_space_contacts.cpp).
  struct ContactSide;
  static constexpr int kMaxFastDofs = 6;  // the most joints a multibody on the fast path has
  struct BodyResponse {
    const btMultiBody* body = nullptr;
    std::array<btScalar, kMaxFastDofs * kMaxFastDofs> h_inv{};  // row-major n x n, n its dofs
  };
  bool FastPathApplies(const btPersistentManifold& manifold, const btContactSolverInfo& info) const;
  void ConvertHandContact(btPersistentManifold& manifold, const btContactSolverInfo& info);
  btMultiBodySolverConstraint& NewRow(btMultiBodyConstraintArray& rows, const ContactSide& a,
                                      const ContactSide& b, btManifoldPoint& cp);
  void SetUpContactRow(btMultiBodySolverConstraint& row, const ContactSide& a, const ContactSide& b,
                       const btVector3& direction, btManifoldPoint& cp, bool is_friction,
                       const btContactSolverInfo& info);
  void SetUpTorsionRow(btMultiBodySolverConstraint& row, const ContactSide& a, const ContactSide& b,
                       const btVector3& axis, btScalar torsional_friction,
                       const btContactSolverInfo& info);
  // One side's Jacobian, response, normal and lever; returns its share of the row's effective
  // inverse mass and adds its velocity along the row to relative_velocity.
  btScalar SetUpSide(btMultiBodySolverConstraint& row, const ContactSide& side,
                     const btVector3& direction, bool angular, btScalar& relative_velocity,
                     const btContactSolverInfo& info);
  void AllocateRowSide(btMultiBody* body, int& velocity_index, int& jacobian_index);
  // A row side's warm-start impulse added to both copies of its multibody's velocity changes
  // (the solver's and the multibody's), as Bullet does.
  void WarmStartSide(btMultiBody* body, int jacobian_index, int velocity_index, btScalar impulse);
  // Joint rows (joint_space_joint_rows.cpp): the motors' and limits' rows on fast-path bodies
  // from H^-1, the others by Bullet's code, then Bullet's warm start of them all.
  void ConvertJointRows(const btContactSolverInfo& info);
  bool CreateJointRows(btMultiBodyConstraint& c, const btContactSolverInfo& info);
  btScalar FillJointRow(btMultiBodySolverConstraint& row, btMultiBodyConstraint& c, int row_index,
                        btScalar lower, btScalar upper, btScalar desired_velocity,
                        const btContactSolverInfo& info);
  void FillJointSide(btMultiBody* body, const btScalar* jacobian, const btScalar* h_inv,
                     int& velocity_index, int& jacobian_index);
  void FillRowSide(const ContactSide& side, const btVector3& direction, bool angular,
                   int jacobian_index);
  const btScalar* InverseMass(btMultiBody* body);  // H^-1, found once per body per solve
  // response = H^-1 J for a row's 6 + n entries (the base's 0); h_inv row-major n x n.
  static void ApplyInverseMass(const btScalar* h_inv, int n, const btScalar* jacobian,
                               btScalar* response);
  static void FindColumns(ContactSide& side);

  Code code_;
  std::unique_ptr<Rows> rows_;
  std::vector<BodyResponse> responses_;
  btAlignedObjectArray<btScalar> unit_force_, unit_response_;
};

}  // namespace graspd::sim::detail
