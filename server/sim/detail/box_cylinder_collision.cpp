// graspd/server/sim/detail/box_cylinder_collision.cpp: the box/cylinder narrow phase.
#include "server/sim/detail/box_cylinder_collision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>

namespace graspd::sim::detail {
namespace {

// GJK stops once the distance is known to this (m): far below the shapes' margins (0.5 and
// 1 mm) or anything the solver resolves. Between polytopes (the box and the cylinder's axis)
// GJK ends exactly before; on the cylinder's curved rim it converges only linearly, but from
// the warm start reaches this in a few iterations.
constexpr double kDistanceTolerance = 1e-10;
// A segment's closest point this far (m) inside its ends is inside it.
constexpr double kInterior = 1e-9;
// A run that stalls before that (rounding) still answers if its distance is known to this (m).
constexpr double kStalledTolerance = 1e-8;
// Core distances below this (m) count as touching cores: their normal is undefined, EPA's job.
constexpr double kTouchingCores = 1e-9;
// A generous cap: from a warm start GJK needs a handful of iterations; a run this long means a
// degenerate configuration, which Bullet's GJK + EPA then answers.
constexpr int kMaxIterations = 64;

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

// The cylinder's core in the box's frame: the support queries GJK makes.
struct CylinderInBox {
  btMatrix3x3 R;  // cylinder frame -> box frame
  btVector3 t;    // the cylinder's centre in the box's frame
  int up = 2;     // the cylinder's axis
  double radius = 0;
  double half_height = 0;

