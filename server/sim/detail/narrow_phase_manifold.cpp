// graspd/server/sim/detail/narrow_phase_manifold.cpp: the manifold handling of graspd's
// narrow phases.
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail {

void AddFirstToSecondContact(const ContactPatchPoint& p, bool first_is_body0,
                             btManifoldResult* result) {
  if (first_is_body0) {
    // Bullet's normal is on body1 (the second shape here), pointing towards body0.
    result->addContactPoint(-p.normal_W, p.on_first_W + p.normal_W * p.distance, p.distance);
  } else {
    result->addContactPoint(p.normal_W, p.on_first_W, p.distance);
  }
}

bool ReplaceWithPatch(btPersistentManifold* manifold, const ContactPatch& patch,
                      bool first_is_body0, btManifoldResult* result) {
  // The patch's points in btManifoldResult's terms: normal on body1, point on body1, depth.
  struct Point {
    btVector3 normal, on_b, local_a;
    double depth;
  };
  std::array<Point, 2> points;
  int count = 0;
  const double threshold = manifold->getContactBreakingThreshold();
  // btManifoldResult::addContactPoint stores point A in the frame of the manifold's body0.
  const bool swapped = manifold->getBody0() != result->getBody0Internal();
  const btTransform& X_WA = (swapped ? result->getBody1Wrap() : result->getBody0Wrap())
                                ->getCollisionObject()
                                ->getWorldTransform();
  for (const ContactPatchPoint& p : patch.points) {
    if (p.distance > threshold) continue;  // addContactPoint would refuse it
    Point& q = points[static_cast<std::size_t>(count++)];
    q.depth = p.distance;
    if (first_is_body0) {
      q.normal = -p.normal_W;
      q.on_b = p.on_first_W + p.normal_W * p.distance;
    } else {
      q.normal = p.normal_W;
      q.on_b = p.on_first_W;
    }
    q.local_a = X_WA.invXform(q.on_b + q.normal * q.depth);
  }
  if (count == 0) return false;  // both ends just beyond reach: the closest point decides
  // Of the old points keep only those the new ones will replace (their nearest within the
  // breaking threshold, as btPersistentManifold::getCacheEntry matches): they hand on their
  // impulses to warm-start the solver. The rest describe a contact that is no longer there.
  std::array<bool, MANIFOLD_CACHE_SIZE> keep{};
  for (int i = 0; i < count; ++i) {
    double best = threshold * threshold;
    int nearest = -1;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      const double d2 =
          (manifold->getContactPoint(j).m_localPointA - points[static_cast<std::size_t>(i)].local_a)
              .length2();
      if (d2 < best) {
        best = d2;
        nearest = j;
      }
    }
    if (nearest >= 0) keep[static_cast<std::size_t>(nearest)] = true;
  }
  for (int j = manifold->getNumContacts() - 1; j >= 0; --j) {
    if (!keep[static_cast<std::size_t>(j)]) manifold->removeContactPoint(j);
  }
  for (int i = 0; i < count; ++i) {
    const Point& q = points[static_cast<std::size_t>(i)];
    result->addContactPoint(q.normal, q.on_b, q.depth);
  }
  // Two new points may share a nearest old one: drop any old point left unreplaced.
  for (int j = manifold->getNumContacts() - 1; j >= 0; --j) {
    const btManifoldPoint& m = manifold->getContactPoint(j);
    bool current = false;
    for (int i = 0; i < count && !current; ++i) {
      const Point& q = points[static_cast<std::size_t>(i)];
      current = m.m_positionWorldOnB == q.on_b && m.m_distance1 == q.depth;
    }
    if (!current) manifold->removeContactPoint(j);
  }
  return true;
}

void BulletConvexFallback(const btPersistentManifold* manifold,
                          const btCollisionObjectWrapper* body0,
                          const btCollisionObjectWrapper* body1, const btDispatcherInfo& info,
                          btManifoldResult* result) {
  const auto* shape0 = static_cast<const btConvexShape*>(body0->getCollisionShape());
  const auto* shape1 = static_cast<const btConvexShape*>(body1->getCollisionShape());
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(shape0, shape1, &simplex, &epa);
  btGjkPairDetector::ClosestPointInput input;
  const double reach = shape0->getMargin() + shape1->getMargin() +
                       manifold->getContactBreakingThreshold() +
                       result->m_closestPointDistanceThreshold;
  input.m_maximumDistanceSquared = reach * reach;
  input.m_transformA = body0->getWorldTransform();
  input.m_transformB = body1->getWorldTransform();
  gjk.getClosestPoints(input, *result, info.m_debugDraw);
}

}  // namespace graspd::sim::detail
