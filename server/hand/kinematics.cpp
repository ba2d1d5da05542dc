// graspd/server/hand/kinematics.cpp: eqs. 32-40.
#include "server/hand/kinematics.h"

#include <cmath>
#include <new>

#include "server/cga/detail/even3.h"
#include "server/hand/detail/sincos.h"

namespace graspd::hand {
namespace {

using cga::Motor;
using cga::detail::Even3;
using cga::detail::Vec3;

struct HalfAngle {
  double c, s;  // cos(t/2), sin(t/2)
};

// An element R + eps P of the motor algebra (a motor, a line, a product of lines), as the
// two Even3 halves that cga::Motor keeps, so that sums of scaled terms vectorise.
struct Even8 {
  Even3 r, p;
};
inline Even8 Of(const Motor& m) {
  return {m.rotor_part(), m.infinity_part()};
}
inline Even8 Of(const cga::Line& l) {
  return {l.euclidean_part(), l.infinity_part()};
}
inline Motor ToMotor(const Even8& m) {
  return Motor::FromParts(m.r, m.p);
}
inline void AddScaled(double a, const Even8& x, Even8& y) {
  y.r = cga::detail::Add(y.r, cga::detail::Scale(x.r, a));
  y.p = cga::detail::Add(y.p, cga::detail::Scale(x.p, a));
}

// A Euclidean vector of a weight-1 point, and the point of a Euclidean vector.
inline Vec3 EuclideanOf(const cga::Point& x) {
  return {x.x(), x.y(), x.z()};
}
inline cga::Point PointAt(const Vec3& v) {
  return cga::Point::FromEuclidean(v.x, v.y, v.z);
}
inline Vec3 Plus(const Vec3& a, const Vec3& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 VecOf(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// The unit line through the weight-1 point x along the unit direction d: d I_e + (x x d) e_inf.
// Constructed in place (placement new from a prvalue is guaranteed copy elision; Line is
// trivially destructible): assigning a Line made the compiler build it on the stack and copy it
// with 16-byte loads that straddle its stores, which defeats store forwarding and cost a third
// of the whole FK.
inline void SetLineThrough(const Vec3& x, const Vec3& d, cga::Line& out) {
  const double mx = x.y * d.z - x.z * d.y, my = x.z * d.x - x.x * d.z, mz = x.x * d.y - x.y * d.x;
  new (&out) cga::Line(cga::Line::FromCoefficients(d.z, -d.y, d.x, mx, my, mz));
}

// Eqs. 32-39 for one finger, with the spread's half-angle computed once for F1 and F2.
//
// Points and lines are moved without reading the translation out of each composed motor. The
// motor M = M1 ... Mj of link j maps the centre c of joint j (on L_j, which Mj leaves alone) to
// c' = M1 ... Mj-1 c, which is already known, so for any point x of link j
//   M x ~M = c' + R (x - c) ~R,
// R the rotor part of M. A line through x along d moves to the line through M x ~M along
// R d ~R, and L'3 keeps the direction of L'2 because M2 turns about a line parallel to L3. The
// spread's sandwich of a vector v perpendicular to L1 is the complex product v ~R1^2 =
// cos(t) v + sin(t) (s x v). tests/hand check every one of these against the full sandwich.
void FingerKinematicsAt(const FingerGeometry& g, HalfAngle spread, HalfAngle proximal,
                        HalfAngle distal, FingerKinematics& out) {
  using cga::detail::Rotate;
  // Eqs. 32-34 are Mj = cj - sj Lj (cj, sj the half-angle's cosine and sine); their products
  // expand into the home-pose products of the lines, which the model keeps, so composing is a
  // weighted sum (tests/hand check it against Motor::operator*):
  //   M1 M2    = c1 c2 - c1 s2 L2 - s1 c2 L1 + s1 s2 L1L2
  //   M1 M2 M3 = c3 (M1 M2) - s3 (c1 c2 L3 - c1 s2 L2L3 - s1 c2 L1L3 + s1 s2 L1L2L3).
  const double c2 = proximal.c, s2 = proximal.s, c3 = distal.c, s3 = distal.s;
  Vec3 x1 = EuclideanOf(g.proximal_joint);
  Vec3 w = VecOf(g.joint_axis);
  Even8 m12{{1.0, 0.0, 0.0, 0.0}, {}}, tail{};
  if (g.has_spread) {
    const double c1 = spread.c, s1 = spread.s;
    Even8 m1{{c1, 0.0, 0.0, 0.0}, {}};
    AddScaled(-s1, Of(g.spread_axis), m1);
    m12.r.s = c1 * c2;
    AddScaled(-c1 * s2, Of(g.proximal_axis), m12);
    AddScaled(-s1 * c2, Of(g.spread_axis), m12);
    AddScaled(s1 * s2, Of(g.product_12), m12);
    AddScaled(c1 * c2, Of(g.distal_axis), tail);
    AddScaled(-c1 * s2, Of(g.product_23), tail);
    AddScaled(-s1 * c2, Of(g.product_13), tail);
    AddScaled(s1 * s2, Of(g.product_123), tail);
    out.link_motor[0] = ToMotor(m1);
    // x1 - a and w lie in M1's plane of rotation (both are perpendicular to the spread axis),
    // where the sandwich R v ~R is the complex product v ~R^2 = cos(t) v + sin(t) (s x v).
    const double cos_t = c1 * c1 - s1 * s1, sin_t = 2.0 * s1 * c1;
    const Vec3 v = VecOf(g.proximal_from_spread), v_turned = VecOf(g.proximal_from_spread_turned);
    const Vec3 w_turned = VecOf(g.joint_axis_turned);
    x1 = {g.spread_point.x() + cos_t * v.x + sin_t * v_turned.x,
          g.spread_point.y() + cos_t * v.y + sin_t * v_turned.y,
          g.spread_point.z() + cos_t * v.z + sin_t * v_turned.z};
    w = {cos_t * w.x + sin_t * w_turned.x, cos_t * w.y + sin_t * w_turned.y,
         cos_t * w.z + sin_t * w_turned.z};
  } else {
    m12.r.s = c2;
    AddScaled(-s2, Of(g.proximal_axis), m12);
    AddScaled(c2, Of(g.distal_axis), tail);
    AddScaled(-s2, Of(g.product_23), tail);
    out.link_motor[0] = Motor();
  }
  Even8 m123{};
  AddScaled(c3, m12, m123);
  AddScaled(-s3, tail, m123);
  out.link_motor[1] = ToMotor(m12);
  out.link_motor[2] = ToMotor(m123);
  const Even3& r12 = out.link_motor[1].rotor_part();
  const Even3& r123 = out.link_motor[2].rotor_part();
  const Vec3 x2 = Plus(x1, Rotate(r12, VecOf(g.distal_from_proximal)));
  out.proximal_joint = PointAt(x1);
  out.distal_joint = PointAt(x2);
  out.distal_link_end = PointAt(Plus(x2, Rotate(r123, VecOf(g.link_end_from_distal))));
  out.fingertip = PointAt(Plus(x2, Rotate(r123, VecOf(g.fingertip_from_distal))));
  out.spread_axis = g.spread_axis;
  SetLineThrough(x1, w, out.proximal_axis);
  SetLineThrough(x2, w, out.distal_axis);
}

}  // namespace

void ComputeFingerKinematics(const BarrettHandModel& model, const HandState& state, Finger finger,
                             FingerKinematics& out) {
  const int k = Index(finger);
  const double half[4] = {0.5 * state.spread, 0.5 * state.proximal[k], 0.5 * state.distal[k], 0.0};
  double s[4], c[4];
  detail::SinCos(half, s, c);
  FingerKinematicsAt(model.finger(finger), {c[0], s[0]}, {c[1], s[1]}, {c[2], s[2]}, out);
}

void ComputeHandKinematics(const BarrettHandModel& model, const HandState& state,
                           HandKinematics& out) {
  // The seven half-angles in one batch (the spread is shared by F1 and F2).
  const double half[8] = {
      0.5 * state.proximal[0], 0.5 * state.proximal[1], 0.5 * state.proximal[2], 0.5 * state.spread,
      0.5 * state.distal[0],   0.5 * state.distal[1],   0.5 * state.distal[2],   0.0};
  double s[8], c[8];
  detail::SinCos(half, s, c);
  const HalfAngle spread{c[3], s[3]};
  for (Finger f : kFingers) {
    const int k = Index(f);
    FingerKinematicsAt(model.finger(f), spread, {c[k], s[k]}, {c[4 + k], s[4 + k]}, out[f]);
  }
}

cga::Motor FingertipFrame(const BarrettHandModel& model, Finger finger,
                          const FingerKinematics& kinematics) {
  return kinematics.link_motor[2] * model.finger(finger).fingertip_frame;
}

namespace {

// Eq. 40: the Euclidean part of X . L' for each joint line (PointVelocityAboutLine), and the
// motor columns through the drivetrain.
struct FingerColumns {
  Eigen::Vector3d spread, proximal, distal, spread_motor, motor;
};

inline void Columns(const BarrettHandModel& model, const HandState& state, Finger finger,
                    const FingerKinematics& k, FingerColumns& out) {
  const Drivetrain& d = model.drivetrain();
  const Eigen::Vector3d x(k.fingertip.x(), k.fingertip.y(), k.fingertip.z());  // weight 1
  auto velocity = [&x](const cga::Line& l) -> Eigen::Vector3d {
    return l.Direction().cross(x) + l.Moment();
  };
  out.proximal = velocity(k.proximal_axis);
  out.distal = velocity(k.distal_axis);
  out.motor = state.breakaway[Index(finger)]
                  ? Eigen::Vector3d(out.distal * d.BreakawayDistalRate())
                  : Eigen::Vector3d(out.proximal * (1.0 / d.proximal_ratio) +
                                    out.distal * d.CoupledDistalRate());
  if (model.finger(finger).has_spread) {
    out.spread = velocity(k.spread_axis);
    out.spread_motor = out.spread * (1.0 / d.spread_ratio);
  } else {
    out.spread.setZero();
    out.spread_motor.setZero();
  }
}

inline void Fill(bool has_spread, const FingerColumns& c, FingertipJacobian& out) {
  if (has_spread) {
    out.joints.resize(3, 3);
    out.joints.col(0) = c.spread;
    out.joints.col(1) = c.proximal;
    out.joints.col(2) = c.distal;
    out.motors.resize(3, 2);
    out.motors.col(0) = c.spread_motor;
    out.motors.col(1) = c.motor;
  } else {
    out.joints.resize(3, 2);
    out.joints.col(0) = c.proximal;
    out.joints.col(1) = c.distal;
    out.motors.resize(3, 1);
    out.motors.col(0) = c.motor;
  }
}

}  // namespace

void ComputeFingertipJacobian(const BarrettHandModel& model, const HandState& state, Finger finger,
                              const FingerKinematics& kinematics, FingertipJacobian& out) {
  FingerColumns c;
  Columns(model, state, finger, kinematics, c);
  Fill(model.finger(finger).has_spread, c, out);
}

void ComputeHandJacobians(const BarrettHandModel& model, const HandState& state,
                          const HandKinematics& kinematics, HandJacobians& out) {
  for (Finger f : kFingers) {
    const int k = Index(f);
    FingerColumns c;
    Columns(model, state, f, kinematics[f], c);
    Fill(model.finger(f).has_spread, c, out.fingers[k]);
    // Every entry written once (setZero of the whole block compiles to a slow rep stos).
    out.motors.block<3, 1>(3 * k, 0) = c.spread_motor;
    for (int j = 0; j < 3; ++j) {
      if (j == k) {
        out.motors.block<3, 1>(3 * k, 1 + j) = c.motor;
      } else {
        out.motors.block<3, 1>(3 * k, 1 + j).setZero();
      }
    }
  }
}

}  // namespace graspd::hand
