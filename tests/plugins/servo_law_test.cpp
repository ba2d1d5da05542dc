// graspd/tests/plugins/servo_law_test.cpp: the sec. 9 servo law (plugins/servo/servo_law.h),
// step by step, against closed forms and independent computations.
#include "plugins/servo/servo_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "server/hand/barrett_hand_model.h"

namespace graspd::servo {
namespace {

// Rounding of a few products of motors and one exp (dimensionless or rad).
constexpr double kExactTol = 1e-12;
// The least-squares step reproduces a small joint step to first order: error ~ step^2.
constexpr double kLinearTol_rad_s = 1e-3;

const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

plugin::JointTargets Coupled(double spread, double p1, double p2, double p3) {
  plugin::JointTargets j;
  j.spread_rad = spread;
  j.proximal_rad = {p1, p2, p3};
  for (std::size_t k = 0; k < 3; ++k)
    j.distal_rad[k] = j.proximal_rad[k] / 3.0;
  return j;
}

ServoParameters NoSqueeze() {
  ServoParameters p;
  p.squeeze_rad = 0.0;
  return p;
}

cga::Motor Pose(double x, double y, double z, double angle_about_z = 0.0) {
  return cga::Motor::Translation({x, y, z}) *
         cga::Motor(cga::Rotor::FromAxisAngle(Eigen::Vector3d::UnitZ(), angle_about_z));
}

// eps of a pure shift is |t| / length_scale.
TEST(ServoPoseError, ShiftIsDistanceOverLengthScale) {
  ServoParameters p;
  p.length_scale_m = 0.01;
  EXPECT_NEAR(PoseError(Pose(0, 0, 0.1), Pose(0.03, -0.04, 0.1), p), 5.0, 1e-9);
}

// eps of a pure turn about the target frame's origin is angle / angle_scale.
TEST(ServoPoseError, TurnIsAngleOverAngleScale) {
  ServoParameters p;
  p.angle_scale_rad = 0.1;
  const cga::Motor target = Pose(0.01, 0.02, 0.1);
  EXPECT_NEAR(PoseError(target, target * Pose(0, 0, 0, 0.25), p), 2.5, 1e-9);
}

// The error is measured in the target's object frame: moving the palm (both poses) changes
// nothing.
TEST(ServoPoseError, DoesNotDependOnThePalm) {
  const ServoParameters p;
  const cga::Motor target = Pose(0.0, 0.0, 0.12, 0.3), estimate = Pose(0.004, 0.0, 0.118, 0.35);
  const cga::Motor palm = Pose(0.2, -0.1, 0.05, 1.1);
  EXPECT_NEAR(PoseError(target, estimate, p), PoseError(palm * target, palm * estimate, p), 1e-9);
}

// A half turn (the motor's scalar part 0, where a sign flip of M must not matter) is finite.
TEST(ServoPoseError, HalfTurnIsFinite) {
  ServoParameters p;
  p.angle_scale_rad = 1.0;
  EXPECT_NEAR(PoseError(Pose(0, 0, 0), Pose(0, 0, 0, 3.14159265358979323846), p),
              3.14159265358979323846, 1e-6);
}

// Eq. 59 at eps = 0 gives the target angles (no squeeze).
TEST(ServoBlend, AtZeroErrorIsTheTarget) {
  const plugin::JointTargets t = Coupled(0.5, 1.0, 0.9, 1.1), a = Coupled(0.2, 0.1, 0.2, 0.3);
  const plugin::JointTargets d = BlendJoints(Hand(), t, a, 0.0, NoSqueeze());
  EXPECT_NEAR(d.spread_rad, t.spread_rad, kExactTol);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(d.proximal_rad[k], t.proximal_rad[k], kExactTol);
    EXPECT_NEAR(d.distal_rad[k], t.distal_rad[k], kExactTol);
  }
}

// Eq. 59 as eps -> infinity keeps the actual finger angles (the hand waits).
TEST(ServoBlend, AtLargeErrorIsTheActualAngles) {
  const plugin::JointTargets t = Coupled(0.5, 1.0, 0.9, 1.1), a = Coupled(0.2, 0.1, 0.2, 0.3);
  for (double eps : {30.0, 1e6, std::numeric_limits<double>::infinity()}) {
    const plugin::JointTargets d = BlendJoints(Hand(), t, a, eps, NoSqueeze());
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(d.proximal_rad[k], a.proximal_rad[k]) << eps;
      EXPECT_EQ(d.distal_rad[k], a.distal_rad[k]) << eps;
    }
  }
}

