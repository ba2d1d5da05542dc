// Tests of server/sim/trial_protocol.h and the phase paths of detail/phase_motion.h.
#include "server/sim/trial_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/sim/detail/phase_motion.h"

namespace graspd::sim {
namespace {

std::vector<std::string> Kinds(const TrialProtocol& p) {
  std::vector<std::string> out;
  for (const Phase& phase : p.phases)
    out.emplace_back(PhaseKindName(phase));
  return out;
}

// The presets are the phases the brief lists, and every preset validates.
TEST(TrialProtocolTest, Presets) {
  using V = std::vector<std::string>;
  EXPECT_EQ(Kinds(LiftProtocol()), (V{"approach", "close", "lift", "hold"}));
  EXPECT_EQ(Kinds(ShakeProtocol()), (V{"approach", "close", "lift", "hold", "shake", "shake"}));
  EXPECT_EQ(Kinds(Gravity6Protocol()).size(), 8u);
  EXPECT_EQ(Kinds(TugProtocol()).size(), 9u);
  for (const char* name : {"lift", "shake", "gravity6", "tug"}) {
    EXPECT_NO_THROW(ValidateProtocol(ProtocolPreset(name))) << name;
  }
  const TrialProtocol lift = LiftProtocol();
  EXPECT_DOUBLE_EQ(std::get<LiftPhase>(lift.phases[2]).distance_m, 0.1);
  EXPECT_DOUBLE_EQ(std::get<HoldPhase>(lift.phases[3]).duration_s, 1.0);
  // gravity6 visits +x, -x, +y, -y, +z, -z of the palm frame.
  const TrialProtocol g6 = Gravity6Protocol();
  EXPECT_EQ(std::get<GravityPhase>(g6.phases[2]).direction_H, Eigen::Vector3d::UnitX());
  EXPECT_EQ(std::get<GravityPhase>(g6.phases[7]).direction_H, -Eigen::Vector3d::UnitZ());
}

// Unknown presets and bad phases are refused with a message naming them.
TEST(TrialProtocolTest, ValidationNamesTheField) {
  try {
    (void)ProtocolPreset("wobble");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gravity6"), std::string::npos) << e.what();
  }
  TrialProtocol p = LiftProtocol();
  std::get<LiftPhase>(p.phases[2]).direction_W = Eigen::Vector3d(0, 0, 2);
  try {
    ValidateProtocol(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("phases[2] (lift).direction_W"), std::string::npos)
        << e.what();
  }
  p = LiftProtocol();
  p.thresholds.slip_distance_m = -1.0;
  EXPECT_THROW(ValidateProtocol(p), std::invalid_argument);
}

// The palm paths start and end at rest and where they should.
TEST(PhaseMotionTest, PathsAreSmoothAndEndWhereTheySay) {
  EXPECT_EQ(detail::SmoothStep(0.0), 0.0);
  EXPECT_EQ(detail::SmoothStep(1.0), 1.0);
  EXPECT_NEAR(detail::SmoothStep(0.5), 0.5, 1e-15);
  const Eigen::Isometry3d start = Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3));
  const LiftPhase lift;
  EXPECT_NEAR(
      (detail::PalmPose(lift, start, lift.duration_s).translation() - Eigen::Vector3d(1, 2, 3.1))
          .norm(),
      0.0, 1e-12);
  // Zero velocity at both ends (quintic profile): a small step moves the palm by O(h^3).
  const double h = 1e-4;
  EXPECT_LT((detail::PalmPose(lift, start, h).translation() - start.translation()).norm(), 1e-9);
  const ShakePhase shake;
  EXPECT_LT(
      (detail::PalmPose(shake, start, shake.duration_s).translation() - start.translation()).norm(),
      1e-12);
  // The approach ends distance_m further along the palm normal.
  const ApproachPhase approach;
  const Eigen::Isometry3d end = detail::PalmPose(approach, start, approach.duration_s);
  EXPECT_NEAR((end.translation() - start.translation()).z(), approach.distance_m, 1e-12);
}

// Gravity phases turn gravity into the palm frame; tugs ramp to k m g.
TEST(PhaseMotionTest, Loads) {
  const TrialProtocol p = LiftProtocol();
  Eigen::Matrix3d R_WH =
      Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  GravityPhase g;
  g.direction_H = Eigen::Vector3d::UnitX();
  const detail::ObjectLoad load = detail::PhaseLoad(g, p, 1.0, R_WH, 0.0);
  EXPECT_NEAR((load.gravity_W - p.gravity_m_s2 * (R_WH * Eigen::Vector3d::UnitX())).norm(), 0.0,
              1e-12);
  TugPhase tug;
  tug.load_factor = 2.0;
  const detail::ObjectLoad half = detail::PhaseLoad(tug, p, 0.5, R_WH, tug.ramp_s / 2);
  EXPECT_NEAR(half.force_W.norm(), 0.5 * 2.0 * 0.5 * p.gravity_m_s2, 1e-12);
  // While closing the object floats unless the protocol says otherwise.
  EXPECT_TRUE(detail::PhaseLoad(ClosePhase{}, p, 1.0, R_WH, 0.0).gravity_W.isZero());
}

}  // namespace
}  // namespace graspd::sim
