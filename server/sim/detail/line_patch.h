// graspd/server/sim/detail/line_patch.h: the line contact of a cylinder's side lying on a flat
// face of the other shape's core (a box face, a cylinder's cap), shared by the narrow phases'
// patches (box_cylinder_collision.cpp, cylinder_cylinder_collision.cpp).
//
// Why shared: a box face and a cap are both planes, and a cylinder's side on either touches
// along the same line, its generator nearest the plane; only the clipping of that line to the
// face (a rectangle, a disc) is the pair's own. The line's two ends are the patch
// (narrow_phase_manifold.h).
//
// Header-only: inlined into each patch. Internal to server/sim (includes Bullet).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "server/sim/detail/bullet.h"
#include "server/sim/detail/convex_gjk.h"
#include "server/sim/detail/narrow_phase_manifold.h"

namespace graspd::sim::detail::line_patch {

// The closest points' normal must be this close to a face's (cosine; 20 mrad) for a line
// patch: on the face's interior it is the face's normal exactly; at the face's edge (a box
// face's, a cap's rim) it turns away as the cylinder rolls over it (LineOnFace's consistency
// check then decides).
inline constexpr double kFlatCosine = 0.9998;
// The cylinder's axis must be at least this far from the face's normal (|cosine| at most): a
// steeper cylinder touches with its rim, which the closest point describes.
inline constexpr double kMaxAxisCosine = 0.5;
// A clipped contact line shorter than this (m) is a point.
inline constexpr double kMinPatchLength = 1e-4;
// The patch's nearest end must reproduce the closest distance to this (m), or the closest
// points are not where the patch assumes (e.g. beyond the face's edge, on the cap's rim).
inline constexpr double kPatchConsistency = 1e-6;

// A flat face of the first shape's core, in the first's frame: the plane sign x_k = offset,
// facing out along sign u_k.
struct CoreFace {
  int k = 2;
  double sign = 1.0;
  double offset = 0.0;

  btVector3 Normal() const {
    btVector3 f(0, 0, 0);
    f[k] = sign;
    return f;
  }
};

// The face along +-u_k at `offset` that the closest points' normal n_First (in the first's
// frame) lies along to kFlatCosine; false if it lies along neither.
inline bool FaceAlong(const btVector3& n_First, int k, double offset, CoreFace* face) {
  if (std::abs(n_First[k]) < kFlatCosine) return false;
  face->k = k;
  face->sign = n_First[k] < 0 ? -1.0 : 1.0;
  face->offset = offset;
  return true;
}

// A generator of a cylinder's core: base + t axis, base at the cylinder's mid-length.
struct Generator {
  btVector3 base;
  btVector3 axis;
};

// The generator of the cylinder's core nearest a plane with outward normal f (both in one
// frame): in every cross-section the point farthest along -f, so that each of its points has
// its exact gap to the plane. False if the cylinder stands steeper on the plane than
// kMaxAxisCosine.
inline bool GeneratorNearest(const gjk::CylinderCore& cylinder, const btVector3& f, Generator* g) {
  g->axis = cylinder.Axis();
  const double axis_cos = g->axis.dot(f);
  if (std::abs(axis_cos) > kMaxAxisCosine) return false;
  const btVector3 towards_plane = (-f + g->axis * axis_cos).normalized();
  g->base = cylinder.t + towards_plane * cylinder.radius;
  return true;
}

// The patch of the generator's part t0 <= t <= t1 (already clipped to the face) on the face:
// its two ends, each with the face's normal, its gap to the face's plane less both margins and
// its foot on the first's surface. Count 0 if the part is shorter than kMinPatchLength or its
// nearer end is not closest_distance away (to kPatchConsistency). The shapes keep their own
// types (a template, not btConvexShape&): their margins are then read as the pair's own code
// read them, which keeps the compiled arithmetic, and so the contacts, bit for bit the same.
template <typename FirstShape, typename SecondShape>
ContactPatch LineOnFace(const CoreFace& face, const Generator& line, double t0, double t1,
                        const FirstShape& first, const btTransform& X_WFirst,
                        const SecondShape& second, double closest_distance) {
  ContactPatch patch;
  if (t1 - t0 < kMinPatchLength) return patch;
  const double margins = first.getMargin() + second.getMargin();
  const btVector3 f = face.Normal();
  double nearest = 0;
  for (int end = 0; end < 2; ++end) {
    const btVector3 q = line.base + line.axis * (end == 0 ? t0 : t1);
    btVector3 on_face = q;
    on_face[face.k] = face.sign * face.offset;
    ContactPatchPoint& p = patch.points[static_cast<std::size_t>(end)];
    p.normal_W = X_WFirst.getBasis() * f;
    p.distance = face.sign * q[face.k] - face.offset - margins;
    p.on_first_W = X_WFirst(on_face + f * first.getMargin());
    nearest = end == 0 ? p.distance : std::min(nearest, p.distance);
  }
  if (std::abs(nearest - closest_distance) > kPatchConsistency) return patch;
  patch.count = 2;
  return patch;
}

}  // namespace graspd::sim::detail::line_patch
