// Tests of server/hand/alignment.h: eq. 58 and its least-squares finish.
#include "server/hand/alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "server/cga/circle.h"
#include "server/hand/barrett_hand_model.h"
#include "server/hand/kinematics.h"

namespace graspd::hand {
namespace {

// The brief's bound for congruent triangles.
constexpr double kLandingToleranceM = 1e-9;
// Two least-squares optima computed differently (Horn's quaternions, Kabsch's SVD): rounding.
constexpr double kOptimumTolerance = 1e-12;

const BarrettHandModel& Model() {
  static const BarrettHandModel model = BarrettHandModel::Builtin();
  return model;
}

std::array<Eigen::Vector3d, 3> Fingertips(const HandState& s) {
  HandKinematics fk;
  ComputeHandKinematics(Model(), s, fk);
  return {fk[Finger::kF1].fingertip.Euclidean(), fk[Finger::kF2].fingertip.Euclidean(),
          fk[Finger::kF3].fingertip.Euclidean()};
}

cga::Motor RandomMotor(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  return cga::Motor::FromRotationTranslation(
      Eigen::AngleAxisd(M_PI * u(rng), axis.normalized()).toRotationMatrix(),
      Eigen::Vector3d(u(rng), u(rng), u(rng)));
}

HandState RandomState(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> spread(0.05, 3.0), proximal(0.0, 2.4);
  return CoupledHandState(Model(), spread(rng), {proximal(rng), proximal(rng), proximal(rng)});
}

Eigen::Vector3d Apply(const cga::Motor& m, const Eigen::Vector3d& x) {
  return m(cga::Point::FromEuclidean(x)).Euclidean();
}

double SumOfSquares(const cga::Motor& m, const std::array<Eigen::Vector3d, 3>& x,
                    const std::array<Eigen::Vector3d, 3>& p) {
  double sum = 0.0;
  for (int k = 0; k < 3; ++k)
    sum += (Apply(m, x[k]) - p[k]).squaredNorm();
  return sum;
}

// cga::Circle::Normal is oriented along (b - a) x (c - a), which eq. 58's plane alignment
// relies on to keep the triangles' orientation.
TEST(AlignmentTest, CircleNormalFollowsTheVertexOrder) {
  const Eigen::Vector3d a(0.1, 0.0, 0.3), b(0.0, 0.2, 0.1), c(-0.1, -0.05, 0.2);
  const cga::Circle z = cga::Circle::Through(
      cga::Point::FromEuclidean(a), cga::Point::FromEuclidean(b), cga::Point::FromEuclidean(c));
  EXPECT_GT(z.Normal().dot((b - a).cross(c - a)), 0.0);
  EXPECT_NEAR(z.Normal().norm(), 1.0, 1e-15);
}

// Contacts congruent with the fingertip triangle (a rigid motion of it): every fingertip lands
// on its contact, by eq. 58 alone and after the finish, and the motion is recovered.
TEST(AlignmentTest, CongruentContactsAreReachedExactly) {
  std::mt19937_64 rng(31);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const std::array<Eigen::Vector3d, 3> x = Fingertips(RandomState(rng));
    const cga::Motor truth = RandomMotor(rng);
    const std::array<Eigen::Vector3d, 3> p = {Apply(truth, x[0]), Apply(truth, x[1]),
                                              Apply(truth, x[2])};
    const HandObjectAlignment a = AlignHandToContacts(x, p);
    ASSERT_TRUE(a.used_eq58);
    for (int k = 0; k < 3; ++k) {
      worst = std::fmax(worst, a.residual_m[k]);
      EXPECT_LE(a.residual_m[k], kLandingToleranceM);
      EXPECT_LE(a.eq58_residual_m[k], kLandingToleranceM);
      EXPECT_NEAR(a.residual_m[k], (Apply(a.M_OH, x[k]) - p[k]).norm(), 1e-15);
    }
    const Eigen::Matrix4d difference = a.M_OH.ToIsometry().matrix() - truth.ToIsometry().matrix();
    EXPECT_LE(difference.cwiseAbs().maxCoeff(), 1e-9);
  }
  std::cout << "[alignment] congruent: worst residual " << worst << " m\n";
}

// Contacts that are not congruent: the residuals are reported and minimal (the least-squares
// optimum: Kabsch's SVD fit agrees, and no nearby motion does better); eq. 58 alone leaves
// more.
TEST(AlignmentTest, NonCongruentResidualsAreMinimal) {
  std::mt19937_64 rng(32);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int i = 0; i < 100; ++i) {
    const std::array<Eigen::Vector3d, 3> x = Fingertips(RandomState(rng));
    const cga::Motor truth = RandomMotor(rng);
    std::array<Eigen::Vector3d, 3> p;
    for (int k = 0; k < 3; ++k) {
      p[k] = Apply(truth, x[k]) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    const HandObjectAlignment a = AlignHandToContacts(x, p);
    const double ours = SumOfSquares(a.M_OH, x, p);
    EXPECT_NEAR(a.rms_residual_m, std::sqrt(ours / 3.0), 1e-15);

    // An independent optimum: Kabsch's SVD solution (the library uses Horn's quaternions).
    const Eigen::Vector3d x_mean = (x[0] + x[1] + x[2]) / 3.0, p_mean = (p[0] + p[1] + p[2]) / 3.0;
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k)
      h += (x[k] - x_mean) * (p[k] - p_mean).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d fix = Eigen::Matrix3d::Identity();
    fix(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;
    const Eigen::Matrix3d r = svd.matrixV() * fix * svd.matrixU().transpose();
    double theirs = 0.0;
    for (int k = 0; k < 3; ++k)
      theirs += (r * (x[k] - x_mean) + p_mean - p[k]).squaredNorm();
    EXPECT_NEAR(ours, theirs, kOptimumTolerance * std::fmax(1.0, theirs));
    EXPECT_LE(ours, SumOfSquares(a.M_OH_eq58, x, p) + 1e-18);

    // Small motions in every direction only increase the sum.
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int j = 0; j < 20; ++j) {
      const cga::Motor nudge =
          cga::Motor::Exp(cga::Line::FromCoefficients(1e-4 * u(rng), 1e-4 * u(rng), 1e-4 * u(rng),
                                                      1e-5 * u(rng), 1e-5 * u(rng), 1e-5 * u(rng)));
      EXPECT_GE(SumOfSquares(nudge * a.M_OH, x, p), ours - 1e-18);
    }
  }
}

