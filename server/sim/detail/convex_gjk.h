// graspd/server/sim/detail/convex_gjk.h: GJK on the margin-free cores of graspd's primitive
// shapes (boxes, cylinders, segments), shared by the narrow phases (box_cylinder_collision.h,
// cylinder_cylinder_collision.h).
//
// Why our own GJK and not Bullet's btGjkPairDetector: Bullet's runs cold every call, stops
// early on curved features (a degenerate simplex: up to 0.1 mm off on a cylinder's side) and
// then often hands a touching pair to EPA. This one is warm-started from the last separating
// axis, runs on the cores without margins, and either answers to a stated tolerance or says
// it cannot (kOverlap), so that the caller asks Bullet's GJK + EPA instead.
//
// Header-only: the sub-algorithm is small and inlined into each narrow phase's support
// queries. Internal to server/sim (includes Bullet).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "server/sim/detail/bullet.h"

namespace graspd::sim::detail::gjk {

// GJK stops once the distance is known to this (m): far below the shapes' margins (0.5 and
// 1 mm) or anything the solver resolves. Between polytopes (a box, a segment) GJK ends exactly
// before; on a cylinder's curved rim it converges only linearly, but from the warm start
// reaches this in a few iterations.
inline constexpr double kDistanceTolerance = 1e-10;
// A segment's closest point this far (m) inside its ends is inside it.
inline constexpr double kInterior = 1e-9;
// A run that stalls before that (rounding) still answers if its distance is known to this (m).
inline constexpr double kStalledTolerance = 1e-8;
// Core distances below this (m) count as touching cores: their normal is undefined, EPA's job.
inline constexpr double kTouchingCores = 1e-9;
// A generous cap: from a warm start GJK needs a handful of iterations; a run this long means a
// degenerate configuration, which Bullet's GJK + EPA then answers.
inline constexpr int kMaxIterations = 64;

// A box's core (half extents e, centred in its frame): its support along d.
inline btVector3 BoxSupport(const btVector3& e, const btVector3& d) {
  return btVector3(d.x() < 0 ? -e.x() : e.x(), d.y() < 0 ? -e.y() : e.y(),
                   d.z() < 0 ? -e.z() : e.z());
}

// A cylinder's core in another frame F (a box's, another cylinder's): the support queries GJK
// makes, and the axis.
struct CylinderCore {
  btMatrix3x3 R;  // cylinder frame -> F
  btVector3 t;    // the cylinder's centre in F
  int up = 2;     // the cylinder's axis
  double radius = 0;
  double half_height = 0;

  btVector3 Support(const btVector3& d_F) const {
    const btVector3 d = d_F * R;  // R^T d_F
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
  // The support of the axis segment (the cylinder without its radius) along d_F.
  btVector3 AxisSupport(const btVector3& d_F) const {
    const btVector3 axis = Axis();
    return t + axis * (d_F.dot(axis) < 0 ? -half_height : half_height);
  }
  // Whether the side is what another convex core (apart from this one) is nearest to, given
  // that core's closest point on the axis segment, on_axis_F, and its distance from it: the
  // point lies strictly inside the segment (not at an end, where a rim or cap is nearer), and
  // the other core lies outside this one's radius. Then that core's distance to this one is
  // exactly to_axis - radius, along the same normal.
  bool SideIsNearest(const btVector3& on_axis_F, double to_axis) const {
    return std::abs((on_axis_F - t).dot(Axis())) < half_height - kInterior &&
           to_axis > radius + kTouchingCores;
  }
};

inline CylinderCore MakeCylinderCore(const btTransform& X_WF, const btCylinderShape& cylinder,
                                     const btTransform& X_WCyl) {
  CylinderCore c;
  c.R = X_WF.getBasis().transposeTimes(X_WCyl.getBasis());
  c.t = X_WF.invXform(X_WCyl.getOrigin());
  c.up = cylinder.getUpAxis();
  const btVector3& half = cylinder.getHalfExtentsWithoutMargin();
  c.radius = half[c.up == 0 ? 1 : 0];
  c.half_height = half[c.up];
  return c;
}

// GJK's simplex on the Minkowski difference A - B (A and B as in Gjk below): each vertex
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

inline Feature Vertex(const Simplex& s, int i) {
  Feature f;
  f.n = 1;
  f.idx[0] = i;
  f.l[0] = 1;
  f.dist2 = s.w[i].length2();
  return f;
}

inline Feature Segment(const Simplex& s, int i, int j) {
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

inline Feature Closer(const Feature& x, const Feature& y) {
  return y.dist2 < x.dist2 ? y : x;
}

// Ericson's Voronoi-region walk (Real-Time Collision Detection, 5.1.5) with the origin as the
// query point; a sliver triangle (collinear vertices) answers with its best edge.
inline Feature Triangle(const Simplex& s, int ia, int ib, int ic) {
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
inline bool Tetrahedron(const Simplex& s, Feature* out) {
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
inline bool Reduce(Simplex* s) {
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

inline btVector3 Combine(const Simplex& s, const std::array<btVector3, 4>& p) {
  btVector3 out(0, 0, 0);
  for (std::size_t k = 0; k < static_cast<std::size_t>(s.n); ++k)
    out += p[k] * s.l[k];
  return out;
}

// One GJK run between two convex sets A and B given by their support functions (in one frame),
// from the search direction v (from B towards A); max_core bounds the distance of interest,
// tolerance the error of the distance answered.
// On kContact, Combine(s, s.a) and Combine(s, s.b) are the closest points of A and B and v/|v|
// the unit normal from B towards A.
struct GjkRun {
  enum Status { kContact, kBeyond, kOverlap };
  Status status = kOverlap;
  Simplex s;      // its closest points combine the support points by s.l
  btVector3 v;    // the closest point of A - B (kContact) or a separating axis (kBeyond)
  double vv = 0;  // |v|^2
  int iterations = 0;
};

template <typename SupportA, typename SupportB>
GjkRun Gjk(const SupportA& support_a, const SupportB& support_b, btVector3 v, double max_core,
           double tolerance = kDistanceTolerance) {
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
    const btVector3 b = support_b(v);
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
      converged = gap <= tolerance;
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
    if (!(best_gap <= std::max(tolerance, kStalledTolerance))) return run;  // kOverlap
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

}  // namespace graspd::sim::detail::gjk
