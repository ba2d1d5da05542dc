// graspd/server/sim/detail/box_cylinder_collision.cpp: the box/cylinder narrow phase.
#include "server/sim/detail/box_cylinder_collision.h"

#include <algorithm>
#include <cmath>

#include "server/sim/detail/convex_gjk.h"

namespace graspd::sim::detail {
namespace {

using gjk::BoxSupport;
using gjk::Combine;
using gjk::CylinderCore;
using gjk::Gjk;
using gjk::GjkRun;
using gjk::kInterior;
using gjk::kTouchingCores;
using gjk::MakeCylinderCore;

// The closest points' normal must be this close to a box face's (cosine; 20 mrad) for a line
// patch: on the face's interior it is the face's normal exactly; at the face's edge it turns
// away as the cylinder rolls over the edge (the patch's own check below then decides).
constexpr double kFaceCosine = 0.9998;
// The cylinder's axis must be at least this far from the face normal (|cosine| at most): a
// steeper cylinder touches with its rim, which the closest point describes.
constexpr double kMaxAxisCosine = 0.5;
// A box edge must be this close to parallel to the cylinder's axis (cosine; 50 mrad) for an
// edge patch.
constexpr double kEdgeParallelCosine = 0.99875;
// A coordinate of the box's closest point within this (relative) of the half extent is on the
// core's boundary.
constexpr double kOnBound = 1e-12;
// A clipped contact line shorter than this (m) is a point.
constexpr double kMinPatchLength = 1e-4;
// The patch's nearest end must reproduce the closest distance to this (m), or the closest
// points are not where the patch assumes (e.g. beyond the face's edge).
constexpr double kPatchConsistency = 1e-6;

}  // namespace

BoxCylinderClosest BoxCylinderDistance(const btBoxShape& box, const btTransform& X_WBox,
                                       const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                       double max_distance, btVector3* axis_Box) {
  BoxCylinderClosest out;
  const CylinderCore cyl = MakeCylinderCore(X_WBox, cylinder, X_WCyl);
  const btVector3& e = box.getHalfExtentsWithoutMargin();
  const double margins = box.getMargin() + cylinder.getMargin();
  const double max_core = max_distance + margins;
  const auto finish = [&](const btVector3& n_Box, const btVector3& on_core, double core) {
    *axis_Box = n_Box;
    out.distance = core - margins;
    if (out.distance > max_distance) {
      out.status = BoxCylinderClosest::Status::kBeyond;
      return out;
    }
    out.status = BoxCylinderClosest::Status::kContact;
    out.normal_W = X_WBox.getBasis() * n_Box;
    out.on_box_W = X_WBox(on_core + n_Box * box.getMargin());
    return out;
  };

  // First the box against the cylinder's axis segment: two polytopes, for which GJK ends
  // exactly in a few iterations. When the segment's closest point is inside it (not an end),
  // the cylinder's side is nearest and the distance is the segment's less the radius, exactly.
  // (Only near the rim or a cap does the curved GJK below run.)
  const btVector3 axis = cyl.Axis();
  const auto box_support = [&](const btVector3& d) { return BoxSupport(e, d); };
  const GjkRun side = Gjk([&](const btVector3& d) { return cyl.AxisSupport(d); }, box_support,
                          *axis_Box, max_core + cyl.radius);
  out.iterations = side.iterations;
  if (side.status == GjkRun::kBeyond) {
    // The capsule around the segment holds the cylinder: beyond it, beyond the cylinder.
    *axis_Box = side.v;
    out.status = BoxCylinderClosest::Status::kBeyond;
    return out;
  }
  if (side.status == GjkRun::kContact) {
    const btVector3 on_axis = Combine(side.s, side.s.a);
    const double axial = (on_axis - cyl.t).dot(axis);
    const double to_axis = std::sqrt(side.vv);
    if (std::abs(axial) < cyl.half_height - kInterior && to_axis > cyl.radius + kTouchingCores) {
      return finish(side.v / to_axis, Combine(side.s, side.s.b), to_axis - cyl.radius);
    }
  }

  const GjkRun run =
      Gjk([&](const btVector3& d) { return cyl.Support(d); }, box_support, *axis_Box, max_core);
  out.iterations += run.iterations;
  if (run.status == GjkRun::kBeyond) {
    *axis_Box = run.v;
    out.status = BoxCylinderClosest::Status::kBeyond;
    return out;
  }
  if (run.status == GjkRun::kOverlap) return out;
  const double core = std::sqrt(run.vv);
  return finish(run.v / core, Combine(run.s, run.s.b), core);
}

BoxCylinderPatch BoxCylinderSidePatch(const btBoxShape& box, const btTransform& X_WBox,
                                      const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                      const BoxCylinderClosest& closest) {
  BoxCylinderPatch patch;
  if (closest.status != BoxCylinderClosest::Status::kContact) return patch;
  const btVector3 n_Box = closest.normal_W * X_WBox.getBasis();  // R^T n_W
  const int k = n_Box.absolute().maxAxis();
  if (std::abs(n_Box[k]) < kFaceCosine) return patch;
  const double sign = n_Box[k] < 0 ? -1.0 : 1.0;
  btVector3 f(0, 0, 0);
  f[k] = sign;  // the face's outward normal
  const CylinderCore cyl = MakeCylinderCore(X_WBox, cylinder, X_WCyl);
  const btVector3 axis = cyl.Axis();
  const double axis_cos = axis.dot(f);
  if (std::abs(axis_cos) > kMaxAxisCosine) return patch;
  // The cylinder's generator nearest the face: in every cross-section the point farthest
  // along -f, so each of its points has its exact gap to the face's plane.
  const btVector3 towards_face = (-f + axis * axis_cos).normalized();
  const btVector3 base = cyl.t + towards_face * cyl.radius;
  const btVector3& e = box.getHalfExtentsWithoutMargin();
  double t0 = -cyl.half_height;
  double t1 = cyl.half_height;
  for (int i = 0; i < 3; ++i) {
    if (i == k) continue;
    // |base_i + t axis_i| <= e_i
    if (std::abs(axis[i]) < 1e-12) {
      if (std::abs(base[i]) > e[i]) return patch;
      continue;
    }
    double lo = (-e[i] - base[i]) / axis[i];
    double hi = (e[i] - base[i]) / axis[i];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  if (t1 - t0 < kMinPatchLength) return patch;
  const double margins = box.getMargin() + cylinder.getMargin();
  double nearest = 0;
  for (int end = 0; end < 2; ++end) {
    const btVector3 q = base + axis * (end == 0 ? t0 : t1);
    btVector3 on_face = q;
    on_face[k] = sign * e[k];
    BoxCylinderPatchPoint& p = patch.points[static_cast<std::size_t>(end)];
    p.normal_W = X_WBox.getBasis() * f;
    p.distance = sign * q[k] - e[k] - margins;
    p.on_first_W = X_WBox(on_face + f * box.getMargin());
    nearest = end == 0 ? p.distance : std::min(nearest, p.distance);
  }
  if (std::abs(nearest - closest.distance) > kPatchConsistency) return patch;
  patch.count = 2;
  return patch;
}

BoxCylinderPatch BoxCylinderEdgePatch(const btBoxShape& box, const btTransform& X_WBox,
                                      const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                      const BoxCylinderClosest& closest) {
  BoxCylinderPatch patch;
  if (closest.status != BoxCylinderClosest::Status::kContact) return patch;
  // The edge direction nearest the cylinder's axis must be nearly parallel to it, and the
  // closest point on the box's core on such an edge (or at its corner): its other two
  // coordinates at the core's bounds (GJK combines the box's corners, so they are exact).
  const CylinderCore cyl = MakeCylinderCore(X_WBox, cylinder, X_WCyl);
  const btVector3 axis = cyl.Axis();
  const int k = axis.absolute().maxAxis();
  if (std::abs(axis[k]) < kEdgeParallelCosine) return patch;
  const btVector3 n_Box = closest.normal_W * X_WBox.getBasis();  // R^T n_W
  const btVector3 p = X_WBox.invXform(closest.on_box_W) - n_Box * box.getMargin();
  const btVector3& e = box.getHalfExtentsWithoutMargin();
  for (int i = 0; i < 3; ++i) {
    if (i != k && std::abs(std::abs(p[i]) - e[i]) > kOnBound * e[i]) return patch;
  }
  // The edge, q(t) = start + t u_k, clipped to the box and to the cylinder's side.
  btVector3 start = p;
  start[k] = 0;
  const double s0 = (start - cyl.t).dot(axis);
  double lo = (-cyl.half_height - s0) / axis[k];
  double hi = (cyl.half_height - s0) / axis[k];
  if (lo > hi) std::swap(lo, hi);
  const double t0 = std::max(-e[k], lo);
  const double t1 = std::min(e[k], hi);
  if (t1 - t0 < kMinPatchLength) return patch;
  const double margins = box.getMargin() + cylinder.getMargin();
  double nearest = 0;
  for (int end = 0; end < 2; ++end) {
    btVector3 q = start;
    q[k] = end == 0 ? t0 : t1;
    // The cylinder's nearest point to q lies on its side, straight out from the axis.
    const btVector3 d = q - cyl.t;
    const btVector3 radial = d - axis * d.dot(axis);
    const double reach = radial.length();
    if (!(reach > cyl.radius)) return patch;  // the edge pierces the core: GJK's point
    const btVector3 n = -radial / reach;      // from the box towards the cylinder
    BoxCylinderPatchPoint& out = patch.points[static_cast<std::size_t>(end)];
    out.normal_W = X_WBox.getBasis() * n;
    out.distance = reach - cyl.radius - margins;
    out.on_first_W = X_WBox(q + n * box.getMargin());
    nearest = end == 0 ? out.distance : std::min(nearest, out.distance);
  }
  if (std::abs(nearest - closest.distance) > kPatchConsistency) return patch;
  patch.count = 2;
  return patch;
}

BoxCylinderCollisionAlgorithm::BoxCylinderCollisionAlgorithm(
    btPersistentManifold* manifold, const btCollisionAlgorithmConstructionInfo& ci,
    const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1, bool patches)
    : btActivatingCollisionAlgorithm(ci, body0, body1),
      manifold_(manifold),
      own_manifold_(false),
      patches_(patches),
      axis_Box_(0, 1, 0) {}

BoxCylinderCollisionAlgorithm::~BoxCylinderCollisionAlgorithm() {
  if (own_manifold_ && manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
}

void BoxCylinderCollisionAlgorithm::processCollision(const btCollisionObjectWrapper* body0,
                                                     const btCollisionObjectWrapper* body1,
                                                     const btDispatcherInfo& info,
                                                     btManifoldResult* result) {
  if (manifold_ == nullptr) {
    manifold_ =
        m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
    own_manifold_ = true;
  }
  result->setPersistentManifold(manifold_);

  const bool box_is_body0 = body0->getCollisionShape()->getShapeType() == BOX_SHAPE_PROXYTYPE;
  const btCollisionObjectWrapper* box_wrap = box_is_body0 ? body0 : body1;
  const btCollisionObjectWrapper* cyl_wrap = box_is_body0 ? body1 : body0;
  const auto& box = *static_cast<const btBoxShape*>(box_wrap->getCollisionShape());
  const auto& cylinder = *static_cast<const btCylinderShape*>(cyl_wrap->getCollisionShape());
  const btTransform& X_WBox = box_wrap->getWorldTransform();
  const btTransform& X_WCyl = cyl_wrap->getWorldTransform();
  if (!have_axis_) {
    // The first search direction: from the box's centre to the cylinder's.
    axis_Box_ = X_WBox.invXform(X_WCyl.getOrigin());
    if (axis_Box_.fuzzyZero()) axis_Box_ = btVector3(0, 1, 0);
    have_axis_ = true;
  }
  const double max_distance =
      manifold_->getContactBreakingThreshold() + result->m_closestPointDistanceThreshold;
  const BoxCylinderClosest closest =
      BoxCylinderDistance(box, X_WBox, cylinder, X_WCyl, max_distance, &axis_Box_);
  switch (closest.status) {
    case BoxCylinderClosest::Status::kBeyond:
      break;
    case BoxCylinderClosest::Status::kOverlap:
      BulletConvexFallback(manifold_, body0, body1, info, result);
      break;
    case BoxCylinderClosest::Status::kContact: {
      BoxCylinderPatch patch;
      if (patches_) {
        patch = BoxCylinderSidePatch(box, X_WBox, cylinder, X_WCyl, closest);
        if (patch.count == 0) patch = BoxCylinderEdgePatch(box, X_WBox, cylinder, X_WCyl, closest);
      }
      if (patch.count == 2 && ReplaceWithPatch(manifold_, patch, box_is_body0, result)) {
        // the manifold holds the patch
      } else {
        AddFirstToSecondContact({closest.normal_W, closest.on_box_W, closest.distance},
                                box_is_body0, result);
      }
      break;
    }
  }
  if (own_manifold_) result->refreshContactPoints();
}

btScalar BoxCylinderCollisionAlgorithm::calculateTimeOfImpact(btCollisionObject*,
                                                              btCollisionObject*,
                                                              const btDispatcherInfo&,
                                                              btManifoldResult*) {
  return btScalar(1);  // no continuous collision detection in graspd's worlds
}

void BoxCylinderCollisionAlgorithm::getAllContactManifolds(btManifoldArray& manifolds) {
  if (manifold_ != nullptr && own_manifold_) manifolds.push_back(manifold_);
}

btCollisionAlgorithm* BoxCylinderCollisionAlgorithm::CreateFunc::CreateCollisionAlgorithm(
    btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* body0,
    const btCollisionObjectWrapper* body1) {
  return NewPooledAlgorithm<BoxCylinderCollisionAlgorithm>(ci, ci.m_manifold, ci, body0, body1,
                                                           patches);
}

void BoxCylinderCollisionAlgorithm::Register(btCollisionDispatcher* dispatcher,
                                             CreateFunc* create) {
  dispatcher->registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE, create);
  dispatcher->registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE, create);
}

}  // namespace graspd::sim::detail
