// graspd/server/cga/detail/null_vector.h: a conformal vector x e1 + y e2 + z e3 + inf e_inf +
// o e_o in the null basis, and the closed form of a motor applied to it. Points, spheres and
// planes are all vectors, so they share this code.
#pragma once

#include "server/cga/detail/even3.h"

namespace graspd::cga::detail {

struct NullVector {
  double x = 0.0, y = 0.0, z = 0.0, inf = 0.0, o = 0.0;
};

// Inner product: Euclidean parts dot, plus e_inf . e_o = -1 (e_inf^2 = e_o^2 = 0).
constexpr double Inner(const NullVector& a, const NullVector& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z - a.inf * b.o - a.o * b.inf;
}

// Translation t of the motor M = R + eps P (unit R): with M = T R and T = 1 - t e_inf / 2,
// eps P = -t R e_inf / 2, so t = -2 e123 (P ~R), whose vector part is (2 u23, -2 u13, 2 u12)
// for U = P ~R (U's scalar part is zero for a valid motor).
constexpr Vec3 MotorTranslation(const Even3& r, const Even3& p) {
  const Even3 u = Mul(p, Reverse(r));
  return {2.0 * u.e23, -2.0 * u.e13, 2.0 * u.e12};
}

// M v ~M for v = x + a e_inf + w e_o: R turns x (e_inf and e_o commute with R), then
// T (y + a e_inf + w e_o) ~T = y + w t + (a + y.t + w t^2 / 2) e_inf + w e_o,
// from T e_o ~T = t + t^2 e_inf / 2 + e_o and T y ~T = y + (y.t) e_inf.
constexpr NullVector ApplyRigid(const Even3& r, const Vec3& t, const NullVector& v) {
  const Vec3 y = Rotate(r, {v.x, v.y, v.z});
  const double t2 = t.x * t.x + t.y * t.y + t.z * t.z;
  const double yt = y.x * t.x + y.y * t.y + y.z * t.z;
  return {y.x + v.o * t.x, y.y + v.o * t.y, y.z + v.o * t.z, v.inf + yt + 0.5 * v.o * t2, v.o};
}

// M X ~M for a conformal point X (a null vector) in fewer operations than ApplyRigid:
// with t = -2 e123 P ~R, the moved Euclidean part is R x ~R + o t = (R x - 2 o e123 P) ~R, an odd
// element of G(3) times ~R (both products written out below), and the e_inf coefficient of a
// null vector follows from the rest: inf' = |x'|^2 / (2 o).
constexpr NullVector ApplyRigidToPoint(const Even3& r, const Even3& p, const NullVector& x) {
  const double s = r.s, a12 = r.e12, a13 = r.e13, a23 = r.e23;
  // W = R x - 2 o e123 P (vector part and e123 part). Sums are paired so that the additions
  // form a tree: shorter dependency chains let consecutive sandwiches overlap.
  const double two_o = 2.0 * x.o;
  const double w1 = (s * x.x + a12 * x.y) + (a13 * x.z + two_o * p.e23);
  const double w2 = (s * x.y - a12 * x.x) + (a23 * x.z - two_o * p.e13);
  const double w3 = (s * x.z - a13 * x.x) + (two_o * p.e12 - a23 * x.y);
  const double w123 = (a12 * x.z - a13 * x.y) + (a23 * x.x - two_o * p.s);
  // Vector part of W ~R.
  const double y1 = (s * w1 + a12 * w2) + (a13 * w3 + a23 * w123);
  const double y2 = (s * w2 - a12 * w1) + (a23 * w3 - a13 * w123);
  const double y3 = (s * w3 - a13 * w1) + (a12 * w123 - a23 * w2);
  const double norm2 = y1 * y1 + y2 * y2 + y3 * y3;
  // Points made by FromEuclidean have weight 1: skip the division there.
  const double inf = x.o == 1.0 ? 0.5 * norm2 : 0.5 * norm2 / x.o;
  return {y1, y2, y3, inf, x.o};
}

}  // namespace graspd::cga::detail
