// graspd/tests/sim/narrow_phase_test_support.h: what the tests of graspd's narrow phases
// (box_cylinder_collision_test.cpp, cylinder_cylinder_collision_test.cpp) share: random poses,
// Bullet's own GJK + EPA as the reference, exact supports and core distances to certify an
// answer by, and one processCollision through a dispatcher.
//
// Why shared: every narrow phase is checked the same way against the Bullet algorithm it
// replaces, so the reference and the harness must be the same for each.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail {

inline btTransform RandomPose(std::mt19937_64& rng, double spread) {
  std::normal_distribution<double> g(0.0, 1.0);
  btQuaternion q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return btTransform(q, btVector3(g(rng), g(rng), g(rng)) * spread);
}

// A cylinder along its frame's axis `up` (0, 1, 2: Bullet's btCylinderShapeX, btCylinderShape,
// btCylinderShapeZ) with the given margin.
inline std::unique_ptr<btCylinderShape> MakeCylinder(double radius, double half_height, int up,
                                                     double margin) {
  std::unique_ptr<btCylinderShape> c;
  if (up == 0) {
    c = std::make_unique<btCylinderShapeX>(btVector3(half_height, radius, radius));
  } else if (up == 1) {
    c = std::make_unique<btCylinderShape>(btVector3(radius, half_height, radius));
  } else {
    c = std::make_unique<btCylinderShapeZ>(btVector3(radius, radius, half_height));
  }
  c->setMargin(margin);
  return c;
}

struct Reference {
  bool has = false;
  btVector3 normal;  // on B, towards A
  btVector3 on_b;
  double distance = 0;
};

// Bullet's GJK + EPA (what btConvexConvexAlgorithm runs), A and B in the order given.
inline Reference Bullet(const btConvexShape& a, const btTransform& X_WA, const btConvexShape& b,
                        const btTransform& X_WB) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(&a, &b, &simplex, &epa);
  btGjkPairDetector::ClosestPointInput input;
  input.m_maximumDistanceSquared = 1e6;
  input.m_transformA = X_WA;
  input.m_transformB = X_WB;
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  Reference r;
  r.has = out.m_hasResult;
  r.normal = out.m_normalOnBInWorld;
  r.on_b = out.m_pointInWorld;
  r.distance = out.m_distance;
  return r;
}

// h_S(n): how far the shape (margin included) reaches along n, from its exact support.
inline double Reach(const btConvexShape& s, const btTransform& X_WS, const btVector3& n_W) {
  const btVector3 n_S = n_W * X_WS.getBasis();
  const btVector3 p_S = s.localGetSupportVertexWithoutMarginNonVirtual(n_S);
  return X_WS(p_S).dot(n_W) + s.getMargin();
}

// How far a point lies outside the cylinder's core (0 inside).
inline double OutsideCylinderCore(const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                  const btVector3& p_W) {
  const btVector3 p = X_WCyl.invXform(p_W);
  const int up = cylinder.getUpAxis();
  const int i = up == 0 ? 1 : 0;
  const int j = up == 2 ? 1 : 2;
  const btVector3& half = cylinder.getHalfExtentsWithoutMargin();
  const double dr = std::max(std::hypot(p[i], p[j]) - half[i], 0.0);
  const double dz = std::max(std::abs(p[up]) - half[up], 0.0);
  return std::hypot(dr, dz);
}

// Places `moved` along direction u from `fixed` so that Bullet's distance is `target` (Bullet
// only places: the narrow phase under test then answers for the pose).
inline btTransform PlaceAt(const btConvexShape& fixed, const btTransform& X_WFixed,
                           const btConvexShape& moved, btTransform X_WMoved, const btVector3& u,
                           double target) {
  double lo = 0.0;  // the centres together: deep overlap
  double hi = 1.0;  // far apart
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    X_WMoved.setOrigin(X_WFixed.getOrigin() + u * mid);
    (Bullet(moved, X_WMoved, fixed, X_WFixed).distance < target ? lo : hi) = mid;
  }
  X_WMoved.setOrigin(X_WFixed.getOrigin() + u * hi);
  return X_WMoved;
}

// A collision object holding a shape at a pose (the shape is not owned; Bullet's setter takes
// it non-const).
struct PlacedObject : btCollisionObject {
  PlacedObject(const btCollisionShape* shape, const btTransform& X_W) {
    setCollisionShape(const_cast<btCollisionShape*>(shape));
    setWorldTransform(X_W);
  }
};

// A dispatcher with, if `ours`, the narrow phase Algorithm registered (else Bullet's
// convex-convex algorithm answers), and one processCollision through it.
template <typename Algorithm>
struct DispatcherPair {
  std::unique_ptr<btDefaultCollisionConfiguration> config =
      std::make_unique<btDefaultCollisionConfiguration>();
  std::unique_ptr<btCollisionDispatcher> dispatcher =
      std::make_unique<btCollisionDispatcher>(config.get());
  typename Algorithm::CreateFunc create;
  const btCollisionObject* last_body0 = nullptr;  // the manifold's body0 (its points' A)
  explicit DispatcherPair(bool ours, bool patches = false) : create(patches) {
    if (ours) Algorithm::Register(dispatcher.get(), &create);
  }

  // One processCollision of body0 against body1; the manifold's points afterwards. With keep,
  // the algorithm *keep (found if null) is used and kept for the next call, its manifold with
  // it; else a new one is found and freed.
  std::vector<btManifoldPoint> Collide(btCollisionObject* o0, btCollisionObject* o1,
                                       btCollisionAlgorithm** keep = nullptr) {
    const btCollisionObjectWrapper w0(nullptr, o0->getCollisionShape(), o0, o0->getWorldTransform(),
                                      -1, -1);
    const btCollisionObjectWrapper w1(nullptr, o1->getCollisionShape(), o1, o1->getWorldTransform(),
                                      -1, -1);
    btCollisionAlgorithm* algorithm = keep != nullptr ? *keep : nullptr;
    if (algorithm == nullptr)
      algorithm = dispatcher->findAlgorithm(&w0, &w1, nullptr, BT_CONTACT_POINT_ALGORITHMS);
    btManifoldResult result(&w0, &w1);
    btDispatcherInfo info;
    algorithm->processCollision(&w0, &w1, info, &result);
    btManifoldArray manifolds;
    algorithm->getAllContactManifolds(manifolds);
    std::vector<btManifoldPoint> points;
    for (int m = 0; m < manifolds.size(); ++m) {
      last_body0 = manifolds[m]->getBody0();
      for (int i = 0; i < manifolds[m]->getNumContacts(); ++i)
        points.push_back(manifolds[m]->getContactPoint(i));
    }
    if (keep != nullptr) {
      *keep = algorithm;
    } else {
      algorithm->~btCollisionAlgorithm();
      dispatcher->freeCollisionAlgorithm(algorithm);
    }
    return points;
  }
};

}  // namespace graspd::sim::detail
