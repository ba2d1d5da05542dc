// graspd/server/cga/line.h: a line in its IPNS (the paper's standard) form, eqs. 11-12, 25.
//
//   L = (X ^ d ^ e_inf) I_c = d I_e + m e_inf,  m = x x d (the Plücker moment),
// a bivector stored as its coefficients on {e12, e13, e23, e1inf, e2inf, e3inf}. With d a unit
// vector, L^2 = -1 and the line's Plücker coordinates are (d, m). Orientation: the line built
// by Through(x, d) points along d; eq. 25's L2o = (x1o ^ e1 ^ e_inf) I_c is Through(x1o, e1).
// The motor cos(theta/2) - sin(theta/2) L (eq. 19) turns by theta right-handed about d.
//
// The same six coefficients also hold any generator of rigid motion (a screw: d.m != 0); Exp of
// such a bivector is a motor. IsLine() tells a true line (d.m = 0) from a screw.
#pragma once

#include <Eigen/Geometry>

#include "server/cga/detail/even3.h"
#include "server/cga/multivector.h"
#include "server/cga/point.h"

namespace graspd::cga {

class Line {
 public:
  // The zero bivector (not a line).
  constexpr Line() = default;
  static constexpr Line FromCoefficients(double e12, double e13, double e23, double e1i, double e2i,
                                         double e3i) {
    Line l;
    l.euclidean_ = {0.0, e12, e13, e23};
    l.e1i_ = e1i;
    l.e2i_ = e2i;
    l.e3i_ = e3i;
    return l;
  }
  // The line through point x along direction d, with |d| normalised to 1.
  // @throws std::invalid_argument if d is zero or an input is not finite.
  static Line Through(const Eigen::Vector3d& x, const Eigen::Vector3d& direction);
  // (a ^ b ^ e_inf) I_c, normalised: the line from a towards b.
  // @throws std::invalid_argument if the points coincide.
  static Line FromPoints(const Point& a, const Point& b);
  // Reads the e_ij and e_i e_inf parts. @throws std::invalid_argument if m has other parts.
  static Line FromMultivector(const Multivector& m, double tolerance = 1e-9);

  constexpr double e12() const { return euclidean_.e12; }
  constexpr double e13() const { return euclidean_.e13; }
  constexpr double e23() const { return euclidean_.e23; }
  constexpr double e1i() const { return e1i_; }
  constexpr double e2i() const { return e2i_; }
  constexpr double e3i() const { return e3i_; }

  // d (not normalised unless the line is) and m = x x d.
  Eigen::Vector3d Direction() const { return {euclidean_.e23, -euclidean_.e13, euclidean_.e12}; }
  Eigen::Vector3d Moment() const { return {e1i_, e2i_, e3i_}; }
  // The point of the line nearest the origin: d x m / |d|^2.
  Eigen::Vector3d PointNearestOrigin() const;
  // Scaled so that |d| = 1 (L^2 = -1). @throws std::domain_error if d = 0.
  Line Normalized() const;
  // Whether d.m = 0 to the tolerance (relative to |d||m|).
  bool IsLine(double tolerance = 1e-9) const;
  Multivector ToMultivector() const;

  friend constexpr Line operator*(double s, const Line& l) {
    return FromCoefficients(s * l.e12(), s * l.e13(), s * l.e23(), s * l.e1i_, s * l.e2i_,
                            s * l.e3i_);
  }
  friend constexpr Line operator+(const Line& a, const Line& b) {
    return FromCoefficients(a.e12() + b.e12(), a.e13() + b.e13(), a.e23() + b.e23(),
                            a.e1i_ + b.e1i_, a.e2i_ + b.e2i_, a.e3i_ + b.e3i_);
  }

  // Dual-quaternion parts: L = B + eps P with B the Euclidean bivector, P pure (detail/even3.h).
  constexpr const detail::Even3& euclidean_part() const { return euclidean_; }
  constexpr detail::Even3 infinity_part() const {
    return detail::EvenOfInfinityPart({e1i_, e2i_, e3i_, 0.0});
  }
  static constexpr Line FromParts(const detail::Even3& b, const detail::Even3& p) {
    const detail::InfinityPart q = detail::InfinityPartOf(p);
    return FromCoefficients(b.e12, b.e13, b.e23, q.e1i, q.e2i, q.e3i);
  }

 private:
  detail::Even3 euclidean_;  // scalar part unused (always 0)
  double e1i_ = 0.0, e2i_ = 0.0, e3i_ = 0.0;
};

}  // namespace graspd::cga
