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
// replace the manifold's points each step (see NarrowPhaseAlgorithm::CreateFunc). The GJK
// (convex_gjk.h), the manifold handling (narrow_phase_manifold.h) and the algorithm itself
// (narrow_phase_algorithm.h) are shared with cylinder_cylinder_collision.h.
//
// Internal to server/sim (includes Bullet).
#pragma once

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/narrow_phase_algorithm.h"
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail {

// The closest points of a box (the first shape) and a cylinder: normal_W from the box towards
// the cylinder, on_first_W on the box's surface.
using BoxCylinderClosest = NarrowPhaseClosest;

// The distance of the margin-free cores (see above: the axis segment first, then the cylinder
// if a rim or cap is nearest), the margins then taken off as Bullet does. axis_Box: in, the
// initial search direction in the box's frame (any non-zero vector; the last call's result
// warm-starts the next); out, the separating axis found (unchanged on kOverlap).
BoxCylinderClosest BoxCylinderDistance(const btBoxShape& box, const btTransform& X_WBox,
                                       const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                       double max_distance, btVector3* axis_Box);

// When the closest points lie on a box face and the cylinder's side (its axis well away from
// the face normal), the contact is a line: its two ends, clipped to the face, are returned with
// the face's normal. Otherwise count is 0. closest must be a kContact result for the same poses.
ContactPatch BoxCylinderSidePatch(const btBoxShape& box, const btTransform& X_WBox,
                                  const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                  const BoxCylinderClosest& closest);

// When the closest points lie on a box edge parallel to the cylinder's axis (a finger link's
// edge rolled against the cylinder) and its side, the contact is that edge, clipped to the
// cylinder's length: its two ends, each with its own normal. Otherwise count is 0.
ContactPatch BoxCylinderEdgePatch(const btBoxShape& box, const btTransform& X_WBox,
                                  const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                  const BoxCylinderClosest& closest);

// The box/cylinder pair for NarrowPhaseAlgorithm: the distance above, and as its line patch
// a box face along the cylinder's side or else a box edge along it.
struct BoxCylinderPair {
  using First = btBoxShape;
  using Second = btCylinderShape;
  using Closest = BoxCylinderClosest;
  static constexpr int kFirstType = BOX_SHAPE_PROXYTYPE;
  static constexpr int kSecondType = CYLINDER_SHAPE_PROXYTYPE;
  static constexpr auto& Distance = BoxCylinderDistance;
  static ContactPatch Patch(const btBoxShape& box, const btTransform& X_WBox,
                            const btCylinderShape& cylinder, const btTransform& X_WCyl,
                            const Closest& closest);
};

// The collision algorithm the dispatcher creates for (box, cylinder) and (cylinder, box).
using BoxCylinderCollisionAlgorithm = NarrowPhaseAlgorithm<BoxCylinderPair>;
// Compiled once, in box_cylinder_collision.cpp.
extern template class NarrowPhaseAlgorithm<BoxCylinderPair>;

}  // namespace graspd::sim::detail
