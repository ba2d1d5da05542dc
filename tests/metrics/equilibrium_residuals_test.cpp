// graspd/tests/metrics/equilibrium_residuals_test.cpp: the paper's equilibrium residuals
// (eqs. 43, 44, 47, 49-51) against closed forms.
#include "server/metrics/equilibrium_residuals.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::EquatorTriple;

// Sums of a few unit vectors: rounding ~1e-16 per term.
constexpr double kTolerance = 1e-14;

// Eq. 43/44: normals 120 degrees apart sum to zero and, pointing at the centre, have no moment.
TEST(EquilibriumResiduals, EquatorTripleIsInEquilibrium) {
  const auto r = EqualForceResiduals(EquatorTriple(0.03));
  EXPECT_NEAR(r.force, 0.0, kTolerance);
  EXPECT_NEAR(r.moment, 0.0, kTolerance);
  EXPECT_NEAR(r.torque_length_m, 0.03, 1e-16);
}

// Normals at 0, 90 and 180 degrees sum to the 90-degree one: force residual |n2| / 3 = 1/3.
TEST(EquilibriumResiduals, BiasedTripleHasClosedFormForceResidual) {
  const auto contacts = testing::OnSphere({{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}});
  const auto r = EqualForceResiduals(contacts);
  EXPECT_TRUE(r.force_sum_O.isApprox(Eigen::Vector3d(0, -1, 0), kTolerance));
  EXPECT_NEAR(r.force, 1.0 / 3.0, kTolerance);
  EXPECT_NEAR(r.moment, 0.0, kTolerance);  // all normals through the centre
}

// A triple biased by an angle d: normals at 0, 120 + d, 240 degrees (inward: minus those
// directions) give |S_F| = |(1 + cos(120+d) + cos 240, sin(120+d) + sin 240)|.
TEST(EquilibriumResiduals, RotatedTripleHasClosedFormForceResidual) {
  const double d = 0.2;
  const double a[3] = {0.0, 2.0 * std::numbers::pi / 3.0 + d, 4.0 * std::numbers::pi / 3.0};
  std::vector<Eigen::Vector3d> dirs;
  for (double angle : a)
    dirs.emplace_back(std::cos(angle), std::sin(angle), 0.0);
  const auto r = EqualForceResiduals(testing::OnSphere(dirs));
  const double sx = std::cos(a[0]) + std::cos(a[1]) + std::cos(a[2]);
  const double sy = std::sin(a[0]) + std::sin(a[1]) + std::sin(a[2]);
  EXPECT_NEAR(r.force, std::hypot(sx, sy) / 3.0, kTolerance);
}

// Moments: a contact off the line through the reference point. Two opposed box-face contacts
// at (+1, 0.5, 0) and (-1, -0.5, 0) with normals -x and +x: forces cancel, moments add up to
// 2 * (0.5 z) = z, so moment residual |S_M| / (rho * 2) with rho = |(1, 0.5, 0)|.
TEST(EquilibriumResiduals, OffsetPairHasClosedFormMomentResidual) {
  const std::vector<Contact> contacts = {{{1.0, 0.5, 0.0}, {-1, 0, 0}},
                                         {{-1.0, -0.5, 0.0}, {1, 0, 0}}};
  const auto r = EqualForceResiduals(contacts);
  EXPECT_NEAR(r.force, 0.0, kTolerance);
  EXPECT_TRUE(r.moment_sum_O.isApprox(Eigen::Vector3d(0, 0, 1), kTolerance));
  EXPECT_NEAR(r.moment, 1.0 / (2.0 * std::hypot(1.0, 0.5)), kTolerance);
  // Taken about the first contact instead, the moment is that of the second force alone.
  const auto about_first = EqualForceResiduals(contacts, {{1.0, 0.5, 0.0}, 1.0});
  EXPECT_TRUE(about_first.moment_sum_O.isApprox(
      Eigen::Vector3d(-2, -1, 0).cross(Eigen::Vector3d(1, 0, 0)), kTolerance));
}

// Styles two/three (eqs. 49-51): x1, x2 50 mm apart on one side of a cylinder, x3 opposite
// between them; F3 = 2 F1 = 2 F2 balances forces and moments, equal forces do not.
TEST(EquilibriumResiduals, ParallelGraspBalancesWithDoubledMiddleForce) {
  const double r = 0.04;
  const std::vector<Contact> contacts = {
      {{r, 0.0, -0.025}, {-1, 0, 0}}, {{r, 0.0, 0.025}, {-1, 0, 0}}, {{-r, 0.0, 0.0}, {1, 0, 0}}};
  const std::vector<double> forces = {1.0, 1.0, 2.0};
  const auto balanced = WeightedForceResiduals(contacts, forces);
  EXPECT_NEAR(balanced.force, 0.0, kTolerance);
  EXPECT_NEAR(balanced.moment, 0.0, kTolerance);
  const auto equal = EqualForceResiduals(contacts);
  EXPECT_NEAR(equal.force, 1.0 / 3.0, kTolerance);  // |(-1 - 1 + 1) x| / 3
}

// Eq. 47: N2 is N1 reflected about N3's line.
TEST(EquilibriumResiduals, SymmetricNormalsResidualOfEq47) {
  const Eigen::Vector3d n3(0, 0, 1);
  const Eigen::Vector3d n1 = Eigen::Vector3d(1, 0, 1).normalized();
  EXPECT_NEAR(SymmetricNormalsResidual(n1, Eigen::Vector3d(-1, 0, 1).normalized(), n3), 0.0,
              kTolerance);
  // n2 = n1: the reflection (-1, 0, 1)/sqrt2 misses it by |(-2, 0, 0)|/sqrt2 = sqrt2; halved.
  EXPECT_NEAR(SymmetricNormalsResidual(n1, n1, n3), std::sqrt(0.5), kTolerance);
}

// Nothing to balance: no contacts or all-zero forces give zero residuals, not NaN.
TEST(EquilibriumResiduals, EmptyInputGivesZero) {
  const auto r = EqualForceResiduals({});
  EXPECT_EQ(r.force, 0.0);
  EXPECT_EQ(r.moment, 0.0);
  const auto contacts = EquatorTriple();
  const std::vector<double> zero = {0.0, 0.0, 0.0};
  EXPECT_EQ(WeightedForceResiduals(contacts, zero).force, 0.0);
}

}  // namespace
}  // namespace graspd::metrics
