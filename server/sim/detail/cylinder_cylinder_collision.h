// graspd/server/sim/detail/cylinder_cylinder_collision.h: a narrow phase for btCylinderShape
// pairs (compound children included: the palm's round base against a cylindrical object).
//
// Why: with Bullet's convex-convex algorithm the palm's cylinder against the object cylinder
// (a centred power grasp: the palm's cap, tilted a little, on the object's side) cost 56k
// instructions a call in the cylinder lift: a cold GJK, and EPA on 328 of 398 calls. EPA ran
// because the cores did overlap there: with Bullet's contacts (one point, inexact on curved
// shapes) the palm sank 1.5 to 3.3 mm into the object, past the two margins (1.5 mm). With the
// exact contacts and the line patch below it stays within them (at most 0.95 mm), and the
// pair costs about 15k instructions a call. As for box/cylinder pairs
// (box_cylinder_collision.h), the curved sides are handled exactly through the axis segments:
//   - a cap whose outward normal is (nearly) the last separating axis: if the other's lowest
//     point along that normal lies over the cap's disc, the distance is its height (closed
//     form; the object lying level on the palm);
//   - the two axis segments' closest points (closed form) inside both segments: the sides are
//     nearest, their distance is the segments' less both radii;
//   - GJK between one cylinder and the other's axis segment (convex_gjk.h), the segment's
//     closest point inside it: that side is nearest, the distance is GJK's less its radius
//     (the palm's rim on the object's side, the usual case in the lift: GJK on the rim
//     converges linearly, so it stops at 10 nm, see kTolerance);
//   - else (rim against rim or cap, cap against cap) GJK on both cylinders, warm-started from
//     the last separating axis and stopped at a physically meaningful tolerance.
// Overlapping cores (penetration beyond the margins) and anything degenerate go to Bullet's
// GJK + EPA. A cap lying on the other's side is a line contact: its two ends, clipped to the
// cap's disc and the side's length, replace the manifold's points each step (as a box face on
// a cylinder's side does).
//
// Internal to server/sim (includes Bullet).
#pragma once

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail {

// The closest points of two cylinders A and B with their margins, as Bullet's convex-convex
// algorithm reports them (the surfaces are the cores grown by the margins).
struct CylinderCylinderClosest {
  enum class Status {
    kContact,  // the fields below hold
    kBeyond,   // the surfaces are farther apart than max_distance (fields unset)
    kOverlap,  // the cores overlap or the run degenerated: ask Bullet's GJK + EPA
  };
  // Which route answered (kContact): the tests check each, the profile counts them.
  enum class Route { kNone, kCapOfA, kCapOfB, kSides, kSideOfB, kSideOfA, kGeneral };
  Status status = Status::kOverlap;
  Route route = Route::kNone;
  btVector3 normal_W;   // unit, from A towards B
  btVector3 on_a_W;     // on A's surface (margin included)
  double distance = 0;  // between the surfaces; < 0 when they overlap within the margins
  int iterations = 0;   // GJK support queries
};

// The distance of the margin-free cores (see above), the margins then taken off as Bullet
// does. axis_A: in, the initial search direction in A's frame, from A towards B (any non-zero
// vector; the last call's result warm-starts the next); out, the separating axis found
// (unchanged on kOverlap).
CylinderCylinderClosest CylinderCylinderDistance(const btCylinderShape& a, const btTransform& X_WA,
                                                 const btCylinderShape& b, const btTransform& X_WB,
                                                 double max_distance, btVector3* axis_A);

// When the closest points lie on a cap of A and the side of B (B's axis well away from A's
// axis), the contact is a line: B's generator nearest the cap, clipped to the cap's disc and
// to B's length. Its two ends are returned (A first: the normal is the cap's, from A towards
// B). Otherwise count is 0. closest must be a kContact result for the same poses.
ContactPatch CylinderCapOnSidePatch(const btCylinderShape& a, const btTransform& X_WA,
                                    const btCylinderShape& b, const btTransform& X_WB,
                                    const CylinderCylinderClosest& closest);

// The collision algorithm the dispatcher creates for (cylinder, cylinder).
class CylinderCylinderCollisionAlgorithm : public btActivatingCollisionAlgorithm {
 public:
  CylinderCylinderCollisionAlgorithm(btPersistentManifold* manifold,
                                     const btCollisionAlgorithmConstructionInfo& ci,
                                     const btCollisionObjectWrapper* body0,
                                     const btCollisionObjectWrapper* body1, bool patches);
  ~CylinderCylinderCollisionAlgorithm() override;

  void processCollision(const btCollisionObjectWrapper* body0,
                        const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                        btManifoldResult* result) override;
  btScalar calculateTimeOfImpact(btCollisionObject* body0, btCollisionObject* body1,
                                 const btDispatcherInfo& info, btManifoldResult* result) override;
  void getAllContactManifolds(btManifoldArray& manifolds) override;

  // Register on a dispatcher; must outlive every algorithm it creates. Patches as for
  // BoxCylinderCollisionAlgorithm::CreateFunc: a cap on a side (either way round) is replaced
  // by its two ends each call, so that the palm resists the object turning as a line does;
  // without them one exact point per call is added and the manifold accumulates.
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
  btVector3 axis_A_;  // the last separating axis, in body0's frame (moves with it)
};

}  // namespace graspd::sim::detail
