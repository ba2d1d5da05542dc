// graspd/server/cga/sphere.h: a sphere in its IPNS (the paper's standard) form, eq. 6.
//
//   s = c - rho^2 e_inf / 2 = c + (|c|^2 - rho^2) e_inf / 2 + e_o  (for weight 1),
// a vector stored as its coefficients on {e1, e2, e3, e_inf, e_o}. A point X lies on the
// sphere iff X . s = 0; for weight-1 s, X . s = (rho^2 - |x - c|^2) / 2, positive inside.
// The direct (OPNS) form is the 4-vector s* = x1 ^ x2 ^ x3 ^ x4 of eq. 7; Through() builds it
// and converts. An imaginary sphere (rho^2 < 0) is representable; Radius2() says so.
#pragma once

#include <Eigen/Core>

#include "server/cga/detail/null_vector.h"
#include "server/cga/multivector.h"
#include "server/cga/point.h"

namespace graspd::cga {

class Sphere {
 public:
  // @throws std::invalid_argument if radius is negative or not finite.
  static Sphere FromCenterRadius(const Eigen::Vector3d& center, double radius);
  // The sphere through four points (eq. 7: s* = x1 ^ x2 ^ x3 ^ x4, then s = s* I_c^-1, weight 1).
  // @throws std::invalid_argument if the points are coplanar (no finite sphere).
  static Sphere Through(const Point& a, const Point& b, const Point& c, const Point& d);
  static constexpr Sphere FromNullVector(const detail::NullVector& v) { return Sphere(v); }
  // Reads the grade-1 part. @throws std::invalid_argument if other grades are present.
  static Sphere FromMultivector(const Multivector& m, double tolerance = 1e-9);

  constexpr const detail::NullVector& null_vector() const { return v_; }
  Eigen::Vector3d Center() const;
  // rho^2 (negative for an imaginary sphere).
  double Radius2() const;
  // @throws std::domain_error for an imaginary sphere.
  double Radius() const;
  // X . s for a weight-1 X and s: (rho^2 - |x - c|^2) / 2.
  double Inner(const Point& x) const;
  Multivector ToMultivector() const;

 private:
  explicit constexpr Sphere(const detail::NullVector& v) : v_(v) {}
  detail::NullVector v_;
};

}  // namespace graspd::cga
