// Tests of the versors: every typed sandwich and composition equals the general Multivector
// product, and motors agree with Eigen's rigid transforms.
#include "server/cga/motor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/cga/random_entities.h"

namespace graspd::cga {
namespace {

using namespace basis;

// Typed closed forms and the 32-coefficient product round differently: 1e-12 for order-1
// inputs.
constexpr double kTypedVsGeneral = 1e-12;

Multivector Sandwich(const Motor& m, const Multivector& x) {
  return m.ToMultivector() * x * ~m.ToMultivector();
}

// eq. 15 as graspd fixes it: 1 - t e_inf / 2 moves a point by +t; the paper's printed
// 1 + t e_inf / 2 moves it by -t.
TEST(Translator, MovesAPointByPlusT) {
  const Eigen::Vector3d t(0.3, -0.2, 1.5), x(1.0, 2.0, 3.0);
  const Motor translator = Translator::FromDisplacement(t);
  EXPECT_LT((translator(Point::FromEuclidean(x)).Euclidean() - (x + t)).norm(), 1e-15);
  const Multivector papers =
      kOne + 0.5 * (t.x() * (kE1 ^ kEInf) + t.y() * (kE2 ^ kEInf) + t.z() * (kE3 ^ kEInf));
  const Point moved =
      Point::FromMultivector(papers * Point::FromEuclidean(x).ToMultivector() * ~papers);
  EXPECT_LT((moved.Euclidean() - (x - t)).norm(), 1e-14);
  EXPECT_LT((Translator::FromDisplacement(t).Displacement() - t).norm(), 0.0 + 1e-15);
  // T = exp(-t e_inf / 2).
  EXPECT_TRUE(
      SeriesExp(-0.5 * (t.x() * (kE1 ^ kEInf) + t.y() * (kE2 ^ kEInf) + t.z() * (kE3 ^ kEInf)))
          .IsNearlyEqualTo(translator.ToMultivector(), 1e-15));
}

// eq. 17/19: cos(theta/2) - sin(theta/2) L turns right-handed about L's direction.
TEST(Motor, RotationTurnsRightHandedAboutTheLine) {
  const Line z_axis = Line::Through({0, 0, 0}, {0, 0, 1});
  const Point x = Motor::Rotation(z_axis, std::numbers::pi / 2)(Point::FromEuclidean(1, 0, 0));
  EXPECT_LT((x.Euclidean() - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  // About a line through (1, 1, 0) along +x, +90 deg takes the offset +z to -y: (1, 1, 1) -> (1, 0,
  // 0).
  const Line offset = Line::Through({1, 1, 0}, {1, 0, 0});
  const Point y = Motor::Rotation(offset, std::numbers::pi / 2)(Point::FromEuclidean(1, 1, 1));
  EXPECT_LT((y.Euclidean() - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  const Rotor r = Rotor::FromAxisAngle({0, 0, 1}, std::numbers::pi / 2);
  EXPECT_LT((Motor(r)(Point::FromEuclidean(1, 0, 0)).Euclidean() - Eigen::Vector3d(0, 1, 0)).norm(),
            1e-15);
}

// The closed-form sandwiches equal M x ~M computed with full multivectors, entity by entity.
TEST(Motor, TypedSandwichesEqualTheGeneralProduct) {
  testing::RandomEntities random(21);
  for (int trial = 0; trial < 100; ++trial) {
    const Motor m = random.RigidMotor();
    const Point x = random.RandomPoint();
    EXPECT_TRUE(
        m(x).ToMultivector().IsNearlyEqualTo(Sandwich(m, x.ToMultivector()), kTypedVsGeneral));
    const Sphere s = Sphere::FromCenterRadius(random.Vector(), random.Uniform(0.1, 1));
    EXPECT_TRUE(
        m(s).ToMultivector().IsNearlyEqualTo(Sandwich(m, s.ToMultivector()), kTypedVsGeneral));
    const Plane pi = Plane::FromNormalDistance(random.UnitVector(), random.Uniform(-1, 1));
    EXPECT_TRUE(
        m(pi).ToMultivector().IsNearlyEqualTo(Sandwich(m, pi.ToMultivector()), kTypedVsGeneral));
    const Line l = Line::Through(random.Vector(), random.UnitVector());
    EXPECT_TRUE(
        m(l).ToMultivector().IsNearlyEqualTo(Sandwich(m, l.ToMultivector()), kTypedVsGeneral));
    const Circle z =
        Circle::Through(random.RandomPoint(), random.RandomPoint(), random.RandomPoint());
    EXPECT_TRUE(
        m(z).ToMultivector().IsNearlyEqualTo(Sandwich(m, z.ToMultivector()), kTypedVsGeneral));
    const PointPair pp = PointPair::Through(random.RandomPoint(), random.RandomPoint());
    EXPECT_TRUE(
        m(pp).ToMultivector().IsNearlyEqualTo(Sandwich(m, pp.ToMultivector()), kTypedVsGeneral));
    const Motor n = random.RigidMotor();
    EXPECT_TRUE(
        m(n).ToMultivector().IsNearlyEqualTo(Sandwich(m, n.ToMultivector()), kTypedVsGeneral));
  }
}

// Motor composition equals the geometric product and applies right to left.
TEST(Motor, CompositionIsTheGeometricProduct) {
  testing::RandomEntities random(22);
  for (int trial = 0; trial < 100; ++trial) {
    const Motor a = random.RigidMotor(), b = random.RigidMotor();
    EXPECT_TRUE((a * b).ToMultivector().IsNearlyEqualTo(a.ToMultivector() * b.ToMultivector(),
                                                        kTypedVsGeneral));
    const Point x = random.RandomPoint();
    EXPECT_LT(((a * b)(x).Euclidean() - a(b(x)).Euclidean()).norm(), 1e-12);
    // ~M undoes M.
    EXPECT_LT((a.Reverse()(a(x)).Euclidean() - x.Euclidean()).norm(), 1e-12);
  }
}

// A motor moves points exactly as the equivalent Eigen rotation + translation does.
TEST(Motor, AgreesWithEigenRigidTransforms) {
  testing::RandomEntities random(23);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::Isometry3d X_AB = Eigen::Isometry3d::Identity();
    X_AB.linear() = random.Rotation().toRotationMatrix();
    X_AB.translation() = random.Vector(2.0);
    const Motor M_AB = Motor::FromIsometry(X_AB);
    const Eigen::Vector3d p_B = random.Vector();
    EXPECT_LT((M_AB(Point::FromEuclidean(p_B)).Euclidean() - X_AB * p_B).norm(), 1e-14);
    EXPECT_LT((M_AB.ToIsometry().matrix() - X_AB.matrix()).cwiseAbs().maxCoeff(), 1e-14);
    // Lines move as their points do.
    const Eigen::Vector3d d = random.UnitVector();
    const Line moved = M_AB(Line::Through(p_B, d));
    EXPECT_LT((moved.Direction() - X_AB.linear() * d).norm(), 1e-14);
    EXPECT_LT((moved.Moment() - (X_AB * p_B).cross(X_AB.linear() * d)).norm(), 1e-13);
  }
  EXPECT_THROW((void)Motor::FromRotationTranslation(2.0 * Eigen::Matrix3d::Identity(), {0, 0, 0}),
               std::invalid_argument);
}

// The closed-form exponential equals the power series; Log inverts it: Log(Exp(L)) = L.
TEST(Motor, ExpMatchesSeriesAndLogInvertsIt) {
  testing::RandomEntities random(24);
  for (int trial = 0; trial < 200; ++trial) {
    const Line generator = random.Generator();
    const Motor m = Motor::Exp(generator);
    EXPECT_TRUE(m.ToMultivector().IsNearlyEqualTo(SeriesExp(generator.ToMultivector()), 1e-12));
    const Line back = m.Log();
    EXPECT_TRUE(back.ToMultivector().IsNearlyEqualTo(generator.ToMultivector(), 1e-9))
        << "generator " << generator.ToMultivector().ToString() << " log "
        << back.ToMultivector().ToString();
  }
  // Pure translations and the identity have no rotation: the series forms take over.
  const Line translation = Line::FromCoefficients(0, 0, 0, 0.5, -0.25, 1.0);
  EXPECT_TRUE(Motor::Exp(translation)
                  .ToMultivector()
                  .IsNearlyEqualTo(SeriesExp(translation.ToMultivector()), 1e-15));
  EXPECT_TRUE(Motor::Exp(translation)
                  .Log()
                  .ToMultivector()
                  .IsNearlyEqualTo(translation.ToMultivector(), 1e-15));
  EXPECT_TRUE(Motor().Log().ToMultivector().IsNearlyEqualTo(Multivector(), 0.0));
}

// eq. 19: rotating about a line is exp(-theta L / 2).
TEST(Motor, RotationIsTheExponentialOfTheLine) {
  testing::RandomEntities random(25);
  const Line l = Line::Through(random.Vector(), random.UnitVector());
  const double theta = 1.1;
  EXPECT_TRUE(Motor::Rotation(l, theta).ToMultivector().IsNearlyEqualTo(
      Motor::Exp((-0.5 * theta) * l).ToMultivector(), 1e-15));
  // Points on the axis stay put.
  const Point on_axis = Point::FromEuclidean(l.PointNearestOrigin() + 0.7 * l.Direction());
  EXPECT_LT((Motor::Rotation(l, theta)(on_axis).Euclidean() - on_axis.Euclidean()).norm(), 1e-14);
}

// Normalized() restores a valid motor after many compositions.
TEST(Motor, NormalizedRestoresTheConstraints) {
  testing::RandomEntities random(26);
  Motor m;
  for (int i = 0; i < 10000; ++i)
    m = m * random.RigidMotor(0.01);
  const Motor n = m.Normalized();
  EXPECT_NEAR(detail::Norm2(n.rotor_part()), 1.0, 1e-15);
  EXPECT_NEAR(detail::Mul(n.infinity_part(), detail::Reverse(n.rotor_part())).s, 0.0, 1e-15);
  EXPECT_THROW((void)Motor::FromParts({}, {}).Normalized(), std::domain_error);
}

// FromMultivector reads motors back and refuses what is not one.
TEST(Motor, FromMultivectorRoundTripsAndRefusesOthers) {
  testing::RandomEntities random(27);
  const Motor m = random.RigidMotor();
  EXPECT_EQ(Motor::FromMultivector(m.ToMultivector()).coefficients(), m.coefficients());
  EXPECT_THROW((void)Motor::FromMultivector(kE1), std::invalid_argument);
  EXPECT_THROW((void)Motor::FromMultivector(kOne + kE), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::cga
