// graspd/server/cga/motor.h: the versors of rigid motion: Translator (eq. 15), Rotor (eq. 17)
// and Motor (eqs. 18-19), applied to any entity as a call M(x) = M x ~M.
//
// Motor. M = T R, stored as its 8 coefficients on {1, e12, e13, e23, e1inf, e2inf, e3inf,
// e123inf}. Internally M = R + eps P (a dual quaternion, detail/even3.h). A valid motor has
// R ~R = 1 and <P ~R>_0 = 0; every constructor here makes one and Normalized() restores one
// after long products. Composition: (M1 * M2)(x) = M1(M2(x)); with frame names,
// M_AC = M_AB * M_BC.
//
// Conventions fixed here (the paper is loose about them):
//  * Translator: T = 1 - t e_inf / 2 = exp(-t e_inf / 2) moves a point by +t. The paper's
//    eq. 15 writes 1 + a e_inf / 2 = exp(-a e_inf / 2): the two sides disagree in sign; with
//    e_inf = e4 + e5 the right-hand side (and our T) is the one that moves by +a.
//  * Rotation about a line L (unit, Line::Through(x, d)): M = cos(theta/2) - sin(theta/2) L =
//    exp(-theta L / 2) turns by +theta right-handed about d (eq. 19 as written).
//  * Exp/Log: M = exp(B) for a bivector B = b + m e_inf (a Line's six coefficients); Log is its
//    inverse for rotation angles below 2 pi (B's Euclidean norm below pi).
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "server/cga/circle.h"
#include "server/cga/detail/even3.h"
#include "server/cga/detail/null_vector.h"
#include "server/cga/line.h"
#include "server/cga/multivector.h"
#include "server/cga/plane.h"
#include "server/cga/point.h"
#include "server/cga/point_pair.h"
#include "server/cga/sphere.h"

namespace graspd::cga {

// T = 1 + c1 e1inf + c2 e2inf + c3 e3inf, stored as {c1, c2, c3}; moves points by t = -2 c.
class Translator {
 public:
  constexpr Translator() = default;
  static constexpr Translator FromDisplacement(double x, double y, double z) {
    Translator t;
    t.c_ = {-0.5 * x, -0.5 * y, -0.5 * z};
    return t;
  }
  static Translator FromDisplacement(const Eigen::Vector3d& t) {
    return FromDisplacement(t.x(), t.y(), t.z());
  }
  constexpr const std::array<double, 3>& coefficients() const { return c_; }
  Eigen::Vector3d Displacement() const { return {-2.0 * c_[0], -2.0 * c_[1], -2.0 * c_[2]}; }
  Multivector ToMultivector() const;

 private:
  std::array<double, 3> c_{};
};

// R = s + r12 e12 + r13 e13 + r23 e23 with R ~R = 1, stored as {s, r12, r13, r23}.
class Rotor {
 public:
  constexpr Rotor() = default;  // identity
  // Eq. 17: R = cos(theta/2) - sin(theta/2) l with l = n I_e the plane of rotation of the unit
  // axis n; turns by +theta right-handed about n.
  // @throws std::invalid_argument if the axis is zero or an input is not finite.
  static Rotor FromAxisAngle(const Eigen::Vector3d& axis, double angle);
  static Rotor FromQuaternion(const Eigen::Quaterniond& q);
  constexpr const detail::Even3& even() const { return r_; }
  static constexpr Rotor FromEven(const detail::Even3& r) {
    Rotor rotor;
    rotor.r_ = r;
    return rotor;
  }
  Eigen::Quaterniond ToQuaternion() const;
  Eigen::Matrix3d ToRotationMatrix() const;
  Multivector ToMultivector() const;

 private:
  detail::Even3 r_{1.0, 0.0, 0.0, 0.0};
};

class Motor {
 public:
  constexpr Motor() = default;          // identity
  constexpr Motor(const Translator& t)  // NOLINT(google-explicit-constructor): T is a motor
      : p_(detail::EvenOfInfinityPart(
            {t.coefficients()[0], t.coefficients()[1], t.coefficients()[2], 0.0})) {}
  constexpr Motor(const Rotor& r) : r_(r.even()) {}  // NOLINT(google-explicit-constructor)