  btVector3 Support(const btVector3& d_Box) const {
    const btVector3 d = d_Box * R;  // R^T d_Box
    btVector3 s(0, 0, 0);
    const int i = up == 0 ? 1 : 0;  // the radial axes
    const int j = up == 2 ? 1 : 2;
    const double radial = std::sqrt(d[i] * d[i] + d[j] * d[j]);
    if (radial > 0) {
      s[i] = d[i] * (radius / radial);
      s[j] = d[j] * (radius / radial);
    } else {
      s[i] = radius;
    }
    s[up] = d[up] < 0 ? -half_height : half_height;
    return R * s + t;
  }
  btVector3 Axis() const { return R.getColumn(up); }
};

CylinderInBox MakeCylinderInBox(const btTransform& X_WBox, const btCylinderShape& cylinder,
                                const btTransform& X_WCyl) {
  CylinderInBox c;
  c.R = X_WBox.getBasis().transposeTimes(X_WCyl.getBasis());
  c.t = X_WBox.invXform(X_WCyl.getOrigin());
  c.up = cylinder.getUpAxis();
  const btVector3& half = cylinder.getHalfExtentsWithoutMargin();
  c.radius = half[c.up == 0 ? 1 : 0];
  c.half_height = half[c.up];
  return c;
}

btVector3 BoxSupport(const btVector3& e, const btVector3& d) {
  return btVector3(d.x() < 0 ? -e.x() : e.x(), d.y() < 0 ? -e.y() : e.y(),
                   d.z() < 0 ? -e.z() : e.z());
}

// GJK's simplex on the Minkowski difference A - B (A the cylinder, B the box): each vertex
// w = a - b with its two support points, and the barycentric weights of the closest point.
struct Simplex {
  int n = 0;
  std::array<btVector3, 4> w, a, b;
  std::array<double, 4> l{};
};

// The closest point to the origin of a sub-simplex, as indices into a Simplex and weights.
struct Feature {
  int n = 0;
  std::array<int, 3> idx{};
  std::array<double, 3> l{};
  double dist2 = 0;
};

Feature Vertex(const Simplex& s, int i) {
  Feature f;
  f.n = 1;
  f.idx[0] = i;
  f.l[0] = 1;
  f.dist2 = s.w[i].length2();
  return f;
}

Feature Segment(const Simplex& s, int i, int j) {
  const btVector3& p = s.w[i];
  const btVector3 d = s.w[j] - p;
  const double dd = d.length2();
  if (!(dd > 0)) return p.length2() <= s.w[j].length2() ? Vertex(s, i) : Vertex(s, j);
  const double t = -p.dot(d) / dd;
  if (t <= 0) return Vertex(s, i);
  if (t >= 1) return Vertex(s, j);
  Feature f;
  f.n = 2;
  f.idx = {i, j, 0};
  f.l = {1 - t, t, 0};
  f.dist2 = (p + d * t).length2();
  return f;
}

Feature Closer(const Feature& x, const Feature& y) {
  return y.dist2 < x.dist2 ? y : x;
}

// Ericson's Voronoi-region walk (Real-Time Collision Detection, 5.1.5) with the origin as the
// query point; a sliver triangle (collinear vertices) answers with its best edge.
Feature Triangle(const Simplex& s, int ia, int ib, int ic) {
  const btVector3& A = s.w[ia];
  const btVector3& B = s.w[ib];
  const btVector3& C = s.w[ic];
  const btVector3 ab = B - A;
  const btVector3 ac = C - A;
  const double d1 = -ab.dot(A);
  const double d2 = -ac.dot(A);
  if (d1 <= 0 && d2 <= 0) return Vertex(s, ia);
  const double d3 = -ab.dot(B);
  const double d4 = -ac.dot(B);
  if (d3 >= 0 && d4 <= d3) return Vertex(s, ib);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return Segment(s, ia, ib);
  const double d5 = -ab.dot(C);
  const double d6 = -ac.dot(C);
  if (d6 >= 0 && d5 <= d6) return Vertex(s, ic);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return Segment(s, ia, ic);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return Segment(s, ib, ic);
  const double sum = va + vb + vc;  // |ab x ac|^2
  if (!(sum > 1e-24 * ab.length2() * ac.length2())) {
    return Closer(Closer(Segment(s, ia, ib), Segment(s, ia, ic)), Segment(s, ib, ic));
  }
  Feature f;
  f.n = 3;
  f.idx = {ia, ib, ic};
  const double v = vb / sum;
  const double w = vc / sum;
  f.l = {1 - v - w, v, w};
  f.dist2 = (A + ab * v + ac * w).length2();
  return f;
}

// The closest point of the tetrahedron; false when the origin is inside it (the cores
// overlap). A flat tetrahedron (the new support point in the plane of the old triangle, as on
// a flat feature) has no inside: its nearest face answers.
bool Tetrahedron(const Simplex& s, Feature* out) {
  static constexpr std::array<std::array<int, 4>, 4> kFaces = {
      {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}}};
  bool flat = false;
  bool outside_any = false;
  Feature best;
  for (const auto& face : kFaces) {
    const btVector3& A = s.w[face[0]];
    const btVector3 n = (s.w[face[1]] - A).cross(s.w[face[2]] - A);
    const double side_origin = -A.dot(n);
    const double side_opposite = (s.w[face[3]] - A).dot(n);
    const double scale = n.length() * (s.w[face[3]] - A).length();
    if (!(std::abs(side_opposite) > 1e-12 * scale)) {
      flat = true;
      break;
    }
    if (side_origin * side_opposite >= 0) continue;  // the origin is on the inner side
    const Feature f = Triangle(s, face[0], face[1], face[2]);
    if (!outside_any || f.dist2 < best.dist2) best = f;
    outside_any = true;
  }
  if (flat) {
    best = Triangle(s, 0, 1, 2);
    for (std::size_t k = 1; k < kFaces.size(); ++k) {
      const auto& face = kFaces[k];
      best = Closer(best, Triangle(s, face[0], face[1], face[2]));
    }
    outside_any = true;
  }
  if (!outside_any) return false;
  *out = best;
  return true;
}

// Replaces the simplex by the feature nearest the origin; false as Tetrahedron.
bool Reduce(Simplex* s) {
  Feature f;
  switch (s->n) {
    case 1:
      f = Vertex(*s, 0);
      break;
    case 2:
      f = Segment(*s, 0, 1);
      break;
    case 3:
      f = Triangle(*s, 0, 1, 2);
      break;
    default:
      if (!Tetrahedron(*s, &f)) return false;
      break;
  }
  Simplex r;
  r.n = f.n;
  for (int k = 0; k < f.n; ++k) {
    const int i = f.idx[static_cast<std::size_t>(k)];
    r.w[static_cast<std::size_t>(k)] = s->w[static_cast<std::size_t>(i)];
    r.a[static_cast<std::size_t>(k)] = s->a[static_cast<std::size_t>(i)];
    r.b[static_cast<std::size_t>(k)] = s->b[static_cast<std::size_t>(i)];
    r.l[static_cast<std::size_t>(k)] = f.l[static_cast<std::size_t>(k)];
  }
  *s = r;
  return true;
}

btVector3 Combine(const Simplex& s, const std::array<btVector3, 4>& p) {
  btVector3 out(0, 0, 0);
  for (std::size_t k = 0; k < static_cast<std::size_t>(s.n); ++k)
    out += p[k] * s.l[k];
  return out;
}

}  // namespace