// Between the two, eq. 59's weight is exactly e^{-eps^2}.
TEST(ServoBlend, WeightIsGaussianOfTheError) {
  const plugin::JointTargets t = Coupled(0.5, 1.0, 1.0, 1.0), a = Coupled(0.5, 0.0, 0.0, 0.0);
  const plugin::JointTargets d = BlendJoints(Hand(), t, a, 0.7, NoSqueeze());
  EXPECT_NEAR(d.proximal_rad[2], std::exp(-0.49), kExactTol);
}

// The spread is not a finger angle: without blend_spread it goes to the target at any eps.
TEST(ServoBlend, SpreadGoesToTheTargetUnlessBlended) {
  const plugin::JointTargets t = Coupled(0.6, 1.0, 1.0, 1.0), a = Coupled(0.1, 0.0, 0.0, 0.0);
  EXPECT_NEAR(BlendJoints(Hand(), t, a, 50.0, NoSqueeze()).spread_rad, 0.6, kExactTol);
  ServoParameters blended = NoSqueeze();
  blended.blend_spread = true;
  EXPECT_NEAR(BlendJoints(Hand(), t, a, 50.0, blended).spread_rad, 0.1, kExactTol);
}

// The squeeze closes the finger targets past the contact, the distal joint coupled at 1/3.
TEST(ServoBlend, SqueezeClosesPastTheTarget) {
  ServoParameters p;
  p.squeeze_rad = 0.3;
  const plugin::JointTargets t = Coupled(0.5, 1.0, 1.0, 1.0);
  const plugin::JointTargets d = BlendJoints(Hand(), t, t, 0.0, p);
  EXPECT_NEAR(d.proximal_rad[0], 1.3, kExactTol);
  EXPECT_NEAR(d.distal_rad[0], 1.0 / 3.0 + 0.1, kExactTol);
}

// Desired angles never leave the joint limits (target beyond them, margin honoured).
TEST(ServoBlend, DesiredAnglesStayWithinLimits) {
  ServoParameters p;
  p.joint_limit_margin_rad = 0.01;
  const hand::JointLimits& lim = Hand().limits();
  const plugin::JointTargets t = Coupled(10.0, 10.0, -5.0, 10.0), a = Coupled(0.1, 0.1, 0.1, 0.1);
  const plugin::JointTargets d = BlendJoints(Hand(), t, a, 0.0, p);
  EXPECT_LE(d.spread_rad, lim.spread_upper - 0.01 + kExactTol);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LE(d.proximal_rad[k], lim.proximal_upper - 0.01 + kExactTol);
    EXPECT_GE(d.proximal_rad[k], lim.proximal_lower + 0.01 - kExactTol);
    EXPECT_LE(d.distal_rad[k], lim.distal_upper - 0.01 + kExactTol);
  }
}

std::vector<plugin::ControllerTarget> ThreeTargets() {
  std::vector<plugin::ControllerTarget> targets(3);
  targets[0].style = "a";
  targets[0].M_HO = Pose(0.0, 0.0, 0.12);
  targets[1].style = "b";
  targets[1].M_HO = Pose(0.05, 0.0, 0.12);
  targets[2].style = "c";
  targets[2].M_HO = Pose(0.0, 0.0, 0.12, 1.0);
  return targets;
}

// With no target chosen yet the least eps wins, whichever of the three it is.
TEST(ServoChoice, PicksTheNearestTarget) {
  ServoParameters p;
  const auto targets = ThreeTargets();
  std::vector<double> errors(3);
  EXPECT_EQ(ChooseTarget(targets, Pose(0.001, 0.0, 0.12), -1, p, errors), 0);
  EXPECT_EQ(ChooseTarget(targets, Pose(0.045, 0.0, 0.12), -1, p, errors), 1);
  EXPECT_EQ(ChooseTarget(targets, Pose(0.0, 0.0, 0.12, 0.9), -1, p, errors), 2);
  EXPECT_LT(errors[2], errors[0]);
}

