// Tests of the typed entities: each typed construction equals the general Multivector
// computation, and each has its geometric meaning.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "server/cga/circle.h"
#include "server/cga/line.h"
#include "server/cga/plane.h"
#include "server/cga/point.h"
#include "server/cga/point_pair.h"
#include "server/cga/sphere.h"
#include "tests/cga/random_entities.h"

namespace graspd::cga {
namespace {

using namespace basis;

// Extractions divide by weights of order 1: 1e-12 m is rounding, far below any physical size.
constexpr double kLength = 1e-12;

// eq. 5: the point's coefficients, and that it is null.
TEST(Point, IsTheNullVectorOfEquationFive) {
  const Point x = Point::FromEuclidean(1.0, -2.0, 0.5);
  const Multivector expected = 1.0 * kE1 - 2.0 * kE2 + 0.5 * kE3 + 0.5 * 5.25 * kEInf + kEOrigin;
  EXPECT_TRUE(x.ToMultivector().IsNearlyEqualTo(expected, 1e-15));
  EXPECT_NEAR((x.ToMultivector() * x.ToMultivector())[0], 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(ScalarProduct(x.ToMultivector(), kEInf), -1.0);
}

// X . Y = -|x - y|^2 / 2 for the typed and general inner products alike.
TEST(Point, InnerProductIsMinusHalfTheSquaredDistance) {
  testing::RandomEntities random(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Point a = random.RandomPoint(), b = random.RandomPoint();
    const double d2 = (a.Euclidean() - b.Euclidean()).squaredNorm();
    EXPECT_NEAR(Inner(a, b), -0.5 * d2, 1e-14);
    EXPECT_NEAR(ScalarProduct(a.ToMultivector(), b.ToMultivector()), -0.5 * d2, 1e-14);
    EXPECT_NEAR(DistanceSquared(a, b), d2, 1e-14);
  }
}

// A vector that is not null is refused as a point.
TEST(Point, FromMultivectorRefusesNonNullVectors) {
  EXPECT_THROW((void)Point::FromMultivector(kE1 + kEOrigin), std::invalid_argument);
  EXPECT_THROW((void)Point::FromMultivector(kEInf), std::invalid_argument);
  EXPECT_THROW((void)Point::FromMultivector(Multivector::Blade(0b011)), std::invalid_argument);
}

// eq. 6 and eq. 7: a sphere from four points on it has that centre and radius.
TEST(Sphere, FromFourPointsHasTheRightCentreAndRadius) {
  testing::RandomEntities random(12);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d centre = random.Vector(2.0);
    const double radius = random.Uniform(0.1, 3.0);
    const Sphere s = Sphere::Through(Point::FromEuclidean(centre + radius * random.UnitVector()),
                                     Point::FromEuclidean(centre + radius * random.UnitVector()),
                                     Point::FromEuclidean(centre + radius * random.UnitVector()),
                                     Point::FromEuclidean(centre + radius * random.UnitVector()));
    EXPECT_LT((s.Center() - centre).norm(), 1e-9);
    EXPECT_NEAR(s.Radius(), radius, 1e-9);
    const Sphere expected = Sphere::FromCenterRadius(centre, radius);
    EXPECT_TRUE(s.ToMultivector().IsNearlyEqualTo(expected.ToMultivector(), 1e-8));
    // x . s = (rho^2 - |x - c|^2) / 2, positive inside.
    EXPECT_NEAR(s.Inner(Point::FromEuclidean(centre)), 0.5 * radius * radius, 1e-9);
  }
}

// Four coplanar points have no finite sphere.
TEST(Sphere, CoplanarPointsAreRefused) {
  EXPECT_THROW((void)Sphere::Through(Point::FromEuclidean(0, 0, 0), Point::FromEuclidean(1, 0, 0),
                                     Point::FromEuclidean(0, 1, 0), Point::FromEuclidean(1, 1, 0)),
               std::invalid_argument);
  EXPECT_THROW((void)Sphere::FromCenterRadius({0, 0, 0}, -1.0), std::invalid_argument);
  EXPECT_THROW((void)Sphere::FromCenterRadius({0, NAN, 0}, 1.0), std::invalid_argument);
}

// eqs. 8-9: a plane through three points is n + d e_inf with n along (b-a) x (c-a).
TEST(Plane, ThroughThreePointsHasHesseNormalForm) {
  testing::RandomEntities random(13);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d a = random.Vector(), b = random.Vector(), c = random.Vector();
    const Plane pi =
        Plane::Through(Point::FromEuclidean(a), Point::FromEuclidean(b), Point::FromEuclidean(c));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    EXPECT_LT((pi.Normal() - n).norm(), 1e-9);
    EXPECT_NEAR(pi.Distance(), n.dot(a), 1e-9);
    for (const Eigen::Vector3d& p : {a, b, c})
      EXPECT_NEAR(pi.SignedDistance(p), 0.0, 1e-12);
    // X . pi is the signed distance for a weight-1 point.
    const Eigen::Vector3d q = random.Vector();
    EXPECT_NEAR(ScalarProduct(Point::FromEuclidean(q).ToMultivector(), pi.ToMultivector()),
                pi.SignedDistance(q), 1e-12);
  }
  EXPECT_THROW((void)Plane::Through(Point::FromEuclidean(0, 0, 0), Point::FromEuclidean(1, 1, 1),
                                    Point::FromEuclidean(2, 2, 2)),
               std::invalid_argument);
}

// eq. 13 with its sign fixed: the mirror image keeps weight +1; the paper's pi X pi^-1 gives
// the same place with weight -1.
TEST(Plane, ReflectionFixesThePapersSign) {
  const Plane z0 = Plane::FromNormalDistance({0, 0, 1}, 0.25);
  const Point x = Point::FromEuclidean(1.0, 2.0, 3.0);
  const Point mirrored = Reflect(z0, x);
  EXPECT_NEAR(mirrored.weight(), 1.0, 1e-15);
  EXPECT_LT((mirrored.Euclidean() - Eigen::Vector3d(1.0, 2.0, -2.5)).norm(), kLength);
  const Multivector papers =
      z0.ToMultivector() * x.ToMultivector() * z0.ToMultivector().VersorInverse();
  EXPECT_TRUE(papers.IsNearlyEqualTo(-mirrored.ToMultivector(), 1e-14));
}

// eq. 25: Line::Through(x, e1) is (x ^ e1 ^ e_inf) I_c, with Plücker coordinates (d, x x d).
TEST(Line, ThroughMatchesEquationTwentyFive) {
  testing::RandomEntities random(14);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d x = random.Vector(), d = random.UnitVector();
    const Line line = Line::Through(x, d);
    const Multivector direction = d.x() * kE1 + d.y() * kE2 + d.z() * kE3;
    const Multivector expected =
        (Point::FromEuclidean(x).ToMultivector() ^ direction ^ kEInf) * kIc;
    EXPECT_TRUE(line.ToMultivector().IsNearlyEqualTo(expected, 1e-14));
    EXPECT_LT((line.Direction() - d).norm(), 1e-15);
    EXPECT_LT((line.Moment() - x.cross(d)).norm(), 1e-14);
    EXPECT_TRUE((line.ToMultivector() * line.ToMultivector()).IsNearlyEqualTo(-kOne, 1e-14));
    // The nearest point to the origin lies on the line and is perpendicular to d.
    const Eigen::Vector3d p = line.PointNearestOrigin();
    EXPECT_NEAR(p.dot(d), 0.0, 1e-14);
    EXPECT_LT(((p - x).cross(d)).norm(), 1e-14);
    EXPECT_TRUE(line.IsLine());
  }
}