// One GJK run between the box's core (B, half extents e) and a convex set A given by its
// support function, both in the box's frame, from the search direction v; max_core bounds the
// distance of interest.
struct GjkRun {
  enum Status { kContact, kBeyond, kOverlap };
  Status status = kOverlap;
  Simplex s;      // its closest points combine the support points by s.l
  btVector3 v;    // the closest point of A - B (kContact) or a separating axis (kBeyond)
  double vv = 0;  // |v|^2
  int iterations = 0;
};

template <typename SupportA>
GjkRun Gjk(const btVector3& e, const SupportA& support_a, btVector3 v, double max_core) {
  GjkRun run;
  Simplex s;  // v is a direction until the simplex holds a vertex
  if (!(v.length2() > 0)) v = btVector3(0, 1, 0);
  double vv = v.length2();
  // The nearest point found so far and its simplex, and what the next support query told of
  // its error (its gap): a run that stalls answers with it.
  Simplex best;
  btVector3 best_v = v;
  double best_vv = std::numeric_limits<double>::infinity();
  double best_gap = std::numeric_limits<double>::infinity();
  bool v_is_best = false;
  int restarts = 0;
  bool converged = false;
  for (int iteration = 0; iteration < kMaxIterations && !converged; ++iteration) {
    const btVector3 a = support_a(-v);
    const btVector3 b = BoxSupport(e, v);
    const btVector3 w = a - b;
    run.iterations = iteration + 1;
    const double vw = v.dot(w);
    // v.w / |v| is a lower bound on the core distance: beyond the breaking distance, no contact.
    if (vw > 0 && vw * vw > vv * max_core * max_core) {
      run.status = GjkRun::kBeyond;
      run.v = v;
      return run;
    }
    if (s.n > 0) {
      // |v| - v.w / |v| bounds the error of |v| as the distance.
      const double gap = (vv - vw) / std::sqrt(vv);
      if (v_is_best) best_gap = gap;
      converged = gap <= kDistanceTolerance;
      for (int k = 0; k < s.n && !converged; ++k)
        converged = s.w[static_cast<std::size_t>(k)] == w;
      if (converged) break;
    }
    const bool fresh = s.n == 0;
    s.w[static_cast<std::size_t>(s.n)] = w;
    s.a[static_cast<std::size_t>(s.n)] = a;
    s.b[static_cast<std::size_t>(s.n)] = b;
    ++s.n;
    if (!Reduce(&s)) return run;  // kOverlap
    const btVector3 next = Combine(s, s.w);
    const double next_vv = next.length2();
    if (next_vv < kTouchingCores * kTouchingCores) return run;  // kOverlap
    if (!fresh && !(next_vv < vv * (1 - 1e-15))) {
      // No progress: rounding in the sub-algorithm on a sliver simplex (the cylinder's side
      // is ruled). Start afresh from the best point's direction; after two tries, stop.
      if (restarts++ < 2) {
        s.n = 0;
        v = best_v;
        vv = best_vv;
        v_is_best = false;
        continue;
      }
      break;
    }
    v = next;
    vv = next_vv;
    v_is_best = vv < best_vv;
    if (v_is_best) {
      best = s;
      best_v = v;
      best_vv = vv;
      best_gap = std::numeric_limits<double>::infinity();
    }
  }
  if (!converged) {
    // Stalled or out of iterations: the best point serves if its error is known to be small,
    // else Bullet decides.
    if (!(best_gap <= kStalledTolerance)) return run;  // kOverlap
    s = best;
    v = best_v;
    vv = best_vv;
  }
  if (s.n == 0) return run;
  run.status = GjkRun::kContact;
  run.s = s;
  run.v = v;
  run.vv = vv;
  return run;
}

