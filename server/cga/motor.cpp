// graspd/server/cga/motor.cpp: versor constructors, exp/log, Eigen conversions.
#include "server/cga/motor.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "server/common/check.h"

namespace graspd::cga {
namespace {

using detail::Even3;

// (a cos a - sin a) / a^3, the derivative of sinc divided by a; series near 0.
double SincDerivativeOverAngle(double a) {
  if (std::fabs(a) < 1e-3) {
    const double a2 = a * a;
    return -1.0 / 3.0 + a2 / 30.0 - a2 * a2 / 840.0;
  }
  return (a * std::cos(a) - std::sin(a)) / (a * a * a);
}

double Sinc(double a) {
  if (std::fabs(a) < 1e-4) return 1.0 - a * a / 6.0;
  return std::sin(a) / a;
}

}  // namespace

Multivector Translator::ToMultivector() const {
  return Motor(*this).ToMultivector();
}

Rotor Rotor::FromAxisAngle(const Eigen::Vector3d& axis, double angle) {
  const double n = axis.norm();
  GRASPD_CHECK_ARG(axis.allFinite() && std::isfinite(angle) && n > 0.0,
                   "Rotor: axis must be finite and non-zero and the angle finite");
  const Eigen::Vector3d u = axis / n;
  // l = n I_e = n1 e23 - n2 e13 + n3 e12; R = cos - sin l.
  const Even3 l = detail::DualOfVector(u.x(), u.y(), u.z());
  const double c = std::cos(0.5 * angle), s = std::sin(0.5 * angle);
  return FromEven({c, -s * l.e12, -s * l.e13, -s * l.e23});
}

Rotor Rotor::FromQuaternion(const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  // Quaternion vector part u = (-r23, r13, -r12) (see detail::Rotate).
  return FromEven({q.w(), -q.z(), q.y(), -q.x()});
}

Eigen::Quaterniond Rotor::ToQuaternion() const {
  return Eigen::Quaterniond(r_.s, -r_.e23, r_.e13, -r_.e12);
}

Eigen::Matrix3d Rotor::ToRotationMatrix() const {
  return ToQuaternion().toRotationMatrix();
}

Multivector Rotor::ToMultivector() const {
  return Motor(*this).ToMultivector();
}

Motor Motor::Rotation(const Line& axis, double angle) {
  GRASPD_CHECK_ARG(std::isfinite(angle), "Motor::Rotation: angle must be finite");
  const Line l = axis.Normalized();
  const double c = std::cos(0.5 * angle), s = std::sin(0.5 * angle);
  const Even3 b = l.euclidean_part(), p = l.infinity_part();
  return Motor({c, -s * b.e12, -s * b.e13, -s * b.e23}, detail::Scale(p, -s));
}

Motor Motor::FromRotationTranslation(const Eigen::Matrix3d& R_AB, const Eigen::Vector3d& p_AB) {
  GRASPD_CHECK_ARG(R_AB.allFinite() && p_AB.allFinite(),
                   "Motor: rotation and translation must be finite");
  GRASPD_CHECK_ARG(
      (R_AB * R_AB.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
          R_AB.determinant() > 0.0,
      "Motor: matrix is not a rotation (R R^T != I or det <= 0)");
  const Even3 r = Rotor::FromQuaternion(Eigen::Quaterniond(R_AB)).even();
  // M = T R with T = 1 - t e_inf / 2: eps P = -t R e_inf / 2, i.e. P = (e123 t) R / 2.
  const Even3 p =
      detail::Scale(detail::Mul(detail::DualOfVector(p_AB.x(), p_AB.y(), p_AB.z()), r), 0.5);
  return Motor(r, p);
}

Motor Motor::FromIsometry(const Eigen::Isometry3d& X_AB) {
  return FromRotationTranslation(X_AB.rotation(), X_AB.translation());
}

// B = b + eps Q with b, Q pure bivectors: B^2 = -a^2 + eps delta, a = |b|, delta = -2 b.Q, so
// exp(B) = cos(a_d) + sinc(a_d) B with the dual angle a_d = a + eps beta, beta = (b.Q) / a:
//   R = cos a + sinc(a) b,
//   P = -(b.Q) sinc(a) + sinc(a) Q + (b.Q) g(a) b,   g(a) = (a cos a - sin a) / a^3,
// which has no singularity at a = 0 (a pure translation: R = 1, P = Q).
Motor Motor::Exp(const Line& generator) {
  const Even3 b = generator.euclidean_part();
  const Even3 q = generator.infinity_part();
  const double a = std::sqrt(detail::BivectorDot(b, b));
  const double bq = detail::BivectorDot(b, q);
  const double sinc = Sinc(a), g = SincDerivativeOverAngle(a);
  const Even3 r{std::cos(a), sinc * b.e12, sinc * b.e13, sinc * b.e23};
  const Even3 p{-bq * sinc, sinc * q.e12 + bq * g * b.e12, sinc * q.e13 + bq * g * b.e13,
                sinc * q.e23 + bq * g * b.e23};
  return Motor(r, p);
}

Line Motor::Log() const {
  const Motor m = Normalized();
  const Even3& r = m.r_;
  const Even3& p = m.p_;
  const double sin_a = std::sqrt(detail::BivectorDot(r, r));
  const double a = std::atan2(sin_a, r.s);
  if (std::fabs(a - M_PI) < 1e-9) {
    throw std::domain_error("Motor::Log: rotation by 2 pi (R = -1) has no unique logarithm");
  }
  const double sinc = Sinc(a);
  const Even3 b = detail::Scale({0.0, r.e12, r.e13, r.e23}, 1.0 / sinc);
  // Invert P = -(b.Q) sinc + sinc Q + (b.Q) g b for (b.Q), then Q.
  const double bq = -p.s / sinc;
  const double g = SincDerivativeOverAngle(a);
  const Even3 q{0.0, (p.e12 - bq * g * b.e12) / sinc, (p.e13 - bq * g * b.e13) / sinc,
                (p.e23 - bq * g * b.e23) / sinc};
  return Line::FromParts(b, q);
}

std::array<double, 8> Motor::coefficients() const {
  const detail::InfinityPart q = detail::InfinityPartOf(p_);
  return {r_.s, r_.e12, r_.e13, r_.e23, q.e1i, q.e2i, q.e3i, q.e123i};
}

Motor Motor::FromMultivector(const Multivector& m, double tolerance) {
  // Blades: 1 = 0, e12 = 3, e13 = 5, e23 = 6; e_i inf = e_i4 + e_i5; e123inf = e1234 + e1235.
  const double c4[4] = {m[0], m[3], m[5], m[6]};
  const double i1 = 0.5 * (m[0b01001] + m[0b10001]), i2 = 0.5 * (m[0b01010] + m[0b10010]),
               i3 = 0.5 * (m[0b01100] + m[0b10100]), i123 = 0.5 * (m[0b01111] + m[0b10111]);
  const Motor result = FromCoefficients({c4[0], c4[1], c4[2], c4[3], i1, i2, i3, i123});
  const Multivector rest = m - result.ToMultivector();
  GRASPD_CHECK_ARG(rest.MaxAbs() <= tolerance * std::fmax(1.0, m.MaxAbs()),
                   "Motor: multivector has parts outside the motor blades: " + rest.ToString());
  return result;
}

Multivector Motor::ToMultivector() const {
  const std::array<double, 8> c = coefficients();
  Multivector m;
  m[0] = c[0];
  m[3] = c[1];
  m[5] = c[2];
  m[6] = c[3];
  const unsigned euclid[4] = {1, 2, 4, 7};
  for (int k = 0; k < 4; ++k) {
    m[euclid[k] | 8u] += c[4 + k];
    m[euclid[k] | 16u] += c[4 + k];
  }
  return m;
}

Eigen::Matrix3d Motor::RotationMatrix() const {
  return Rotor::FromEven(r_).ToRotationMatrix();
}

Eigen::Isometry3d Motor::ToIsometry() const {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.linear() = RotationMatrix();
  x.translation() = Translation();
  return x;
}

Motor Motor::Normalized() const {
  const double n2 = detail::Norm2(r_);
  if (!(n2 > 0.0)) throw std::domain_error("Motor::Normalized: rotor part is zero");
  const double inv = 1.0 / std::sqrt(n2);
  const Even3 r = detail::Scale(r_, inv);
  Even3 p = detail::Scale(p_, inv);
  // Remove the part of P along R (the <P ~R>_0 component), keeping P ~R a pure bivector.
  const double along = detail::Mul(p, detail::Reverse(r)).s;
  p = detail::Add(p, detail::Scale(r, -along));
  return Motor(r, p);
}

Circle Motor::operator()(const Circle& z) const {
  return Circle::FromMultivector((*this)(z.ToMultivector()));
}

PointPair Motor::operator()(const PointPair& pp) const {
  return PointPair::FromMultivector((*this)(pp.ToMultivector()));
}

Multivector Motor::operator()(const Multivector& x) const {
  const Multivector m = ToMultivector();
  return m * x * m.Reverse();
}

}  // namespace graspd::cga
