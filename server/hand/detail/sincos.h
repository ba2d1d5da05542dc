// graspd/server/hand/detail/sincos.h: sine and cosine of a small batch of angles at once.
//
// The hand's kinematics need cos and sin of seven half-angles per call, and the inverse needs
// two angles per Newton step; the C library's sincos costs about as much as all the motor
// algebra together and cannot be vectorised. Here the batch runs through branch-free loops
// that the compiler vectorises (4 lanes with AVX2):
//   * reduction x = k pi/2 + r, |r| <= pi/4, with pi/2 split in three parts (Cody and Waite;
//     the first two have 33 significant bits, so k * part is exact for |k| < 2^20);
//   * the Taylor polynomials of sin r and cos r to r^15 and r^16 (truncation below 5e-17 on
//     |r| <= pi/4), by Horner in r^2;
//   * the quadrant k mod 4 swaps and negates them.
// The result is within 2 ulp of the exact value (tests/hand/sincos_test.cpp). If any angle of
// a batch has |x| > kReducedRangeLimit or is not finite, the whole batch goes to std::sin and
// std::cos instead.
#pragma once

#include <cmath>

namespace graspd::hand::detail {

inline constexpr double kReducedRangeLimit = 1e5;

inline constexpr double kTwoOverPi = 0.6366197723675814;
inline constexpr double kPiOver2Part1 = 1.5707963267341256;      // 33 bits of pi/2
inline constexpr double kPiOver2Part2 = 6.077100506303966e-11;   // the next 33 bits
inline constexpr double kPiOver2Part3 = 2.0222662487959506e-21;  // the rest

// (-1)^k / (2k+1)! and (-1)^k / (2k)!.
inline constexpr double kSin[8] = {
    1.0,
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362880.0,
    -1.0 / 39916800.0,
    1.0 / 6227020800.0,
    -1.0 / 1307674368000.0,
};
inline constexpr double kCos[9] = {
    1.0,
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40320.0,
    -1.0 / 3628800.0,
    1.0 / 479001600.0,
    -1.0 / 87178291200.0,
    1.0 / 20922789888000.0,
};

// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < N.
template <int N>
inline void SinCos(const double (&x)[N], double (&s)[N], double (&c)[N]) {
  bool in_range = true;
  for (int i = 0; i < N; ++i)
    in_range &= std::fabs(x[i]) <= kReducedRangeLimit;  // NaN: false
  if (!in_range) {
    for (int i = 0; i < N; ++i) {
      s[i] = std::sin(x[i]);
      c[i] = std::cos(x[i]);
    }
    return;
  }
  for (int i = 0; i < N; ++i) {
    // k = round(x 2 / pi) by the 1.5 * 2^52 trick (exact for |k| < 2^51, branch-free).
    const double k = (x[i] * kTwoOverPi + 6755399441055744.0) - 6755399441055744.0;
    const double r = ((x[i] - k * kPiOver2Part1) - k * kPiOver2Part2) - k * kPiOver2Part3;
    const double r2 = r * r;
    double ps = kSin[7], pc = kCos[8];
    for (int j = 6; j >= 0; --j)
      ps = ps * r2 + kSin[j];
    for (int j = 7; j >= 0; --j)
      pc = pc * r2 + kCos[j];
    ps *= r;
    const int quadrant = static_cast<int>(k) & 3;
    const double sr = (quadrant & 1) ? pc : ps;
    const double cr = (quadrant & 1) ? ps : pc;
    s[i] = (quadrant & 2) ? -sr : sr;
    c[i] = ((quadrant + 1) & 2) ? -cr : cr;
  }
}

}  // namespace graspd::hand::detail
