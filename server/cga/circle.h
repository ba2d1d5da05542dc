// graspd/server/cga/circle.h: a circle in its direct (OPNS, the paper's z*) form, eq. 10.
//
//   z* = x1 ^ x2 ^ x3, a trivector stored as its 10 coefficients on the null-basis trivectors
//   {e123, e12inf, e13inf, e23inf, e12o, e13o, e23o, e1inf^o, e2inf^o, e3inf^o} (that order,
//   where e_ij^o means e_i ^ e_j ^ e_o and e_i inf^o means e_i ^ e_inf ^ e_o).
// A point x lies on the circle iff x ^ z* = 0. The paper's standard form z = s1 ^ s2 (the meet
// of two IPNS spheres) is its dual; FromSphereMeet converts. Centre: z e_inf z (a point),
// radius^2 = -z^2 / (e_inf _| z)^2, carrier plane z ^ e_inf.
#pragma once

#include <array>

#include <Eigen/Core>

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
    const double p[3][5] = {{a.x(), a.y(), a.z(), a.inf(), a.weight()},
                            {b.x(), b.y(), b.z(), b.inf(), b.weight()},
                            {c.x(), c.y(), c.z(), c.inf(), c.weight()}};
    // 2 x 2 minors of rows a, b over the index pairs, then expand along row c.
    auto m2 = [&p](int i, int j) { return p[0][i] * p[1][j] - p[0][j] * p[1][i]; };
    auto m3 = [&p, &m2](int i, int j, int k) {
      return m2(i, j) * p[2][k] - m2(i, k) * p[2][j] + m2(j, k) * p[2][i];
    };
    // index: 0 e1, 1 e2, 2 e3, 3 e_inf, 4 e_o
    Circle z;
    z.c_ = {m3(0, 1, 2), m3(0, 1, 3), m3(0, 2, 3), m3(1, 2, 3), m3(0, 1, 4),
            m3(0, 2, 4), m3(1, 2, 4), m3(0, 3, 4), m3(1, 3, 4), m3(2, 3, 4)};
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
