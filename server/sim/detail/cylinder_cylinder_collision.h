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
#include "server/sim/detail/narrow_phase_algorithm.h"
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail {

// The closest points of two cylinders A (the first shape) and B: normal_W from A towards B,
// on_first_W on A's surface; and which route answered.
struct CylinderCylinderClosest : NarrowPhaseClosest {
  // Which route answered (kContact): the tests check each, the profile counts them.
  enum class Route { kNone, kCapOfA, kCapOfB, kSides, kSideOfB, kSideOfA, kGeneral };
  Route route = Route::kNone;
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

// The cylinder/cylinder pair for NarrowPhaseAlgorithm: the distance above, and as its line
// patch A's cap on B's side or else B's cap on A's side.
struct CylinderCylinderPair {
  using First = btCylinderShape;
  using Second = btCylinderShape;
  using Closest = CylinderCylinderClosest;
  static constexpr int kFirstType = CYLINDER_SHAPE_PROXYTYPE;
  static constexpr int kSecondType = CYLINDER_SHAPE_PROXYTYPE;
  static constexpr auto& Distance = CylinderCylinderDistance;
  static ContactPatch Patch(const btCylinderShape& a, const btTransform& X_WA,
                            const btCylinderShape& b, const btTransform& X_WB,
                            const Closest& closest);
};

// The collision algorithm the dispatcher creates for (cylinder, cylinder). Patches (see
// NarrowPhaseAlgorithm::CreateFunc): a cap on a side (either way round) is replaced by its two
// ends each call, so that the palm resists the object turning as a line does.
using CylinderCylinderCollisionAlgorithm = NarrowPhaseAlgorithm<CylinderCylinderPair>;
// Compiled once, in cylinder_cylinder_collision.cpp.
extern template class NarrowPhaseAlgorithm<CylinderCylinderPair>;

}  // namespace graspd::sim::detail
