// graspd/server/cga/point.h: a conformal point (paper eq. 5).
//
//   X = x + |x|^2 e_inf / 2 + e_o,   stored as its coefficients on {e1, e2, e3, e_inf, e_o}.
//
// A point is a null vector (X . X = 0); it is both its direct (OPNS) and dual (IPNS) form.
// The coefficient of e_o is the point's weight; FromEuclidean makes weight 1, a motor keeps
// the weight, and Euclidean() divides it out. For points of weight 1,
// X . Y = -|x - y|^2 / 2.
#pragma once

#include <Eigen/Core>

#include "server/cga/detail/null_vector.h"
#include "server/cga/multivector.h"

namespace graspd::cga {

class Point {
 public:
  // The origin, e_o.
  constexpr Point() : v_{0.0, 0.0, 0.0, 0.0, 1.0} {}

  static constexpr Point FromEuclidean(double x, double y, double z) {
    return Point(detail::NullVector{x, y, z, 0.5 * (x * x + y * y + z * z), 1.0});
  }
  static Point FromEuclidean(const Eigen::Vector3d& p) {
    return FromEuclidean(p.x(), p.y(), p.z());
  }
  // No check: the caller promises a null vector (e.g. a point scaled by a weight).
  static constexpr Point FromNullVector(const detail::NullVector& v) { return Point(v); }
  // @throws std::invalid_argument if m is not a null vector of non-zero weight (to tolerance,
  //         relative to the largest coefficient).
  static Point FromMultivector(const Multivector& m, double tolerance = 1e-9);

  constexpr double x() const { return v_.x; }
  constexpr double y() const { return v_.y; }
  constexpr double z() const { return v_.z; }
  constexpr double inf() const { return v_.inf; }
  constexpr double weight() const { return v_.o; }
  constexpr const detail::NullVector& null_vector() const { return v_; }

  // Euclidean position (divides out the weight).
  Eigen::Vector3d Euclidean() const { return Eigen::Vector3d(v_.x, v_.y, v_.z) / v_.o; }
  Multivector ToMultivector() const;

 private:
  explicit constexpr Point(const detail::NullVector& v) : v_(v) {}
  detail::NullVector v_;
};

// X . Y (a scalar).
constexpr double Inner(const Point& a, const Point& b) {
  return detail::Inner(a.null_vector(), b.null_vector());
}

// |x - y|^2 from the inner product of the normalised points: -2 X.Y / (w_X w_Y).
constexpr double DistanceSquared(const Point& a, const Point& b) {
  return -2.0 * Inner(a, b) / (a.weight() * b.weight());
}

}  // namespace graspd::cga