// eq. 11: the line through two points points from the first to the second.
TEST(Line, FromPointsPointsFromFirstToSecond) {
  const Line l = Line::FromPoints(Point::FromEuclidean(1, 1, 0), Point::FromEuclidean(1, 1, 5));
  EXPECT_LT((l.Direction() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-14);
  EXPECT_LT((l.PointNearestOrigin() - Eigen::Vector3d(1, 1, 0)).norm(), 1e-14);
  EXPECT_THROW((void)Line::FromPoints(Point::FromEuclidean(1, 1, 0), Point::FromEuclidean(1, 1, 0)),
               std::invalid_argument);
}

// eq. 10: Circle::Through is x1 ^ x2 ^ x3 and has the circumcircle's centre, radius, normal.
TEST(Circle, ThroughThreePointsIsTheCircumcircle) {
  testing::RandomEntities random(15);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d centre = random.Vector(), n = random.UnitVector();
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    const double radius = random.Uniform(0.05, 2.0);
    auto on_circle = [&](double angle) {
      return Point::FromEuclidean(centre + radius * (std::cos(angle) * u + std::sin(angle) * v));
    };
    const Point a = on_circle(0.1), b = on_circle(2.0), c = on_circle(4.0);
    const Circle z = Circle::Through(a, b, c);
    EXPECT_TRUE(z.ToMultivector().IsNearlyEqualTo(
        a.ToMultivector() ^ b.ToMultivector() ^ c.ToMultivector(), 1e-13));
    EXPECT_LT((z.Center() - centre).norm(), 1e-9);
    EXPECT_NEAR(z.Radius(), radius, 1e-9);
    EXPECT_LT((z.Normal() - n).norm(), 1e-9);  // a, b, c run counter-clockwise about n
    // Another point of the circle satisfies x ^ z = 0; the centre does not.
    EXPECT_LT((on_circle(5.5).ToMultivector() ^ z.ToMultivector()).MaxAbs(), 1e-12);
    EXPECT_GT((Point::FromEuclidean(centre).ToMultivector() ^ z.ToMultivector()).MaxAbs(), 1e-6);
  }
}

// The meet of two spheres is their circle of intersection.
TEST(Circle, MeetOfTwoSpheres) {
  const Sphere s1 = Sphere::FromCenterRadius({0, 0, 0}, 2.0);
  const Sphere s2 = Sphere::FromCenterRadius({0, 0, 1}, 2.0);
  const Circle z = Circle::FromSphereMeet(s1, s2);
  EXPECT_LT((z.Center() - Eigen::Vector3d(0, 0, 0.5)).norm(), 1e-12);
  EXPECT_NEAR(z.Radius(), std::sqrt(4.0 - 0.25), 1e-12);
  EXPECT_NEAR(std::fabs(z.Normal().z()), 1.0, 1e-12);
  // Spheres too far apart meet in an imaginary circle.
  const Circle none = Circle::FromSphereMeet(s1, Sphere::FromCenterRadius({0, 0, 5}, 1.0));
  EXPECT_LT(none.Radius2(), 0.0);
  EXPECT_THROW((void)none.Radius(), std::domain_error);
}

// A point pair is a ^ b and gives back its two points.
TEST(PointPair, GivesBackItsPoints) {
  testing::RandomEntities random(16);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d a = random.Vector(), b = random.Vector();
    const PointPair pp = PointPair::Through(Point::FromEuclidean(a), Point::FromEuclidean(b));
    EXPECT_TRUE(pp.ToMultivector().IsNearlyEqualTo(
        Point::FromEuclidean(a).ToMultivector() ^ Point::FromEuclidean(b).ToMultivector(), 1e-14));
    const auto [first, second] = pp.Points();
    EXPECT_LT((first - a).norm(), 1e-9);
    EXPECT_LT((second - b).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace graspd::cga
