// graspd/server/cga/plane.h: a plane in its IPNS (the paper's standard) form, eq. 9,
// and reflection in it, eq. 13.
//
//   pi = n + d e_inf,  |n| = 1 for a normalised plane, d the Hesse distance: X . pi = n.x - d,
// so a point lies on the plane iff n.x = d, and n.x - d is its signed distance. Stored as
// {n1, n2, n3, d} (the e_o coefficient of a plane is zero). The direct form is the 4-vector
// pi* = x1 ^ x2 ^ x3 ^ e_inf of eq. 8; Through() builds it and converts so that n points along
// (b - a) x (c - a).
#pragma once

#include <Eigen/Core>

#include "server/cga/multivector.h"
#include "server/cga/point.h"

namespace graspd::cga {

class Plane {
 public:
  // @throws std::invalid_argument if the normal is zero or not finite.
  static Plane FromNormalDistance(const Eigen::Vector3d& normal, double distance);
  // Through three points (eq. 8, then pi = I_c pi* as eq. 9), normalised.
  // @throws std::invalid_argument if the points are collinear.
  static Plane Through(const Point& a, const Point& b, const Point& c);
  // @throws std::invalid_argument if m is not of the form n + d e_inf.
  static Plane FromMultivector(const Multivector& m, double tolerance = 1e-9);

  Eigen::Vector3d Normal() const { return Eigen::Vector3d(n1_, n2_, n3_); }
  double Distance() const { return d_; }
  double SignedDistance(const Eigen::Vector3d& x) const { return Normal().dot(x) - d_; }
  detail::NullVector null_vector() const { return {n1_, n2_, n3_, d_, 0.0}; }
  static Plane FromNullVector(const detail::NullVector& v) { return Plane(v.x, v.y, v.z, v.inf); }
  Multivector ToMultivector() const;

 private:
  Plane(double n1, double n2, double n3, double d) : n1_(n1), n2_(n2), n3_(n3), d_(d) {}
  double n1_, n2_, n3_, d_;
};

// Reflection of a point in a plane, eq. 13. The paper writes Q' = pi Q pi^-1; for a vector Q
// the reflection is -pi Q pi^-1 (a vector anticommutes past the plane's normal), and the
// paper's sign would return the mirrored point with weight -1, flipping the sign of every later
// inner product with it. graspd keeps the weight: the result is the mirror image, weight
// unchanged.
Point Reflect(const Plane& plane, const Point& x);

// The same for any multivector of grade k: (-1)^k pi Q pi^-1 (pi normalised).
Multivector Reflect(const Plane& plane, const Multivector& q, int grade);

}  // namespace graspd::cga