BoxCylinderClosest BoxCylinderDistance(const btBoxShape& box, const btTransform& X_WBox,
                                       const btCylinderShape& cylinder, const btTransform& X_WCyl,
                                       double max_distance, btVector3* axis_Box) {
  BoxCylinderClosest out;
  const CylinderInBox cyl = MakeCylinderInBox(X_WBox, cylinder, X_WCyl);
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
  const auto segment = [&](const btVector3& d) {
    return cyl.t + axis * (d.dot(axis) < 0 ? -cyl.half_height : cyl.half_height);
  };
  const GjkRun side = Gjk(e, segment, *axis_Box, max_core + cyl.radius);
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

  const GjkRun run = Gjk(
      e, [&](const btVector3& d) { return cyl.Support(d); }, *axis_Box, max_core);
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
  const CylinderInBox cyl = MakeCylinderInBox(X_WBox, cylinder, X_WCyl);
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
    p.on_box_W = X_WBox(on_face + f * box.getMargin());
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
  const CylinderInBox cyl = MakeCylinderInBox(X_WBox, cylinder, X_WCyl);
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
    out.on_box_W = X_WBox(q + n * box.getMargin());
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
      BulletFallback(body0, body1, info, result);
      break;
    case BoxCylinderClosest::Status::kContact: {
      BoxCylinderPatch patch;
      if (patches_) {
        patch = BoxCylinderSidePatch(box, X_WBox, cylinder, X_WCyl, closest);
        if (patch.count == 0) patch = BoxCylinderEdgePatch(box, X_WBox, cylinder, X_WCyl, closest);
      }
      if (patch.count == 2 && ReplaceWithPatch(patch, box_is_body0, result)) {
        // the manifold holds the patch
      } else if (box_is_body0) {
        // Bullet's normal is on body1 (the cylinder here), pointing towards body0.
        result->addContactPoint(-closest.normal_W,
                                closest.on_box_W + closest.normal_W * closest.distance,
                                closest.distance);
      } else {
        result->addContactPoint(closest.normal_W, closest.on_box_W, closest.distance);
      }
      break;
    }
  }
  if (own_manifold_) result->refreshContactPoints();
}

void BoxCylinderCollisionAlgorithm::BulletFallback(const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1,
                                                   const btDispatcherInfo& info,
                                                   btManifoldResult* result) {
  // What btConvexConvexAlgorithm does for this pair with btDefaultCollisionConfiguration's
  // penetration solver (EPA) and no perturbation.
  const auto* shape0 = static_cast<const btConvexShape*>(body0->getCollisionShape());
  const auto* shape1 = static_cast<const btConvexShape*>(body1->getCollisionShape());
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(shape0, shape1, &simplex, &epa);
  btGjkPairDetector::ClosestPointInput input;
  const double reach = shape0->getMargin() + shape1->getMargin() +
                       manifold_->getContactBreakingThreshold() +
                       result->m_closestPointDistanceThreshold;
  input.m_maximumDistanceSquared = reach * reach;
  input.m_transformA = body0->getWorldTransform();
  input.m_transformB = body1->getWorldTransform();
  gjk.getClosestPoints(input, *result, info.m_debugDraw);
}

