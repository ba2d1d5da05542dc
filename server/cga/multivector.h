// graspd/server/cga/multivector.h: a general multivector of the conformal geometric algebra
// G(4,1) (the paper's section 3).
//
// Basis. e1, e2, e3 span Euclidean space; e4 squares to +1 and e5 to -1. The null vectors are
//   e_inf = e4 + e5 (the point at infinity, eq. 3),  e_o = (e5 - e4) / 2 (the origin, eq. 4),
// so e_inf . e_o = -1, and E = e4 e5 = e_inf ^ e_o. The pseudoscalar is I_c = e12345 with
// I_c^2 = -1; I_e = e123 is the Euclidean one.
//
// Storage. 32 coefficients indexed by blade mask: bit k-1 set <=> e_k is a factor, factors in
// ascending order. Index 0 is the scalar, 1 = e1, 2 = e2, 3 = e12, 4 = e3, ..., 31 = e12345.
//
// Products (all bilinear, computed by one vectorised kernel, see detail/product_kernel.cpp):
//   a * b                geometric product
//   a ^ b                outer (wedge) product
//   LeftContraction      a _| b, the grade |b|-|a| part of each blade product (0 if negative)
//   RightContraction     a |_ b
//   ScalarProduct        <a b>_0
//   Regressive           a v b = Dual(Undual(a) ^ Undual(b)): the meet of two direct (OPNS)
//                        blades whose spans together fill the space.
// Unary: Reverse (~a), GradeInvolution, CliffordConjugate (= reverse of the involution),
// Grade(k), Dual (a I_c), Undual (a I_c^-1 = -a I_c), Norm2 = <a ~a>_0 (may be negative in this
// metric), Norm = sqrt|Norm2|, VersorInverse (~a / <a ~a>_0, for versors), Inverse (general).
//
// A Multivector is a plain value; nothing allocates.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

#include "server/cga/detail/blades.h"

namespace graspd::cga {

class Multivector {
 public:
  static constexpr int kSize = detail::kBladeCount;

  // The zero multivector.
  constexpr Multivector() = default;

  // A scalar.
  static constexpr Multivector Scalar(double value) {
    Multivector m;
    m.c_[0] = value;
    return m;
  }

  // value * e_mask (mask as documented above).
  static constexpr Multivector Blade(unsigned mask, double value = 1.0) {
    Multivector m;
    m.c_[mask & 31u] = value;
    return m;
  }

  // Sum of (blade name, coefficient) pairs; names as BladeName() writes them ("1", "e13", ...).
  // @throws std::invalid_argument on a name that is not a blade of G(4,1).
  static Multivector FromTerms(std::initializer_list<std::pair<std::string_view, double>> terms);

  constexpr double operator[](unsigned mask) const { return c_[mask]; }
  constexpr double& operator[](unsigned mask) { return c_[mask]; }
  constexpr const std::array<double, kSize>& coefficients() const { return c_; }
  const double* data() const { return c_.data(); }
  double* data() { return c_.data(); }

  // Linear structure.
  constexpr Multivector& operator+=(const Multivector& o) {
    for (int i = 0; i < kSize; ++i)
      c_[i] += o.c_[i];
    return *this;
  }
  constexpr Multivector& operator-=(const Multivector& o) {
    for (int i = 0; i < kSize; ++i)
      c_[i] -= o.c_[i];
    return *this;
  }
  constexpr Multivector& operator*=(double s) {
    for (double& v : c_)
      v *= s;
    return *this;
  }
  friend constexpr Multivector operator+(Multivector a, const Multivector& b) { return a += b; }
  friend constexpr Multivector operator-(Multivector a, const Multivector& b) { return a -= b; }
  friend constexpr Multivector operator*(Multivector a, double s) { return a *= s; }
  friend constexpr Multivector operator*(double s, Multivector a) { return a *= s; }
  friend constexpr Multivector operator/(Multivector a, double s) { return a *= 1.0 / s; }
  friend constexpr Multivector operator-(Multivector a) { return a *= -1.0; }
  friend constexpr bool operator==(const Multivector&, const Multivector&) = default;

  // Products.
  friend Multivector operator*(const Multivector& a, const Multivector& b);  // geometric
  friend Multivector operator^(const Multivector& a, const Multivector& b);  // outer
  friend Multivector operator~(const Multivector& a) { return a.Reverse(); }

  // Unary operations (see the header comment).
  Multivector Reverse() const;
  Multivector GradeInvolution() const;
  Multivector CliffordConjugate() const;
  Multivector Grade(int k) const;
  Multivector Dual() const;
  Multivector Undual() const;
  double Norm2() const;
  double Norm() const;

  // ~a / <a ~a>_0. Valid for versors (products of invertible vectors), where a ~a is a scalar.
  // @throws std::domain_error when <a ~a>_0 is zero or a ~a is not a scalar (to 1e-9 relative).
  Multivector VersorInverse() const;

  // The multiplicative inverse of any invertible multivector (left = right inverse), by solving
  // the 32 x 32 system of left multiplication.
  // @throws std::domain_error when the multivector is not invertible (singular to 1e-12).
  Multivector Inverse() const;

  // Largest absolute coefficient; and whether every coefficient of a - b is within tol.
  double MaxAbs() const;
  bool IsNearlyEqualTo(const Multivector& other, double tolerance) const;

  // Human-readable sum of terms, e.g. "1 + 2 e12 - 0.5 e45".
  std::string ToString() const;

 private:
  std::array<double, kSize> c_{};
};

Multivector GeometricProduct(const Multivector& a, const Multivector& b);
Multivector OuterProduct(const Multivector& a, const Multivector& b);
Multivector LeftContraction(const Multivector& a, const Multivector& b);
Multivector RightContraction(const Multivector& a, const Multivector& b);
double ScalarProduct(const Multivector& a, const Multivector& b);
Multivector Regressive(const Multivector& a, const Multivector& b);

// Exponential by its power series with scaling and squaring; exact enough (1e-15 relative) to
// serve as the reference that the closed forms of Motor::Exp are tested against.
Multivector SeriesExp(const Multivector& a);

// Blade name in the oracle's spelling: "1" for the scalar, else "e" + ascending indices.
std::string BladeName(unsigned mask);
// @throws std::invalid_argument for a name that is not a blade of G(4,1).
unsigned ParseBladeName(std::string_view name);

namespace basis {
inline constexpr Multivector kOne = Multivector::Scalar(1.0);
inline constexpr Multivector kE1 = Multivector::Blade(0b00001);
inline constexpr Multivector kE2 = Multivector::Blade(0b00010);
inline constexpr Multivector kE3 = Multivector::Blade(0b00100);
inline constexpr Multivector kE4 = Multivector::Blade(0b01000);
inline constexpr Multivector kE5 = Multivector::Blade(0b10000);
inline constexpr Multivector kEInf = kE4 + kE5;
inline constexpr Multivector kEOrigin = 0.5 * (kE5 - kE4);
inline constexpr Multivector kIc = Multivector::Blade(0b11111);  // e12345
inline constexpr Multivector kIe = Multivector::Blade(0b00111);  // e123
inline constexpr Multivector kE = Multivector::Blade(0b11000);   // e4 e5 = e_inf ^ e_o
}  // namespace basis

}  // namespace graspd::cga
