// Tests of the general Multivector: the vectorised kernel against the plain table loop, and the
// algebra's defining identities.
#include "server/cga/multivector.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "server/cga/detail/product_kernel.h"
#include "tests/cga/random_entities.h"

namespace graspd::cga {
namespace {

using namespace basis;
using detail::ProductKind;

// Products of order-1 coefficients sum 32 terms: 1e-13 leaves room for rounding only.
constexpr double kRoundoff = 1e-13;

Multivector Naive(ProductKind kind, const Multivector& a, const Multivector& b) {
  Multivector out;
  detail::NaiveProduct(kind, a.data(), b.data(), out.data());
  return out;
}

// The vectorised kernel equals the naive blade-pair loop for every product kind.
TEST(Multivector, KernelMatchesNaiveLoopForEveryProduct) {
  testing::RandomEntities random(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Multivector a = random.General(), b = random.General();
    EXPECT_TRUE((a * b).IsNearlyEqualTo(Naive(ProductKind::kGeometric, a, b), kRoundoff));
    EXPECT_TRUE((a ^ b).IsNearlyEqualTo(Naive(ProductKind::kOuter, a, b), kRoundoff));
    EXPECT_TRUE(LeftContraction(a, b).IsNearlyEqualTo(Naive(ProductKind::kLeftContraction, a, b),
                                                      kRoundoff));
    EXPECT_TRUE(RightContraction(a, b).IsNearlyEqualTo(Naive(ProductKind::kRightContraction, a, b),
                                                       kRoundoff));
    EXPECT_NEAR(ScalarProduct(a, b), Naive(ProductKind::kScalar, a, b)[0], kRoundoff);
  }
}

// The portable copy of the kernel (what CPUs without AVX2 run) agrees with the naive loop too.
TEST(Multivector, PortableKernelMatchesNaiveLoop) {
  testing::RandomEntities random(8);
  for (int trial = 0; trial < 50; ++trial) {
    const Multivector a = random.General(), b = random.General();
    for (ProductKind kind : {ProductKind::kGeometric, ProductKind::kOuter,
                             ProductKind::kLeftContraction, ProductKind::kRightContraction}) {
      Multivector portable;
      detail::PortableProduct(kind, a.data(), b.data(), portable.data());
      EXPECT_TRUE(portable.IsNearlyEqualTo(Naive(kind, a, b), kRoundoff))
          << "kind " << static_cast<int>(kind);
    }
  }
}

// Each basis vector squares to its metric signature; e_inf and e_o are null with e_inf.e_o = -1.
TEST(Multivector, MetricOfTheConformalBasis) {
  EXPECT_EQ(kE1 * kE1, kOne);
  EXPECT_EQ(kE4 * kE4, kOne);
  EXPECT_EQ(kE5 * kE5, -kOne);
  EXPECT_TRUE((kEInf * kEInf).IsNearlyEqualTo(Multivector(), 0.0));
  EXPECT_TRUE((kEOrigin * kEOrigin).IsNearlyEqualTo(Multivector(), 0.0));
  EXPECT_DOUBLE_EQ(ScalarProduct(kEInf, kEOrigin), -1.0);
  EXPECT_EQ(kIc * kIc, -kOne);
  EXPECT_EQ(kE, kEInf ^ kEOrigin);
}

// The geometric product is associative and distributes; a b = a.b + a^b for vectors.
TEST(Multivector, AssociativeAndSplitsForVectors) {
  testing::RandomEntities random(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Multivector a = random.General(1), b = random.General(1), c = random.General(1);
    EXPECT_TRUE(((a * b) * c).IsNearlyEqualTo(a * (b * c), 1e-12));
    EXPECT_TRUE((a * (b + c)).IsNearlyEqualTo(a * b + a * c, 1e-12));
    const Multivector u = random.General(1).Grade(1), v = random.General(1).Grade(1);
    EXPECT_TRUE((u * v).IsNearlyEqualTo(LeftContraction(u, v) + (u ^ v), 1e-13));
  }
}

// Reversion reverses products; involution is an automorphism; conjugate is both.
TEST(Multivector, InvolutionsBehaveOnProducts) {
  testing::RandomEntities random(3);
  const Multivector a = random.General(1), b = random.General(1);
  EXPECT_TRUE((~(a * b)).IsNearlyEqualTo(~b * ~a, 1e-12));
  EXPECT_TRUE(
      (a * b).GradeInvolution().IsNearlyEqualTo(a.GradeInvolution() * b.GradeInvolution(), 1e-12));
  EXPECT_TRUE((a * b).CliffordConjugate().IsNearlyEqualTo(
      b.CliffordConjugate() * a.CliffordConjugate(), 1e-12));
}

// Grade projections sum back to the multivector.
TEST(Multivector, GradesPartitionTheCoefficients) {
  testing::RandomEntities random(4);
  const Multivector a = random.General();
  Multivector sum;
  for (int k = 0; k <= 5; ++k)
    sum += a.Grade(k);
  EXPECT_EQ(sum, a);
  EXPECT_EQ(a.Grade(6), Multivector());
}

// Dual is right multiplication by I_c and Undual undoes it.
TEST(Multivector, DualIsMultiplicationByThePseudoscalar) {
  testing::RandomEntities random(5);
  const Multivector a = random.General();
  EXPECT_TRUE(a.Dual().IsNearlyEqualTo(a * kIc, kRoundoff));
  EXPECT_TRUE(a.Dual().Undual().IsNearlyEqualTo(a, kRoundoff));
}

// The regressive product: I_c is its unit, and two planes meet in their common line.
TEST(Multivector, RegressiveProductMeetsPlanesInALine) {
  testing::RandomEntities random(6);
  const Multivector a = random.General();
  EXPECT_TRUE(Regressive(kIc, a).IsNearlyEqualTo(a, kRoundoff));
  // Planes z = 0 and x = 0 (direct forms) share the y axis.
  auto point = [](double x, double y, double z) {
    return x * kE1 + y * kE2 + z * kE3 + 0.5 * (x * x + y * y + z * z) * kEInf + kEOrigin;
  };
  const Multivector z0 = point(0, 0, 0) ^ point(1, 0, 0) ^ point(0, 1, 0) ^ kEInf;
  const Multivector x0 = point(0, 0, 0) ^ point(0, 1, 0) ^ point(0, 0, 1) ^ kEInf;
  const Multivector line = Regressive(z0, x0);
  ASSERT_GT(line.MaxAbs(), 0.0);
  for (double y : {-2.0, 0.5, 3.0}) {
    EXPECT_LT((point(0, y, 0) ^ line).MaxAbs(), 1e-12) << "y = " << y;
  }
  EXPECT_GT((point(1, 0, 0) ^ line).MaxAbs(), 0.1);
}

// The general inverse is a two-sided inverse of random multivectors.
TEST(Multivector, InverseOfGeneralMultivectors) {
  testing::RandomEntities random(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Multivector a = random.General(1);
    const Multivector inverse = a.Inverse();
    EXPECT_TRUE((a * inverse).IsNearlyEqualTo(kOne, 1e-9));
    EXPECT_TRUE((inverse * a).IsNearlyEqualTo(kOne, 1e-9));
  }
}

// A null vector has no inverse; a sum of blades that is not a versor has no versor inverse.
TEST(Multivector, NonInvertibleInputsAreRefused) {
  EXPECT_THROW((void)kEInf.Inverse(), std::domain_error);
  EXPECT_THROW((void)Multivector().Inverse(), std::domain_error);
  EXPECT_THROW((void)(kOne + 2.0 * kE1 + Multivector::Blade(0b00110)).VersorInverse(),
               std::domain_error);
  try {
    (void)kEInf.VersorInverse();
    FAIL() << "expected domain_error";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("VersorInverse"), std::string::npos);
  }
}

// The series exponential of a rotation bivector is cos + sin B.
TEST(Multivector, SeriesExpOfARotationBivector) {
  const double angle = 0.7;
  const Multivector b = angle * Multivector::Blade(0b011);  // e12, squares to -1
  EXPECT_TRUE(SeriesExp(b).IsNearlyEqualTo(
      Multivector::Scalar(std::cos(angle)) + std::sin(angle) * Multivector::Blade(0b011), 1e-14));
}

// Blade names round-trip; bad names are refused with the name in the message.
TEST(Multivector, BladeNamesRoundTrip) {
  for (unsigned mask = 0; mask < 32; ++mask)
    EXPECT_EQ(ParseBladeName(BladeName(mask)), mask);
  EXPECT_EQ(BladeName(0b10101), "e135");
  for (const char* bad : {"e", "e21", "e6", "x12", "e1234567", "e11"}) {
    try {
      (void)ParseBladeName(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(Multivector::FromTerms({{"1", 2.0}, {"e45", -1.0}}).ToString(), "2 - 1 e45");
}

}  // namespace
}  // namespace graspd::cga
