// graspd/server/sim/detail/box_cylinder_collision.cpp: the box/cylinder narrow phase.
#include "server/sim/detail/box_cylinder_collision.h"

#include <algorithm>
#include <cmath>

#include "server/sim/detail/convex_gjk.h"
#include "server/sim/detail/line_patch.h"

namespace graspd::sim::detail {
namespace {

using gjk::BoxSupport;
using gjk::Combine;
using gjk::CylinderCore;
using gjk::Gjk;
using gjk::GjkRun;
using gjk::MakeCylinderCore;
using line_patch::CoreFace;
using line_patch::FaceAlong;
using line_patch::Generator;
using line_patch::GeneratorNearest;
using line_patch::kMinPatchLength;
using line_patch::kPatchConsistency;
using line_patch::LineOnFace;

// A box edge must be this close to parallel to the cylinder's axis (cosine; 50 mrad) for an
// edge patch.
constexpr double kEdgeParallelCosine = 0.99875;
// A coordinate of the box's closest point within this (relative) of the half extent is on the
// core's boundary.
constexpr double kOnBound = 1e-12;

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
    out.on_first_W = X_WBox(on_core + n_Box * box.getMargin());
    return out;
  };

  // First the box against the cylinder's axis segment: two polytopes, for which GJK ends
  // exactly in a few iterations. When the segment's closest point is inside it (not an end),
  // the cylinder's side is nearest and the distance is the segment's less the radius, exactly.
  // (Only near the rim or a cap does the curved GJK below run.)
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
    const double to_axis = std::sqrt(side.vv);
    if (cyl.SideIsNearest(Combine(side.s, side.s.a), to_axis)) {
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

ContactPatch BoxCylinderSidePatch(const btBoxShape& box, const btTransform& X_WBox,
                                  const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                  const BoxCylinderClosest& closest) {
  ContactPatch patch;
  if (closest.status != BoxCylinderClosest::Status::kContact) return patch;
  const btVector3 n_Box = closest.normal_W * X_WBox.getBasis();  // R^T n_W
  const int k = n_Box.absolute().maxAxis();
  const btVector3& e = box.getHalfExtentsWithoutMargin();
  CoreFace face;
  if (!FaceAlong(n_Box, k, e[k], &face)) return patch;
  const CylinderCore cyl = MakeCylinderCore(X_WBox, cylinder, X_WCyl);
  Generator g;
  if (!GeneratorNearest(cyl, face.Normal(), &g)) return patch;
  // The generator clipped to the face's rectangle.
  double t0 = -cyl.half_height;
  double t1 = cyl.half_height;
  for (int i = 0; i < 3; ++i) {
    if (i == k) continue;
    // |base_i + t axis_i| <= e_i
    if (std::abs(g.axis[i]) < 1e-12) {
      if (std::abs(g.base[i]) > e[i]) return patch;
      continue;
    }
    double lo = (-e[i] - g.base[i]) / g.axis[i];
    double hi = (e[i] - g.base[i]) / g.axis[i];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
  }
  return LineOnFace(face, g, t0, t1, box, X_WBox, cylinder, closest.distance);
}

ContactPatch BoxCylinderEdgePatch(const btBoxShape& box, const btTransform& X_WBox,
                                  const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                  const BoxCylinderClosest& closest) {
  ContactPatch patch;
  if (closest.status != BoxCylinderClosest::Status::kContact) return patch;
  // The edge direction nearest the cylinder's axis must be nearly parallel to it, and the
  // closest point on the box's core on such an edge (or at its corner): its other two
  // coordinates at the core's bounds (GJK combines the box's corners, so they are exact).
  const CylinderCore cyl = MakeCylinderCore(X_WBox, cylinder, X_WCyl);
  const btVector3 axis = cyl.Axis();
  const int k = axis.absolute().maxAxis();
  if (std::abs(axis[k]) < kEdgeParallelCosine) return patch;
  const btVector3 n_Box = closest.normal_W * X_WBox.getBasis();  // R^T n_W
  const btVector3 p = X_WBox.invXform(closest.on_first_W) - n_Box * box.getMargin();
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
    ContactPatchPoint& out = patch.points[static_cast<std::size_t>(end)];
    out.normal_W = X_WBox.getBasis() * n;
    out.distance = reach - cyl.radius - margins;
    out.on_first_W = X_WBox(q + n * box.getMargin());
    nearest = end == 0 ? out.distance : std::min(nearest, out.distance);
  }
  if (std::abs(nearest - closest.distance) > kPatchConsistency) return patch;
  patch.count = 2;
  return patch;
}

ContactPatch BoxCylinderPair::Patch(const btBoxShape& box, const btTransform& X_WBox,
                                    const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                    const BoxCylinderClosest& closest) {
  const ContactPatch side = BoxCylinderSidePatch(box, X_WBox, cylinder, X_WCyl, closest);
  if (side.count != 0) return side;
  return BoxCylinderEdgePatch(box, X_WBox, cylinder, X_WCyl, closest);
}

template class NarrowPhaseAlgorithm<BoxCylinderPair>;

}  // namespace graspd::sim::detail
