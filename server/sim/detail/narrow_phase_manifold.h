// graspd/server/sim/detail/narrow_phase_manifold.h: what graspd's narrow phases
// (box_cylinder_collision.h, cylinder_cylinder_collision.h) do with Bullet's contact manifold
// besides adding a closest point: replace its points by a line contact's two ends, ask
// Bullet's own GJK + EPA where their exact routines do not answer, and allocate themselves
// from the dispatcher's pool.
//
// Internal to server/sim (includes Bullet).
#pragma once

#include <array>
#include <new>

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {

// A contact of a patch, in the narrow phase's order of the two shapes (first, second): the
// normal from the first towards the second, the point on the first's surface, the distance
// along the normal (< 0 within the margins).
struct ContactPatchPoint {
  btVector3 normal_W;
  btVector3 on_first_W;
  double distance = 0;
};
struct ContactPatch {
  int count = 0;  // 0: no patch (use the closest point alone)
  std::array<ContactPatchPoint, 2> points;
};

// Adds one contact (first-to-second convention, as above) through btManifoldResult, whose
// normal is on body1 and points towards body0.
void AddFirstToSecondContact(const ContactPatchPoint& p, bool first_is_body0,
                             btManifoldResult* result);

// Makes the manifold's points the patch's, each old point matched to a new one handing on its
// impulses (warm start); false (the manifold untouched) if neither end is within reach.
// first_is_body0: whether the patch's first shape is the result's body0.
bool ReplaceWithPatch(btPersistentManifold* manifold, const ContactPatch& patch,
                      bool first_is_body0, btManifoldResult* result);

// What btConvexConvexAlgorithm does for a convex pair with btDefaultCollisionConfiguration's
// penetration solver (EPA) and no perturbation: for overlapping cores and degenerate runs.
void BulletConvexFallback(const btPersistentManifold* manifold,
                          const btCollisionObjectWrapper* body0,
                          const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                          btManifoldResult* result);

// An algorithm placed in the dispatcher's pool, whose blocks have a fixed size that
// allocateCollisionAlgorithm does not check; on the heap if it does not fit (the dispatcher's
// freeCollisionAlgorithm returns either kind of block where it came from).
template <typename Algorithm, typename... Args>
btCollisionAlgorithm* NewPooledAlgorithm(btCollisionAlgorithmConstructionInfo& ci, Args&&... args) {
  auto* dispatcher = static_cast<btCollisionDispatcher*>(ci.m_dispatcher1);
  const int block =
      dispatcher->getCollisionConfiguration()->getCollisionAlgorithmPool()->getElementSize();
  constexpr int kSize = static_cast<int>(sizeof(Algorithm));
  void* memory =
      kSize <= block ? dispatcher->allocateCollisionAlgorithm(kSize) : btAlignedAlloc(kSize, 16);
  return new (memory) Algorithm(static_cast<Args&&>(args)...);
}

}  // namespace graspd::sim::detail
