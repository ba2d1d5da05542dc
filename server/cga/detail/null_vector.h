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

}  // namespace graspd::cga::detail
