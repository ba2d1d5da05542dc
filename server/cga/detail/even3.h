// graspd/server/cga/detail/even3.h: the even subalgebra of Euclidean G(3) (scalar, e12, e13,
// e23), i.e. the quaternions written in blades, and the dual-quaternion view of motors.
//
// Every element of the CGA motor algebra is R + eps P with R, P in even G(3) and
// eps = e123 ^ e_inf = e123 e_inf. eps commutes with even elements and eps^2 = 0, so motors
// multiply as dual quaternions: (R1 + eps P1)(R2 + eps P2) = R1 R2 + eps (R1 P2 + P1 R2).
// Blade bookkeeping (from e12 e123 = -e3, e13 e123 = e2, e23 e123 = -e1):
//   eps P = P.s e123inf - P.e12 e3inf + P.e13 e2inf - P.e23 e1inf.
#pragma once

namespace graspd::cga::detail {

struct Even3 {
  double s = 0.0, e12 = 0.0, e13 = 0.0, e23 = 0.0;
};

// Geometric product in G(3): e12^2 = e13^2 = e23^2 = -1, e12 e13 = -e23, e13 e23 = -e12,
// e12 e23 = e13 (and the reversed orders with the opposite sign).
constexpr Even3 Mul(const Even3& a, const Even3& b) {
  return {a.s * b.s - a.e12 * b.e12 - a.e13 * b.e13 - a.e23 * b.e23,
          a.s * b.e12 + a.e12 * b.s - a.e13 * b.e23 + a.e23 * b.e13,
          a.s * b.e13 + a.e13 * b.s + a.e12 * b.e23 - a.e23 * b.e12,
          a.s * b.e23 + a.e23 * b.s - a.e12 * b.e13 + a.e13 * b.e12};
}

constexpr Even3 Reverse(const Even3& a) {
  return {a.s, -a.e12, -a.e13, -a.e23};
}
constexpr Even3 Add(const Even3& a, const Even3& b) {
  return {a.s + b.s, a.e12 + b.e12, a.e13 + b.e13, a.e23 + b.e23};
}
constexpr Even3 Scale(const Even3& a, double k) {
  return {k * a.s, k * a.e12, k * a.e13, k * a.e23};
}
constexpr double Norm2(const Even3& a) {
  return a.s * a.s + a.e12 * a.e12 + a.e13 * a.e13 + a.e23 * a.e23;
}
// Euclidean dot product of the bivector parts.
constexpr double BivectorDot(const Even3& a, const Even3& b) {
  return a.e12 * b.e12 + a.e13 * b.e13 + a.e23 * b.e23;
}

// Euclidean vector v to the bivector e123 v (its dual): e123 e1 = e23, e123 e2 = -e13,
// e123 e3 = e12.
constexpr Even3 DualOfVector(double x, double y, double z) {
  return {0.0, z, -y, x};
}

// The inverse map, reading the vector v from a pure bivector B = e123 v.
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
constexpr Vec3 VectorOfDual(const Even3& b) {
  return {b.e23, -b.e13, b.e12};
}

// Blade coefficients of eps P (see the header comment) and back.
struct InfinityPart {
  double e1i = 0.0, e2i = 0.0, e3i = 0.0, e123i = 0.0;
};
constexpr InfinityPart InfinityPartOf(const Even3& p) {
  return {-p.e23, p.e13, -p.e12, p.s};
}
constexpr Even3 EvenOfInfinityPart(const InfinityPart& q) {
  return {q.e123i, -q.e3i, q.e2i, -q.e1i};
}

// Rotation of a Euclidean vector by a unit rotor R: R v ~R. The rotor R = cos(a/2) - sin(a/2) n I_e
// rotates by a about unit n; as a quaternion (w, u) that is w = R.s, u = sin(a/2) n with
// n I_e = n1 e23 - n2 e13 + n3 e12, hence u = (-R.e23, R.e13, -R.e12).
constexpr Vec3 Rotate(const Even3& r, const Vec3& v) {
  const double ux = -r.e23, uy = r.e13, uz = -r.e12, w = r.s;
  // v' = v + 2 w (u x v) + 2 u x (u x v)
  const double cx = uy * v.z - uz * v.y, cy = uz * v.x - ux * v.z, cz = ux * v.y - uy * v.x;
  const double dx = uy * cz - uz * cy, dy = uz * cx - ux * cz, dz = ux * cy - uy * cx;
  return {v.x + 2.0 * (w * cx + dx), v.y + 2.0 * (w * cy + dy), v.z + 2.0 * (w * cz + dz)};
}

}  // namespace graspd::cga::detail
