// graspd/server/sim/detail/cylinder_cylinder_collision.cpp: the cylinder/cylinder narrow phase.
#include "server/sim/detail/cylinder_cylinder_collision.h"

#include <algorithm>
#include <cmath>

#include "server/sim/detail/convex_gjk.h"
#include "server/sim/detail/line_patch.h"

namespace graspd::sim::detail {
namespace {

using gjk::Combine;
using gjk::CylinderCore;
using gjk::Gjk;
using gjk::GjkRun;
using gjk::kInterior;
using gjk::kTouchingCores;
using gjk::MakeCylinderCore;
using line_patch::CoreFace;
using line_patch::FaceAlong;
using line_patch::Generator;
using line_patch::GeneratorNearest;
using line_patch::kFlatCosine;
using line_patch::LineOnFace;

// GJK on a cylinder's rim (the palm's, tilted a little against the object's side: the usual
// case) converges only linearly; stopping at 10 nm rather than convex_gjk.h's 0.1 nm cuts
// the pair's cost by a fifth in the cylinder lift (7.3M to 5.9M instructions a trial, 15.5
// iterations a call at 0.1 nm). 10 nm is far below the margins (0.5 and 1 mm) and the
// penetration the solver leaves; it bounds the normal's error on the rim to about
// sqrt(2 * 10 nm / 44.5 mm) = 0.7 mrad.
constexpr double kTolerance = 1e-8;

// The closest points of two segments c_a + u_a s (|s| <= h_a) and c_b + u_b t (|t| <= h_b),
// u_a and u_b unit (Ericson, Real-Time Collision Detection 5.1.9, centred).
struct SegmentParameters {
  double s = 0;
  double t = 0;
};
SegmentParameters ClosestOfSegments(const btVector3& c_a, const btVector3& u_a, double h_a,
                                    const btVector3& c_b, const btVector3& u_b, double h_b) {
  const btVector3 r = c_a - c_b;
  const double b = u_a.dot(u_b);
  const double c = u_a.dot(r);
  const double f = u_b.dot(r);
  const double denom = 1 - b * b;
  SegmentParameters p;
  // Parallel axes: any s is as good; the middle, then clamped through t as below.
  p.s = denom > 1e-12 ? std::clamp((b * f - c) / denom, -h_a, h_a) : 0.0;
  p.t = f + b * p.s;
  if (p.t < -h_b || p.t > h_b) {
    p.t = std::clamp(p.t, -h_b, h_b);
    p.s = std::clamp(b * p.t - c, -h_a, h_a);
  }
  return p;
}

// The lowest generator of cylinder `other` towards the cap plane of `cap` (its outward
// normal f), clipped to the cap's disc and to the other's length: false if it misses the disc
// or `other` stands too steep on the cap. Both in one frame; f is the cap's axis or its
// opposite.
struct ClippedGenerator {
  Generator line;
  double t0 = 0, t1 = 0;
};
bool ClipGeneratorToCap(const CylinderCore& cap, const btVector3& f, const CylinderCore& other,
                        ClippedGenerator* g) {
  if (!GeneratorNearest(other, f, &g->line)) return false;
  // |radial(base + t axis)| <= radius: a quadratic in t (the radial part of the axis has
  // length^2 >= 1 - line_patch::kMaxAxisCosine^2).
  const btVector3 u = cap.Axis();
  const btVector3 base = g->line.base - cap.t;
  const btVector3 base_radial = base - u * base.dot(u);
  const btVector3 axis_radial = g->line.axis - u * g->line.axis.dot(u);
  const double qa = axis_radial.length2();
  const double qb = base_radial.dot(axis_radial);
  const double qc = base_radial.length2() - cap.radius * cap.radius;
  const double disc = qb * qb - qa * qc;
  if (!(disc > 0)) return false;
  const double root = std::sqrt(disc);
  g->t0 = std::max(-other.half_height, (-qb - root) / qa);
  g->t1 = std::min(other.half_height, (-qb + root) / qa);
  return g->t1 > g->t0;
}

// Turns the closest points of a cylinder's cap on the other's side, computed with the other as
// the first shape, round: from `first` (B) to A first.
ContactPatch Reversed(const ContactPatch& patch) {
  ContactPatch out = patch;
  for (ContactPatchPoint& p : out.points) {
    p.on_first_W = p.on_first_W + p.normal_W * p.distance;
    p.normal_W = -p.normal_W;
  }
  return out;
}

}  // namespace

CylinderCylinderClosest CylinderCylinderDistance(const btCylinderShape& a, const btTransform& X_WA,
                                                 const btCylinderShape& b, const btTransform& X_WB,
                                                 double max_distance, btVector3* axis_A) {
  using Route = CylinderCylinderClosest::Route;
  using Status = CylinderCylinderClosest::Status;
  CylinderCylinderClosest out;
  // Everything in A's frame: A's core at the origin along its up axis, B's placed.
  const CylinderCore ca = MakeCylinderCore(X_WA, a, X_WA);
  const CylinderCore cb = MakeCylinderCore(X_WA, b, X_WB);
  const double margins = a.getMargin() + b.getMargin();
  const double max_core = max_distance + margins;
  const auto finish = [&](Route route, const btVector3& n_A, const btVector3& on_core,
                          double core) {
    *axis_A = n_A;
    out.distance = core - margins;
    if (out.distance > max_distance) {
      out.status = Status::kBeyond;
      return out;
    }
    out.status = Status::kContact;
    out.route = route;
    out.normal_W = X_WA.getBasis() * n_A;
    out.on_first_W = X_WA(on_core + n_A * a.getMargin());
    return out;
  };
  const auto beyond = [&](const btVector3& v) {
    *axis_A = v;
    out.status = Status::kBeyond;
    return out;
  };

  // A cap on the other (the palm's on the object: the usual case, tried when the last normal
  // was a cap's). f, the cap's outward normal, separates: the other's lowest point along f is
  // at most its distance from the cap's plane. If that lowest point lies over the disc, it is
  // exactly so far from the cap: the distance, with f as the normal. (Where the other's side
  // is level with the plane, its lowest generator clipped to the disc stands for the point.)
  const double axis_length = axis_A->length();
  const auto cap_on = [&](const CylinderCore& cap, const CylinderCore& other, bool cap_is_a,
                          double* core, btVector3* f_out, btVector3* on_other) {
    const btVector3 u = cap.Axis();
    const double cosine = axis_A->dot(u) / axis_length;
    if (std::abs(cosine) < kFlatCosine) return false;  // as for a patch (line_patch.h)
    // A's cap faces B along the axis (+), B's faces A against it (-).
    const btVector3 f = (cosine > 0) == cap_is_a ? u : -u;
    btVector3 q = other.Support(-f);
    const double lowest = f.dot(q);
    ClippedGenerator g;
    if (ClipGeneratorToCap(cap, f, other, &g)) {
      const btVector3 q0 = g.line.base + g.line.axis * g.t0;
      const btVector3 q1 = g.line.base + g.line.axis * g.t1;
      // The lower end; on a level generator (both as low) its middle, inside the disc.
      const double dh = f.dot(q1) - f.dot(q0);
      q = std::abs(dh) <= kTolerance ? (q0 + q1) * 0.5 : (dh > 0 ? q0 : q1);
    }
    const btVector3 rel = q - cap.t;
    const double height = rel.dot(f);
    if (!(height - lowest <= kTolerance)) return false;
    if ((rel - f * height).length2() > cap.radius * cap.radius) return false;  // past the rim
    *core = height - cap.half_height;
    if (!(*core > kTouchingCores)) return false;
    *f_out = f;
    *on_other = q;
    return true;
  };
  double cap_core = 0;
  btVector3 f;
  btVector3 q;
  if (axis_length > 0) {
    if (cap_on(ca, cb, /*cap_is_a=*/true, &cap_core, &f, &q))
      return finish(Route::kCapOfA, f, q - f * cap_core, cap_core);
    if (cap_on(cb, ca, /*cap_is_a=*/false, &cap_core, &f, &q))
      return finish(Route::kCapOfB, -f, q, cap_core);
  }

  // The sides: the axis segments' closest points, if inside both, are the nearest axis points
  // of the cylinders' sides, and the capsules around the segments (which hold the cylinders)
  // are then exactly as far apart as the cylinders.
  const btVector3 ua = ca.Axis();
  const btVector3 ub = cb.Axis();
  const SegmentParameters st =
      ClosestOfSegments(ca.t, ua, ca.half_height, cb.t, ub, cb.half_height);
  const btVector3 pa = ca.t + ua * st.s;
  const btVector3 pb = cb.t + ub * st.t;
  const btVector3 ab = pb - pa;
  const double axes = ab.length();
  if (axes - ca.radius - cb.radius > max_core) return beyond(ab);  // the capsules are apart
  if (std::abs(st.s) < ca.half_height - kInterior && std::abs(st.t) < cb.half_height - kInterior &&
      axes > ca.radius + cb.radius + kTouchingCores) {
    const btVector3 n = ab / axes;
    return finish(Route::kSides, n, pa + n * ca.radius, axes - ca.radius - cb.radius);
  }

  // B's side (e.g. the object's, under the palm's cap): GJK between A and B's axis segment.
  // (GJK's A is the set the normal points to: B here.)
  const auto a_support = [&](const btVector3& d) { return ca.Support(d); };
  const auto b_support = [&](const btVector3& d) { return cb.Support(d); };
  const GjkRun side_b = Gjk([&](const btVector3& d) { return cb.AxisSupport(d); }, a_support,
                            *axis_A, max_core + cb.radius, kTolerance);
  out.iterations = side_b.iterations;
  if (side_b.status == GjkRun::kBeyond) return beyond(side_b.v);
  if (side_b.status == GjkRun::kContact) {
    const double to_axis = std::sqrt(side_b.vv);
    if (cb.SideIsNearest(Combine(side_b.s, side_b.s.a), to_axis)) {
      return finish(Route::kSideOfB, side_b.v / to_axis, Combine(side_b.s, side_b.s.b),
                    to_axis - cb.radius);
    }
  }

  // A's side: GJK between A's axis segment and B.
  const GjkRun side_a = Gjk(
      b_support, [&](const btVector3& d) { return ca.AxisSupport(d); }, *axis_A,
      max_core + ca.radius, kTolerance);
  out.iterations += side_a.iterations;
  if (side_a.status == GjkRun::kBeyond) return beyond(side_a.v);
  if (side_a.status == GjkRun::kContact) {
    const btVector3 on_axis = Combine(side_a.s, side_a.s.b);
    const double to_axis = std::sqrt(side_a.vv);
    if (ca.SideIsNearest(on_axis, to_axis)) {
      const btVector3 n = side_a.v / to_axis;
      return finish(Route::kSideOfA, n, on_axis + n * ca.radius, to_axis - ca.radius);
    }
  }

  // A rim or cap against a rim or cap: GJK on both cylinders.
  const GjkRun run = Gjk(b_support, a_support, *axis_A, max_core, kTolerance);
  out.iterations += run.iterations;
  if (run.status == GjkRun::kBeyond) return beyond(run.v);
  if (run.status == GjkRun::kOverlap) return out;
  const double core = std::sqrt(run.vv);
  return finish(Route::kGeneral, run.v / core, Combine(run.s, run.s.b), core);
}

ContactPatch CylinderCapOnSidePatch(const btCylinderShape& a, const btTransform& X_WA,
                                    const btCylinderShape& b, const btTransform& X_WB,
                                    const CylinderCylinderClosest& closest) {
  ContactPatch patch;
  if (closest.status != CylinderCylinderClosest::Status::kContact) return patch;
  const CylinderCore ca = MakeCylinderCore(X_WA, a, X_WA);
  const btVector3 n_A = closest.normal_W * X_WA.getBasis();  // R^T n_W
  CoreFace cap;
  if (!FaceAlong(n_A, ca.up, ca.half_height, &cap)) return patch;
  const CylinderCore cb = MakeCylinderCore(X_WA, b, X_WB);
  ClippedGenerator g;
  if (!ClipGeneratorToCap(ca, cap.Normal(), cb, &g)) return patch;
  return LineOnFace(cap, g.line, g.t0, g.t1, a, X_WA, b, closest.distance);
}

ContactPatch CylinderCylinderPair::Patch(const btCylinderShape& a, const btTransform& X_WA,
                                         const btCylinderShape& b, const btTransform& X_WB,
                                         const CylinderCylinderClosest& closest) {
  const ContactPatch a_on_b = CylinderCapOnSidePatch(a, X_WA, b, X_WB, closest);
  if (a_on_b.count != 0) return a_on_b;
  // B's cap on A's side: the same with B first.
  CylinderCylinderClosest from_b = closest;
  from_b.normal_W = -closest.normal_W;
  from_b.on_first_W = closest.on_first_W + closest.normal_W * closest.distance;
  return Reversed(CylinderCapOnSidePatch(b, X_WB, a, X_WA, from_b));
}

template class NarrowPhaseAlgorithm<CylinderCylinderPair>;

}  // namespace graspd::sim::detail
