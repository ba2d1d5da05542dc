// graspd/server/sim/detail/box_cylinder_collision.h: a narrow phase for btBoxShape against
// btCylinderShape pairs (either order, compound children included).
//
// Why: with Bullet's convex-convex algorithm a finger box against the cylinder costs a
// cold-started GJK run every step (about 16k instructions), which converges only linearly on
// the curved side and still stops early there (on a degenerate simplex: up to 0.1 mm off, see
// the test). Here the side is handled exactly: GJK between the box and the cylinder's axis
// segment (two polytopes: a few iterations, exact) gives the distance to the side less the
// radius whenever the nearest axis point is inside the segment; only near a rim or a cap does
// GJK run on the cylinder itself, warm-started from the last separating axis and stopped at a
// physically meaningful tolerance. Overlapping cores (penetration beyond the margins) and
// anything degenerate go to Bullet's own GJK + EPA, so nothing is less robust than before.
// A line contact (a box face or edge along the cylinder's side) is given as its two ends, which
// replace the manifold's points each step (see CreateFunc). The GJK (convex_gjk.h) and the
// manifold handling (narrow_phase_manifold.h) are shared with cylinder_cylinder_collision.h.
//
// Internal to server/sim (includes Bullet).
#pragma once

#include <array>

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail {

// The closest points of a box and a cylinder with their margins, as Bullet's convex-convex
// algorithm reports them (the surfaces are the cores grown by the margins).
struct BoxCylinderClosest {
  enum class Status {
    kContact,  // the fields below hold
    kBeyond,   // the surfaces are farther apart than max_distance (fields unset)
    kOverlap,  // the cores overlap or the run degenerated: ask Bullet's GJK + EPA
  };
  Status status = Status::kOverlap;
  btVector3 normal_W;   // unit, from the box towards the cylinder
  btVector3 on_box_W;   // on the box's surface (margin included)
  double distance = 0;  // between the surfaces; < 0 when they overlap within the margins
  int iterations = 0;   // GJK support queries
};

// The distance of the margin-free cores (see above: the axis segment first, then the cylinder
// if a rim or cap is nearest), the margins then taken off as Bullet does. axis_Box: in, the
// initial search direction in the box's frame (any non-zero vector; the last call's result
// warm-starts the next); out, the separating axis found (unchanged on kOverlap).
BoxCylinderClosest BoxCylinderDistance(const btBoxShape& box, const btTransform& X_WBox,
                                       const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                       double max_distance, btVector3* axis_Box);

// A contact of a patch (narrow_phase_manifold.h), the box first: the normal from the box
// towards the cylinder, the point on the box's surface (on_first_W), the distance.
using BoxCylinderPatchPoint = ContactPatchPoint;
using BoxCylinderPatch = ContactPatch;

// When the closest points lie on a box face and the cylinder's side (its axis well away from
// the face normal), the contact is a line: its two ends, clipped to the face, are returned with
// the face's normal. Otherwise count is 0. closest must be a kContact result for the same poses.
BoxCylinderPatch BoxCylinderSidePatch(const btBoxShape& box, const btTransform& X_WBox,
                                      const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                      const BoxCylinderClosest& closest);

// When the closest points lie on a box edge parallel to the cylinder's axis (a finger link's
// edge rolled against the cylinder) and its side, the contact is that edge, clipped to the
// cylinder's length: its two ends, each with its own normal. Otherwise count is 0.
BoxCylinderPatch BoxCylinderEdgePatch(const btBoxShape& box, const btTransform& X_WBox,
                                      const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                      const BoxCylinderClosest& closest);

// The collision algorithm the dispatcher creates for (box, cylinder) and (cylinder, box).
class BoxCylinderCollisionAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  BoxCylinderCollisionAlgorithm(btPersistentManifold* manifold,
                                const btCollisionAlgorithmConstructionInfo& ci,
                                const btCollisionObjectWrapper* body0,
                                const btCollisionObjectWrapper* body1, bool patches);
  ~BoxCylinderCollisionAlgorithm() override;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override;
  btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1,
                                 const btDispatcherInfo& info, btManifoldResult* result) override;
  void getAllContactManifolds(btManifoldArray& manifolds) override;

  // Register on a dispatcher for both orders; must outlive every algorithm it creates.
  // Without patches the algorithm adds one point per call, which the manifold accumulates (as
  // with Bullet's convex-convex algorithm); with them a line contact (a box face or edge along
  // the cylinder's side) is replaced by its two ends each call. The trials need patches: one
  // exact point per call gives a line contact one or two points that barely move, which resist
  // turning far less than Bullet's inexact, wandering points did (the held cylinder under tug
  // turns 24.8 deg, against 1.6 with Bullet's algorithm and 1.1 with patches).
  struct CreateFunc : public btCollisionAlgorithmCreateFunc {
    explicit CreateFunc(bool with_patches = false) : patches(with_patches) {}
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override;
    bool patches;
  };
  static void Register(btCollisionDispatcher* dispatcher, CreateFunc* create);

 private:
  btPersistentManifold* manifold_;
  bool own_manifold_;
  bool patches_;
  bool have_axis_ = false;
  btVector3 axis_Box_;  // the last separating axis, in the box's frame (moves with it)
};

}  // namespace graspd::sim::detail
