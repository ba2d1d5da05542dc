// Tests of server/hand/drivetrain.h and hand_state.h: couplings, TorqueSwitch, encoders.
#include "server/hand/drivetrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "server/hand/barrett_hand_model.h"
#include "server/hand/hand_state.h"

namespace graspd::hand {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Products and quotients of a few exact ratios: rounding only.
constexpr double kRatioTolerance = 1e-15;

const BarrettHandModel& Model() {
  static const BarrettHandModel model = BarrettHandModel::Builtin();
  return model;
}

// The BH8-262's conversions are the paper's 2/35, 1/125 and 1/375 degrees per count, in
// radians: the pi/180 that eqs. 32-34 drop.
TEST(DrivetrainTest, Bh8_262CountsAreThePapersDegreesInRadians) {
  EXPECT_NEAR(SpreadPerCount(Model(), EncoderType::kBh8_262), 2.0 / 35.0 * kDeg, 1e-18);
  EXPECT_NEAR(ProximalPerCount(Model(), EncoderType::kBh8_262), 1.0 / 125.0 * kDeg, 1e-18);
  EXPECT_NEAR(CoupledDistalPerCount(Model(), EncoderType::kBh8_262), 1.0 / 375.0 * kDeg, 1e-18);
  // The paper's q1/250 (eq. 33) is a half-angle in degrees: 17500 counts close the proximal
  // joint to 140 deg = 2.443 rad, not 140 rad.
  const double q1 = 17500.0;
  EXPECT_NEAR(q1 * ProximalPerCount(Model(), EncoderType::kBh8_262), 140.0 * kDeg, 1e-13);
  EXPECT_NEAR(2.0 * (q1 / 250.0) * kDeg, 140.0 * kDeg, 1e-13);
  // And 3150 spread counts are pi (GraspIt's driver for the serial hand).
  EXPECT_NEAR(3150.0 * SpreadPerCount(Model(), EncoderType::kBh8_262), M_PI, 1e-13);
}

// The BH8-280/282 pucks count 4096 per motor revolution: pi of spread is 35840 counts, and
// the proximal joint moves 2 pi / 4096 / 125 per count.
TEST(DrivetrainTest, Bh8_280CountsAre4096PerMotorRevolution) {
  EXPECT_NEAR(35840.0 * SpreadPerCount(Model(), EncoderType::kBh8_280_282), M_PI, 1e-13);
  EXPECT_NEAR(ProximalPerCount(Model(), EncoderType::kBh8_280_282), 1.227184630308513e-05, 1e-19);
  EXPECT_NEAR(CoupledDistalPerCount(Model(), EncoderType::kBh8_280_282), 4.0906154343617095e-06,
              1e-19);
  const double motor = MotorAngleFromCounts(Model(), EncoderType::kBh8_280_282, 12345.0);
  EXPECT_NEAR(CountsFromMotorAngle(Model(), EncoderType::kBh8_280_282, motor), 12345.0, 1e-9);
}

// Before breakaway distal = motor / 375 = proximal / 3.
TEST(DrivetrainTest, CoupledJointsFollowTheGearRatios) {
  const FingerJointAngles j = CoupledJointsFromMotor(Model(), 200.0);
  EXPECT_NEAR(j.proximal, 200.0 / 125.0, kRatioTolerance);
  EXPECT_NEAR(j.distal, 200.0 / 375.0, kRatioTolerance);
  EXPECT_NEAR(j.distal, j.proximal / 3.0, kRatioTolerance);
  EXPECT_NEAR(SpreadFromMotor(Model(), SpreadMotorFromSpread(Model(), 1.2)), 1.2, kRatioTolerance);
}

// Closing freely keeps the coupling; the motor angle is recovered from the joints.
TEST(DrivetrainTest, FreeClosingStaysCoupled) {
  HandState s;
  for (double q = 0.0; q <= 250.0; q += 10.0) {
    DriveFinger(Model(), Finger::kF2, q, false, s);
    EXPECT_FALSE(s.breakaway[1]);
    EXPECT_NEAR(s.proximal[1], q / 125.0, kRatioTolerance);
    EXPECT_NEAR(s.distal[1], q / 375.0, kRatioTolerance);
    EXPECT_NEAR(FingerMotorAngle(Model(), s, Finger::kF2), q, 1e-12);
  }
}

// TorqueSwitch: once blocked the proximal link stays and the distal closes at 4/375 per motor
// unit; the joint angles are continuous at breakaway.
TEST(DrivetrainTest, TorqueSwitchHoldsProximalAndClosesDistalFaster) {
  HandState s;
  DriveFinger(Model(), Finger::kF1, 100.0, false, s);
  const double held = s.proximal[0];
  const double distal_at_block = s.distal[0];
  DriveFinger(Model(), Finger::kF1, 100.0, true, s);  // blocked where it stands
  EXPECT_TRUE(s.breakaway[0]);
  EXPECT_NEAR(s.distal[0], distal_at_block, 1e-15);    // continuous
  DriveFinger(Model(), Finger::kF1, 130.0, false, s);  // still broken away: no need to block
  EXPECT_TRUE(s.breakaway[0]);
  EXPECT_EQ(s.proximal[0], held);
  EXPECT_NEAR(s.distal[0] - distal_at_block, 30.0 * 4.0 / 375.0, 1e-14);
  EXPECT_NEAR(FingerMotorAngle(Model(), s, Finger::kF1), 130.0, 1e-12);
  // Other fingers are unaffected.
  EXPECT_FALSE(s.breakaway[1]);
}

// Opening after a breakaway re-engages where the finger broke away (motor = 125 proximal).
TEST(DrivetrainTest, OpeningReengagesAtTheBreakawayPoint) {
  HandState s;
  DriveFinger(Model(), Finger::kF3, 100.0, false, s);
  DriveFinger(Model(), Finger::kF3, 100.0, true, s);
  DriveFinger(Model(), Finger::kF3, 140.0, false, s);
  DriveFinger(Model(), Finger::kF3, 100.5, false, s);
  EXPECT_TRUE(s.breakaway[2]);
  DriveFinger(Model(), Finger::kF3, 90.0, false, s);
  EXPECT_FALSE(s.breakaway[2]);
  EXPECT_NEAR(s.proximal[2], 90.0 / 125.0, kRatioTolerance);
  EXPECT_NEAR(s.distal[2], 90.0 / 375.0, kRatioTolerance);
}

// The proximal stop acts as a block, and the distal stops at its limit.
TEST(DrivetrainTest, JointLimitsStopTheLinks) {
  HandState s;
  const double stop = Model().limits().proximal_upper;
  DriveFinger(Model(), Finger::kF1, 125.0 * stop + 1.0, false, s);
  EXPECT_TRUE(s.breakaway[0]);
  EXPECT_EQ(s.proximal[0], stop);
  DriveFinger(Model(), Finger::kF1, 1e6, false, s);
  EXPECT_EQ(s.distal[0], Model().limits().distal_upper);
  DriveSpread(Model(), 1e6, s);
  EXPECT_EQ(s.spread, Model().limits().spread_upper);
  DriveFinger(Model(), Finger::kF2, -5.0, false, s);
  EXPECT_EQ(s.proximal[1], 0.0);
  EXPECT_EQ(s.distal[1], 0.0);
}

// Coupled states satisfy the coupling and the limits; bad states are named in the message.
TEST(HandStateTest, CheckHandStateNamesTheOffendingJoint) {
  const HandState ok = CoupledHandState(Model(), 1.0, {0.3, 0.6, 0.9});
  EXPECT_NO_THROW(CheckHandState(Model(), ok));
  EXPECT_TRUE(IsWithinLimits(Model(), ok));
  EXPECT_NEAR(ok.distal[2], 0.3, kRatioTolerance);

  HandState bad = ok;
  bad.proximal[1] = 3.0;
  EXPECT_FALSE(IsWithinLimits(Model(), bad));
  try {
    CheckHandState(Model(), bad);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("F2 proximal = 3 rad is outside"), std::string::npos)
        << e.what();
  }
  bad = ok;
  bad.distal[0] = 0.5;  // coupled but not proximal / 3
  try {
    CheckHandState(Model(), bad);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("F1 is coupled"), std::string::npos) << e.what();
  }
  bad.breakaway[0] = true;  // after breakaway the distal is free
  EXPECT_NO_THROW(CheckHandState(Model(), bad));
  bad.spread = std::nan("");
  EXPECT_THROW(CheckHandState(Model(), bad), std::invalid_argument);
  EXPECT_FALSE(IsWithinLimits(Model(), bad));
}

}  // namespace
}  // namespace graspd::hand
