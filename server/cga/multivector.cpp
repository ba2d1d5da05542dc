// graspd/server/cga/multivector.cpp
#include "server/cga/multivector.h"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "server/cga/detail/product_kernel.h"

namespace graspd::cga {
namespace {

using detail::ProductKind;

Multivector Apply(ProductKind kind, const Multivector& a, const Multivector& b) {
  Multivector out;
  detail::Product(kind, a.data(), b.data(), out.data());
  return out;
}

template <typename SignOfGrade>
Multivector ScaleByGrade(const Multivector& a, SignOfGrade sign_of_grade) {
  Multivector out;
  for (unsigned i = 0; i < Multivector::kSize; ++i)
    out[i] = sign_of_grade(detail::Grade(i)) * a[i];
  return out;
}

}  // namespace

Multivector operator*(const Multivector& a, const Multivector& b) {
  return Apply(ProductKind::kGeometric, a, b);
}
Multivector operator^(const Multivector& a, const Multivector& b) {
  return Apply(ProductKind::kOuter, a, b);
}
Multivector GeometricProduct(const Multivector& a, const Multivector& b) {
  return a * b;
}
Multivector OuterProduct(const Multivector& a, const Multivector& b) {
  return a ^ b;
}
Multivector LeftContraction(const Multivector& a, const Multivector& b) {
  return Apply(ProductKind::kLeftContraction, a, b);
}
Multivector RightContraction(const Multivector& a, const Multivector& b) {
  return Apply(ProductKind::kRightContraction, a, b);
}
double ScalarProduct(const Multivector& a, const Multivector& b) {
  double sum = 0.0;
  for (unsigned i = 0; i < Multivector::kSize; ++i)
    sum += detail::ProductSign(i, i) * a[i] * b[i];
  return sum;
}
Multivector Regressive(const Multivector& a, const Multivector& b) {
  return (a.Undual() ^ b.Undual()).Dual();
}

Multivector Multivector::Reverse() const {
  return ScaleByGrade(*this, detail::ReverseSign);
}
Multivector Multivector::GradeInvolution() const {
  return ScaleByGrade(*this, detail::InvolutionSign);
}
Multivector Multivector::CliffordConjugate() const {
  return ScaleByGrade(*this,
                      [](int g) { return detail::ReverseSign(g) * detail::InvolutionSign(g); });
}
Multivector Multivector::Grade(int k) const {
  return ScaleByGrade(*this, [k](int g) { return g == k ? 1 : 0; });
}

// a I_c: e_i e12345 = sign * e_(i ^ 31), a permutation with signs.
Multivector Multivector::Dual() const {
  Multivector out;
  for (unsigned i = 0; i < kSize; ++i)
    out[i ^ 31u] = detail::ProductSign(i, 31u) * c_[i];
  return out;
}
// I_c^-1 = -I_c because I_c^2 = -1.
Multivector Multivector::Undual() const {
  return -Dual();
}

double Multivector::Norm2() const {
  return ScalarProduct(*this, Reverse());
}
double Multivector::Norm() const {
  return std::sqrt(std::fabs(Norm2()));
}

double Multivector::MaxAbs() const {
  double m = 0.0;
  for (double v : c_)
    m = std::fmax(m, std::fabs(v));
  return m;
}

bool Multivector::IsNearlyEqualTo(const Multivector& other, double tolerance) const {
  for (unsigned i = 0; i < kSize; ++i)
    if (!(std::fabs(c_[i] - other.c_[i]) <= tolerance)) return false;
  return true;
}

Multivector Multivector::VersorInverse() const {
  const Multivector reverse = Reverse();
  const Multivector square = *this * reverse;
  const double s = square[0];
  const double scale = std::fmax(1.0, MaxAbs() * MaxAbs());
  if (std::fabs(s) <= 1e-300 || (square - Scalar(s)).MaxAbs() > 1e-9 * scale) {
    throw std::domain_error("VersorInverse: a ~a is not an invertible scalar (" +
                            square.ToString() + "); use Inverse() for a general multivector");
  }
  return reverse / s;
}

Multivector Multivector::Inverse() const {
  // Column j of the left-multiplication matrix is a * e_j.
  Eigen::Matrix<double, kSize, kSize> left;
  for (unsigned j = 0; j < kSize; ++j) {
    for (unsigned i = 0; i < kSize; ++i)
      left(static_cast<int>(i ^ j), static_cast<int>(j)) = detail::ProductSign(i, j) * c_[i];
  }
  Eigen::FullPivLU<Eigen::Matrix<double, kSize, kSize>> lu(left);
  // Pivots below 1e-12 of the largest count as zero: such a multivector has no inverse worth
  // the name (a null vector, a degenerate sum of blades).
  lu.setThreshold(1e-12);
  if (MaxAbs() == 0.0 || !lu.isInvertible()) {
    throw std::domain_error("Inverse: multivector is not invertible: " + ToString());
  }
  Eigen::Matrix<double, kSize, 1> unit = Eigen::Matrix<double, kSize, 1>::Zero();
  unit(0) = 1.0;
  const Eigen::Matrix<double, kSize, 1> x = lu.solve(unit);
  Multivector out;
  for (unsigned i = 0; i < kSize; ++i)
    out[i] = x(static_cast<int>(i));
  return out;
}

Multivector SeriesExp(const Multivector& a) {
  // Scale so the series converges fast, then square back: exp(a) = exp(a / 2^k)^(2^k).
  int halvings = 0;
  double size = a.MaxAbs();
  while (size > 0.125) {
    size *= 0.5;
    ++halvings;
  }
  const Multivector x = a * std::ldexp(1.0, -halvings);
  Multivector sum = Multivector::Scalar(1.0);
  Multivector term = Multivector::Scalar(1.0);
  for (int n = 1; n <= 30; ++n) {
    term = term * x / static_cast<double>(n);
    sum += term;
  }
  for (int k = 0; k < halvings; ++k)
    sum = sum * sum;
  return sum;
}

std::string BladeName(unsigned mask) {
  if (mask == 0) return "1";
  std::string name = "e";
  for (int k = 0; k < 5; ++k)
    if (mask & (1u << k)) name += static_cast<char>('1' + k);
  return name;
}

unsigned ParseBladeName(std::string_view name) {
  if (name == "1") return 0;
  if (name.size() < 2 || name.size() > 6 || name[0] != 'e') {
    throw std::invalid_argument("not a blade name of G(4,1): '" + std::string(name) + "'");
  }
  unsigned mask = 0;
  int previous = 0;
  for (char ch : name.substr(1)) {
    const int k = ch - '0';
    if (k < 1 || k > 5 || k <= previous) {
      throw std::invalid_argument("not a blade name of G(4,1) (indices 1..5, ascending): '" +
                                  std::string(name) + "'");
    }
    mask |= 1u << (k - 1);
    previous = k;
  }
  return mask;
}

Multivector Multivector::FromTerms(
    std::initializer_list<std::pair<std::string_view, double>> terms) {
  Multivector m;
  for (const auto& [name, value] : terms)
    m[ParseBladeName(name)] += value;
  return m;
}

std::string Multivector::ToString() const {
  std::string out;
  for (unsigned i = 0; i < kSize; ++i) {
    if (c_[i] == 0.0) continue;
    char buffer[64];
    const double v = c_[i];
    if (out.empty()) {
      std::snprintf(buffer, sizeof buffer, "%.17g", v);
    } else {
      std::snprintf(buffer, sizeof buffer, " %c %.17g", v < 0 ? '-' : '+', std::fabs(v));
    }
    out += buffer;
    if (i != 0) out += " " + BladeName(i);
  }
  return out.empty() ? "0" : out;
}

}  // namespace graspd::cga
