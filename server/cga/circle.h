// graspd/server/cga/circle.h: a circle in its direct (OPNS, the paper's z*) form, eq. 10.
//
//   z* = x1 ^ x2 ^ x3, a trivector stored as its 10 coefficients on the null-basis trivectors
//   {e123, e12inf, e13inf, e23inf, e12o, e13o, e23o, e1inf^o, e2inf^o, e3inf^o} (that order,
//   where e_ij^o means e_i ^ e_j ^ e_o and e_i inf^o means e_i ^ e_inf ^ e_o).
// A point x lies on the circle iff x ^ z* = 0. The paper's standard form z = s1 ^ s2 (the meet
// of two IPNS spheres) is its dual; FromSphereMeet converts. Centre: z e_inf z (a point),
// radius^2 = -z^2 / (e_inf _| z)^2, carrier plane z ^ e_inf.
#pragma once

#include <Eigen/Core>
#include <array>

#include "server/cga/multivector.h"
#include "server/cga/plane.h"
#include "server/cga/point.h"
#include "server/cga/sphere.h"

namespace graspd::cga {

class Circle {
 public:
  constexpr Circle() = default;
  // x1 ^ x2 ^ x3 (eq. 10): the outer product in the null basis is the 3 x 3 minors of the
  // points' coefficient rows, since the outer product does not see the metric.
  static constexpr Circle Through(const Point& a, const Point& b, const Point& c) {
    const detail::NullVector& u = a.null_vector();
    const detail::NullVector& v = b.null_vector();
    const detail::NullVector& w = c.null_vector();
    // 2 x 2 minors of rows a, b (columns e1 e2 e3 e_inf e_o), then expand along row c.
    const double m12 = u.x * v.y - u.y * v.x, m13 = u.x * v.z - u.z * v.x;
    const double m23 = u.y * v.z - u.z * v.y, m1i = u.x * v.inf - u.inf * v.x;
    const double m2i = u.y * v.inf - u.inf * v.y, m3i = u.z * v.inf - u.inf * v.z;
    const double m1o = u.x * v.o - u.o * v.x, m2o = u.y * v.o - u.o * v.y;
    const double m3o = u.z * v.o - u.o * v.z, mio = u.inf * v.o - u.o * v.inf;
    Circle z;
    z.c_ = {m12 * w.z - m13 * w.y + m23 * w.x,   m12 * w.inf - m1i * w.y + m2i * w.x,
            m13 * w.inf - m1i * w.z + m3i * w.x, m23 * w.inf - m2i * w.z + m3i * w.y,
            m12 * w.o - m1o * w.y + m2o * w.x,   m13 * w.o - m1o * w.z + m3o * w.x,
            m23 * w.o - m2o * w.z + m3o * w.y,   m1i * w.o - m1o * w.inf + mio * w.x,
            m2i * w.o - m2o * w.inf + mio * w.y, m3i * w.o - m3o * w.inf + mio * w.z};
    return z;
  }
  // The circle where two spheres meet: the dual of the IPNS bivector s1 ^ s2, z* = (s1^s2) I_c.
  // The result may be imaginary (Radius2() < 0) when the spheres do not intersect.
  static Circle FromSphereMeet(const Sphere& s1, const Sphere& s2);
  // Reads the grade-3 part. @throws std::invalid_argument if other grades are present.
  static Circle FromMultivector(const Multivector& m, double tolerance = 1e-9);

  constexpr const std::array<double, 10>& coefficients() const { return c_; }
  Eigen::Vector3d Center() const;
  double Radius2() const;
  // @throws std::domain_error for an imaginary circle.
  double Radius() const;
  // Unit normal of the carrier plane; for Through(a, b, c) it points along (b - a) x (c - a).
  Eigen::Vector3d Normal() const;
  Plane CarrierPlane() const;
  Multivector ToMultivector() const;

 private:
  std::array<double, 10> c_{};
};

}  // namespace graspd::cga