bool BoxCylinderCollisionAlgorithm::ReplaceWithPatch(const BoxCylinderPatch& patch,
                                                     bool box_is_body0, btManifoldResult* result) {
  // The patch's points in btManifoldResult's terms: normal on body1, point on body1, depth.
  struct Point {
    btVector3 normal, on_b, local_a;
    double depth;
  };
  std::array<Point, 2> points;
  int count = 0;
  const double threshold = manifold_->getContactBreakingThreshold();
  // btManifoldResult::addContactPoint stores point A in the frame of the manifold's body0.
  const bool swapped = manifold_->getBody0() != result->getBody0Internal();
  const btTransform& X_WA = (swapped ? result->getBody1Wrap() : result->getBody0Wrap())
                                ->getCollisionObject()
                                ->getWorldTransform();
  for (const BoxCylinderPatchPoint& p : patch.points) {
    if (p.distance > threshold) continue;  // addContactPoint would refuse it
    Point& q = points[static_cast<std::size_t>(count++)];
    q.depth = p.distance;
    if (box_is_body0) {
      q.normal = -p.normal_W;
      q.on_b = p.on_box_W + p.normal_W * p.distance;
    } else {
      q.normal = p.normal_W;
      q.on_b = p.on_box_W;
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
    for (int j = 0; j < manifold_->getNumContacts(); ++j) {
      const double d2 = (manifold_->getContactPoint(j).m_localPointA -
                         points[static_cast<std::size_t>(i)].local_a)
                            .length2();
      if (d2 < best) {
        best = d2;
        nearest = j;
      }
    }
    if (nearest >= 0) keep[static_cast<std::size_t>(nearest)] = true;
  }
  for (int j = manifold_->getNumContacts() - 1; j >= 0; --j) {
    if (!keep[static_cast<std::size_t>(j)]) manifold_->removeContactPoint(j);
  }
  for (int i = 0; i < count; ++i) {
    const Point& q = points[static_cast<std::size_t>(i)];
    result->addContactPoint(q.normal, q.on_b, q.depth);
  }
  // Two new points may share a nearest old one: drop any old point left unreplaced.
  for (int j = manifold_->getNumContacts() - 1; j >= 0; --j) {
    const btManifoldPoint& m = manifold_->getContactPoint(j);
    bool current = false;
    for (int i = 0; i < count && !current; ++i) {
      const Point& q = points[static_cast<std::size_t>(i)];
      current = m.m_positionWorldOnB == q.on_b && m.m_distance1 == q.depth;
    }
    if (!current) manifold_->removeContactPoint(j);
  }
  return true;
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
  // The dispatcher's pool hands out fixed-size blocks without checking the size asked for.
  auto* dispatcher = static_cast<btCollisionDispatcher*>(ci.m_dispatcher1);
  const int block =
      dispatcher->getCollisionConfiguration()->getCollisionAlgorithmPool()->getElementSize();
  constexpr int kSize = static_cast<int>(sizeof(BoxCylinderCollisionAlgorithm));
  // freeCollisionAlgorithm returns either kind of block where it came from.
  void* memory =
      kSize <= block ? dispatcher->allocateCollisionAlgorithm(kSize) : btAlignedAlloc(kSize, 16);
  return new (memory) BoxCylinderCollisionAlgorithm(ci.m_manifold, ci, body0, body1, patches);
}

void BoxCylinderCollisionAlgorithm::Register(btCollisionDispatcher* dispatcher,
                                             CreateFunc* create) {
  dispatcher->registerCollisionCreateFunc(BOX_SHAPE_PROXYTYPE, CYLINDER_SHAPE_PROXYTYPE, create);
  dispatcher->registerCollisionCreateFunc(CYLINDER_SHAPE_PROXYTYPE, BOX_SHAPE_PROXYTYPE, create);
}

}  // namespace graspd::sim::detail