// The current target is kept while it is within the hysteresis of the nearest, not beyond.
TEST(ServoChoice, HysteresisKeepsTheCurrentTarget) {
  ServoParameters p;
  p.length_scale_m = 0.01;
  p.switch_hysteresis = 1.0;
  const auto targets = ThreeTargets();
  std::vector<double> errors(3);
  // 27 mm from a, 23 mm from b: eps 2.7 vs 2.3, within the hysteresis of 1.
  EXPECT_EQ(ChooseTarget(targets, Pose(0.027, 0.0, 0.12), 0, p, errors), 0);
  // 35 mm from a, 15 mm from b: beyond it.
  EXPECT_EQ(ChooseTarget(targets, Pose(0.035, 0.0, 0.12), 0, p, errors), 1);
}

// No target to choose from is a caller's bug, reported.
TEST(ServoChoice, NoTargetThrows) {
  std::vector<double> errors;
  EXPECT_THROW(ChooseTarget({}, Pose(0, 0, 0), -1, ServoParameters{}, errors),
               std::invalid_argument);
}

double TipError(const plugin::JointTargets& a, const plugin::JointTargets& b) {
  return (FingertipPositions(Hand(), a) - FingertipPositions(Hand(), b)).norm();
}

plugin::JointTargets Advance(const plugin::JointTargets& a, const plugin::JointTargets& rate,
                             double dt) {
  plugin::JointTargets n = a;
  n.spread_rad += rate.spread_rad * dt;
  for (std::size_t k = 0; k < 3; ++k) {
    n.proximal_rad[k] += rate.proximal_rad[k] * dt;
    n.distal_rad[k] += rate.distal_rad[k] * dt;
  }
  return n;
}

// The commanded velocity reduces the fingertip error of every finger, F3 included (the paper
// writes eq. 40 for one finger; all three are stacked here).
TEST(ServoVelocity, ReducesTheErrorOfEveryFinger) {
  const ServoParameters p;
  const double dt = 1.0 / 60.0;
  const plugin::JointTargets a = Coupled(0.3, 0.4, 0.5, 0.6), d = Coupled(0.5, 1.2, 1.0, 1.3);
  const plugin::JointTargets rate = JointVelocities(Hand(), d, a, dt, p);
  const plugin::JointTargets next = Advance(a, rate, dt);
  const Eigen::Matrix<double, 9, 1> before =
      FingertipPositions(Hand(), d) - FingertipPositions(Hand(), a);
  const Eigen::Matrix<double, 9, 1> after =
      FingertipPositions(Hand(), d) - FingertipPositions(Hand(), next);
  for (int f = 0; f < 3; ++f) {
    EXPECT_LT(after.segment<3>(3 * f).norm(), before.segment<3>(3 * f).norm()) << "F" << f + 1;
  }
  EXPECT_LT(TipError(d, next), TipError(d, a));
}

// Eq. 40's coefficients are degrees per encoder count in the paper; in radians a small joint
// step asked of the law comes back as that step over dt (with degrees it would be off by
// 180 / pi). The spread's sign follows the step for the mirrored fingers (eq. 40's -2/35).
TEST(ServoVelocity, SmallStepGivesTheJointRatesInRadians) {
  ServoParameters p;
  p.dls_damping_m = 0.0;
  const double dt = 0.01;
  const plugin::JointTargets a = Coupled(0.4, 0.7, 0.8, 0.9),
                             d = Coupled(0.401, 0.702, 0.799, 0.9015);
  const plugin::JointTargets rate = JointVelocities(Hand(), d, a, dt, p);
  EXPECT_NEAR(rate.spread_rad, 0.1, kLinearTol_rad_s);
  EXPECT_NEAR(rate.proximal_rad[0], 0.2, kLinearTol_rad_s);
  EXPECT_NEAR(rate.proximal_rad[1], -0.1, kLinearTol_rad_s);
  EXPECT_NEAR(rate.proximal_rad[2], 0.15, kLinearTol_rad_s);
  EXPECT_NEAR(rate.distal_rad[2], 0.05, kLinearTol_rad_s);
}