// Eq. 58 alone depends on which vertex its last rotation uses; the finish removes that.
TEST(AlignmentTest, Eq58AloneIsNotLeastSquares) {
  std::mt19937_64 rng(33);
  const std::array<Eigen::Vector3d, 3> x = Fingertips(RandomState(rng));
  std::array<Eigen::Vector3d, 3> p = x;
  p[0] += Eigen::Vector3d(0.02, 0.0, 0.0);  // stretch one side
  AlignmentOptions paper_only;
  paper_only.least_squares_refinement = false;
  const HandObjectAlignment eq58 = AlignHandToContacts(x, p, paper_only);
  const HandObjectAlignment refined = AlignHandToContacts(x, p);
  EXPECT_EQ(eq58.M_OH.coefficients(), eq58.M_OH_eq58.coefficients());
  EXPECT_LT(SumOfSquares(refined.M_OH, x, p), 0.99 * SumOfSquares(eq58.M_OH, x, p));
  // Eq. 58's M3 puts X3 on the ray of P3 exactly.
  EXPECT_LE(eq58.eq58_residual_m[2], eq58.eq58_residual_m[0]);
}

// A mirror image of three points is the triangle turned over, which a rigid motion reaches:
// eq. 58 handles the reversed vertex order (its plane alignment turns the normal around).
TEST(AlignmentTest, MirroredContactsAreATurnedOverTriangle) {
  std::mt19937_64 rng(34);
  const std::array<Eigen::Vector3d, 3> x = Fingertips(RandomState(rng));
  const Eigen::Vector3d centre = (x[0] + x[1] + x[2]) / 3.0;
  const Eigen::Vector3d n = (x[1] - x[0]).cross(x[2] - x[0]).normalized();
  const Eigen::Vector3d in_plane = (x[0] - centre).normalized();
  const Eigen::Vector3d mirror_normal = in_plane.cross(n);  // a mirror through the centre
  std::array<Eigen::Vector3d, 3> p;
  for (int k = 0; k < 3; ++k) {
    p[k] = x[k] - 2.0 * (x[k] - centre).dot(mirror_normal) * mirror_normal;
  }
  const HandObjectAlignment a = AlignHandToContacts(x, p);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(a.residual_m[k], kLandingToleranceM);
    EXPECT_LE(a.eq58_residual_m[k], kLandingToleranceM);
  }
  // Contacts in the plane of the fingertips with the normal reversed: a half turn.
  std::array<Eigen::Vector3d, 3> flipped;
  const Eigen::Vector3d axis = (x[0] - centre).normalized();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = x[k] - centre;
    flipped[k] = centre + 2.0 * v.dot(axis) * axis - v;  // half turn about `axis`
  }
  const HandObjectAlignment b = AlignHandToContacts(x, flipped);
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(b.eq58_residual_m[k], kLandingToleranceM);
}

// Collinear fingertips have no circle: the least-squares fit alone is returned.
TEST(AlignmentTest, DegenerateTriangleFallsBackToTheFit) {
  const std::array<Eigen::Vector3d, 3> x = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 0),
                                            Eigen::Vector3d(0.2, 0, 0)};
  std::mt19937_64 rng(35);
  const cga::Motor truth = RandomMotor(rng);
  const std::array<Eigen::Vector3d, 3> p = {Apply(truth, x[0]), Apply(truth, x[1]),
                                            Apply(truth, x[2])};
  const HandObjectAlignment a = AlignHandToContacts(x, p);
  EXPECT_FALSE(a.used_eq58);
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(a.residual_m[k], kLandingToleranceM);
}

// Bad input is rejected.
TEST(AlignmentTest, InvalidInputThrows) {
  const std::array<Eigen::Vector3d, 3> same = {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1),
                                               Eigen::Vector3d(1, 1, 1)};
  const std::array<Eigen::Vector3d, 3> ok = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0),
                                             Eigen::Vector3d(0, 1, 0)};
  EXPECT_THROW(AlignHandToContacts(same, ok), std::invalid_argument);
  std::array<Eigen::Vector3d, 3> nan = ok;
  nan[1].x() = NAN;
  EXPECT_THROW(AlignHandToContacts(ok, nan), std::invalid_argument);
}

}  // namespace
}  // namespace graspd::hand
