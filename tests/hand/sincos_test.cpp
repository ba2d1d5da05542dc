// Tests of server/hand/detail/sincos.h, the batched sine and cosine of the kinematics.
#include "server/hand/detail/sincos.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace graspd::hand::detail {
namespace {

// Against the C library: a few units in the last place of values of size <= 1.
constexpr double kAbsoluteTolerance = 4e-16;

// Over the joints' half-angles and far beyond, every lane agrees with std::sin/std::cos.
TEST(SinCosTest, AgreesWithTheCLibrary) {
  std::mt19937_64 rng(41);
  for (double range : {0.8, 1.6, 4.0, 100.0, 1e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    double worst = 0.0;
    for (int i = 0; i < 20000; ++i) {
      double x[8], s[8], c[8];
      for (double& v : x)
        v = u(rng);
      SinCos(x, s, c);
      for (int k = 0; k < 8; ++k) {
        worst = std::fmax(worst, std::fabs(s[k] - std::sin(x[k])));
        worst = std::fmax(worst, std::fabs(c[k] - std::cos(x[k])));
      }
    }
    EXPECT_LE(worst, kAbsoluteTolerance) << "range " << range;
  }
}

// Quadrant boundaries and exact values.
TEST(SinCosTest, QuadrantBoundaries) {
  const double x[8] = {0.0, M_PI / 4, M_PI / 2, M_PI, -M_PI / 2, 1.5 * M_PI, -0.0, 2 * M_PI};
  double s[8], c[8];
  SinCos(x, s, c);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(s[k], std::sin(x[k]), kAbsoluteTolerance) << x[k];
    EXPECT_NEAR(c[k], std::cos(x[k]), kAbsoluteTolerance) << x[k];
  }
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
}

// A batch with a huge or non-finite angle goes to the C library as a whole.
TEST(SinCosTest, OutOfRangeBatchesUseTheCLibrary) {
  const double x[4] = {0.3, 1e9, NAN, INFINITY};
  double s[4], c[4];
  SinCos(x, s, c);
  EXPECT_EQ(s[0], std::sin(0.3));
  EXPECT_EQ(c[1], std::cos(1e9));
  EXPECT_TRUE(std::isnan(s[2]) && std::isnan(c[3]));
}

}  // namespace
}  // namespace graspd::hand::detail