// Far targets are reached at no more than the speed limits, with the direction kept.
TEST(ServoVelocity, RespectsSpeedLimits) {
  ServoParameters p;
  p.max_spread_speed_rad_s = 0.2;
  p.max_proximal_speed_rad_s = 0.5;
  p.max_distal_speed_rad_s = 0.1;
  const double dt = 1.0 / 60.0;
  const plugin::JointTargets a = Coupled(0.1, 0.1, 0.1, 0.1), d = Coupled(1.5, 2.0, 2.0, 2.0);
  const plugin::JointTargets rate = JointVelocities(Hand(), d, a, dt, p);
  EXPECT_LE(std::abs(rate.spread_rad), 0.2 + kExactTol);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(rate.proximal_rad[k]), 0.5 + kExactTol);
    EXPECT_LE(std::abs(rate.distal_rad[k]), 0.1 + kExactTol);
    EXPECT_GT(rate.proximal_rad[k], 0.0);
  }
  EXPECT_LT(TipError(d, Advance(a, rate, dt)), TipError(d, a));
}

// A joint next to its limit is not driven through it within dt.
TEST(ServoVelocity, RespectsJointLimitsWithinTheStep) {
  ServoParameters p;
  p.max_proximal_speed_rad_s = 10.0;
  p.max_distal_speed_rad_s = 10.0;
  const double dt = 0.1;
  const hand::JointLimits& lim = Hand().limits();
  const double near_top = lim.proximal_upper - 0.01;
  const plugin::JointTargets a = Coupled(0.2, near_top, 0.5, 0.5);
  plugin::JointTargets d = a;
  d.proximal_rad[0] = near_top + 1.0;  // beyond the limit, as a raw desired angle
  d.distal_rad[0] = (near_top + 1.0) / 3.0;
  const plugin::JointTargets next = Advance(a, JointVelocities(Hand(), d, a, dt, p), dt);
  EXPECT_LE(next.proximal_rad[0], lim.proximal_upper + kExactTol);
  EXPECT_LE(next.distal_rad[0], lim.distal_upper + kExactTol);
}

// No time step, no velocity (the law never divides by zero).
TEST(ServoVelocity, ZeroTimeStepGivesZeroRates) {
  const plugin::JointTargets rate =
      JointVelocities(Hand(), Coupled(1, 1, 1, 1), Coupled(0, 0, 0, 0), 0.0, ServoParameters{});
  EXPECT_EQ(rate.spread_rad, 0.0);
  EXPECT_EQ(rate.proximal_rad[0], 0.0);
}

// Repeated steps with the object at the target pose converge on the target angles.
TEST(ServoStep, ConvergesAtTheTargetPose) {
  ServoParameters p = NoSqueeze();
  const auto targets = ThreeTargets();
  std::vector<plugin::ControllerTarget> with_joints = targets;
  with_joints[1].joints = Coupled(0.5, 1.0, 1.1, 0.9);
  plugin::ControlInput in;
  in.hand = &Hand();
  in.M_HO_estimated = with_joints[1].M_HO;
  in.joints_actual = Coupled(0.0, 0.0, 0.0, 0.0);
  in.targets = with_joints;
  in.dt_s = 1.0 / 60.0;
  int chosen = -1;
  for (int i = 0; i < 240; ++i) {
    const plugin::ControlOutput out = ServoStep(in, chosen, p);
    chosen = out.chosen_target;
    in.joints_actual = Advance(in.joints_actual, out.joint_velocity_rad_s, in.dt_s);
  }
  EXPECT_EQ(chosen, 1);
  EXPECT_NEAR(in.joints_actual.proximal_rad[1], 1.1, 1e-3);
  EXPECT_NEAR(in.joints_actual.spread_rad, 0.5, 1e-3);
}

}  // namespace
}  // namespace graspd::servo
