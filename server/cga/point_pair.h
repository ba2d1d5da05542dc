// graspd/server/cga/point_pair.h: a point pair in its direct (OPNS) form.
//
//   P = a ^ b,  a bivector stored as its 10 coefficients on the null-basis bivectors
//   {e12, e13, e23, e1inf, e2inf, e3inf, e1o, e2o, e3o, e_inf ^ e_o} (that order).
// A point x is one of the pair iff x ^ P = 0. Its IPNS form (the meet of a line or circle with
// a sphere) is P I_c; FromMultivector takes either after the caller has chosen.
#pragma once

#include <Eigen/Core>
#include <array>
#include <utility>

#include "server/cga/multivector.h"
#include "server/cga/point.h"

namespace graspd::cga {

class PointPair {
 public:
  static PointPair Through(const Point& a, const Point& b);
  // Reads the grade-2 part. @throws std::invalid_argument if other grades are present.
  static PointPair FromMultivector(const Multivector& m, double tolerance = 1e-9);

  constexpr const std::array<double, 10>& coefficients() const { return c_; }
  // The two points, recovered as (P -+ sqrt(P^2)) (e_inf _| P) normalised.
  // @throws std::domain_error for an imaginary pair (P^2 < 0) or a degenerate one.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> Points() const;
  Multivector ToMultivector() const;

 private:
  std::array<double, 10> c_{};
};

}  // namespace graspd::cga
