// graspd/server/cga/detail/null_basis.h: coefficients in the null basis {e1, e2, e3, e_inf, e_o}.
//
// The typed entities store their coefficients on blades written with e_inf and e_o, as the
// paper does. A null-basis blade is a Euclidean part X (mask over e1, e2, e3) wedged with one of
// {nothing, e_inf, e_o, e_inf ^ e_o}. Because e4 = e_inf/2 - e_o, e5 = e_inf/2 + e_o and
// e4 ^ e5 = e_inf ^ e_o, for each X:
//   X^e4 = (X^e_inf)/2 - X^e_o,  X^e5 = (X^e_inf)/2 + X^e_o,  X^e4^e5 = X^e_inf^e_o,
//   so  c[X^e_inf] = (c[X^e4] + c[X^e5]) / 2,  c[X^e_o] = c[X^e5] - c[X^e4].
#pragma once

#include "server/cga/multivector.h"

namespace graspd::cga::detail {

enum class NullPart : unsigned { kNone = 0, kInf = 1, kOrigin = 2, kInfOrigin = 3 };

// Coefficient of the null-basis blade X ^ part in m.
inline double NullCoefficient(const Multivector& m, unsigned euclidean_mask, NullPart part) {
  const unsigned x = euclidean_mask & 7u;
  switch (part) {
    case NullPart::kNone:
      return m[x];
    case NullPart::kInf:
      return 0.5 * (m[x | 8u] + m[x | 16u]);
    case NullPart::kOrigin:
      return m[x | 16u] - m[x | 8u];
    case NullPart::kInfOrigin:
      return m[x | 24u];
  }
  return 0.0;
}

// Adds value * (X ^ part) to m.
inline void AddNullBlade(Multivector& m, unsigned euclidean_mask, NullPart part, double value) {
  const unsigned x = euclidean_mask & 7u;
  switch (part) {
    case NullPart::kNone:
      m[x] += value;
      return;
    case NullPart::kInf:
      m[x | 8u] += value;
      m[x | 16u] += value;
      return;
    case NullPart::kOrigin:
      m[x | 8u] -= 0.5 * value;
      m[x | 16u] += 0.5 * value;
      return;
    case NullPart::kInfOrigin:
      m[x | 24u] += value;
      return;
  }
}

}  // namespace graspd::cga::detail