  // From the 8 blade coefficients {1, e12, e13, e23, e1inf, e2inf, e3inf, e123inf}; no check.
  static constexpr Motor FromCoefficients(const std::array<double, 8>& c) {
    return Motor(detail::Even3{c[0], c[1], c[2], c[3]},
                 detail::EvenOfInfinityPart({c[4], c[5], c[6], c[7]}));
  }
  static constexpr Motor FromParts(const detail::Even3& r, const detail::Even3& p) {
    return Motor(r, p);
  }
  static Motor Translation(const Eigen::Vector3d& t) { return Translator::FromDisplacement(t); }
  // Eq. 19: cos(theta/2) - sin(theta/2) L for the normalised line. @throws if L has d = 0.
  static Motor Rotation(const Line& axis, double angle);
  // x_A = R_AB x_B + p_AB. @throws std::invalid_argument unless R is a rotation (1e-9).
  static Motor FromRotationTranslation(const Eigen::Matrix3d& R_AB, const Eigen::Vector3d& p_AB);
  static Motor FromIsometry(const Eigen::Isometry3d& X_AB);
  // exp(B) in closed form (dual-quaternion exponential; no singularity at B = 0).
  static Motor Exp(const Line& generator);
  // Reads the even grades 0, 2, 4 in the motor's blades.
  // @throws std::invalid_argument if m has any other part.
  static Motor FromMultivector(const Multivector& m, double tolerance = 1e-9);

  std::array<double, 8> coefficients() const;
  constexpr const detail::Even3& rotor_part() const { return r_; }
  constexpr const detail::Even3& infinity_part() const { return p_; }

  // The principal logarithm: Exp(Log()) == *this. @throws std::domain_error at a rotation of
  // 2 pi (R = -1), where the axis is undefined.
  Line Log() const;

  Eigen::Matrix3d RotationMatrix() const;
  Eigen::Vector3d Translation() const {
    const detail::Vec3 t = detail::MotorTranslation(r_, p_);
    return {t.x, t.y, t.z};
  }
  Eigen::Isometry3d ToIsometry() const;
  // ~M, the inverse of a valid motor.
  constexpr Motor Reverse() const { return Motor(detail::Reverse(r_), detail::Reverse(p_)); }
  // Rescaled to R ~R = 1 with <P ~R>_0 = 0 removed. @throws std::domain_error if R = 0.
  Motor Normalized() const;
  Multivector ToMultivector() const;

  friend constexpr Motor operator*(const Motor& a, const Motor& b) {
    return Motor(detail::Mul(a.r_, b.r_),
                 detail::Add(detail::Mul(a.r_, b.p_), detail::Mul(a.p_, b.r_)));
  }

  // M x ~M for each entity.
  constexpr Point operator()(const Point& x) const {
    return Point::FromNullVector(detail::ApplyRigidToPoint(r_, p_, x.null_vector()));
  }
  Sphere operator()(const Sphere& s) const {
    return Sphere::FromNullVector(
        detail::ApplyRigid(r_, detail::MotorTranslation(r_, p_), s.null_vector()));
  }
  Plane operator()(const Plane& pi) const {
    return Plane::FromNullVector(
        detail::ApplyRigid(r_, detail::MotorTranslation(r_, p_), pi.null_vector()));
  }
  // (R + eps P)(B + eps Q)(~R + eps ~P) = R B ~R + eps (R Q ~R + P B ~R + R B ~P).
  constexpr Line operator()(const Line& l) const {
    const detail::Even3 rb = detail::Mul(r_, l.euclidean_part());
    const detail::Even3 b = detail::Mul(rb, detail::Reverse(r_));
    const detail::Even3 q = detail::Add(
        detail::Mul(detail::Mul(r_, l.infinity_part()), detail::Reverse(r_)),
        detail::Add(detail::Mul(detail::Mul(p_, l.euclidean_part()), detail::Reverse(r_)),
                    detail::Mul(rb, detail::Reverse(p_))));
    return Line::FromParts(b, q);
  }
  Circle operator()(const Circle& z) const;
  PointPair operator()(const PointPair& pp) const;
  // M N ~M: the motor N seen from the frame M moves into.
  constexpr Motor operator()(const Motor& n) const { return *this * n * Reverse(); }
  Multivector operator()(const Multivector& x) const;

 private:
  constexpr Motor(const detail::Even3& r, const detail::Even3& p) : r_(r), p_(p) {}
  detail::Even3 r_{1.0, 0.0, 0.0, 0.0};
  detail::Even3 p_{};
};

}  // namespace graspd::cga
