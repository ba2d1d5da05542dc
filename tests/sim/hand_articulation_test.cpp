// Tests of server/sim/hand_articulation.h: the Bullet multibody's link frames against the CGA
// forward kinematics of server/hand, and the articulation's geometry.
#include "server/sim/hand_articulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>

#include "server/hand/barrett_hand_model.h"

namespace graspd::sim {
namespace {

// The brief's bound: Bullet's link frames agree with the CGA kinematics to 0.1 mm. Axes are
// compared as the displacement of a point 0.1 m along them (the size of a finger).
constexpr double kFrameToleranceM = 1e-4;
constexpr double kLeverM = 0.1;
constexpr int kRandomStates = 200;

double FrameDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  double d = (a.translation() - b.translation()).norm();
  for (int c = 0; c < 3; ++c)
    d = std::max(d, kLeverM * (a.linear().col(c) - b.linear().col(c)).norm());
  return d;
}

hand::HandState RandomState(const hand::BarrettHandModel& model, std::mt19937_64& rng) {
  const hand::JointLimits& l = model.limits();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  hand::HandState s;
  s.spread = l.spread_lower + u(rng) * (l.spread_upper - l.spread_lower);
  for (int k = 0; k < 3; ++k) {
    s.proximal[k] = l.proximal_lower + u(rng) * (l.proximal_upper - l.proximal_lower);
    s.distal[k] = l.distal_lower + u(rng) * (l.distal_upper - l.distal_lower);
  }
  return s;
}

// Bullet's forward kinematics of the multibodies equals the paper's motors at random states,
// for the whole-hand body (servo world) and the per-finger bodies (trial rig) alike.
TEST(HandArticulationTest, BulletFramesMatchCgaKinematics) {
  for (const auto& [layout, layout_name] :
       {std::pair{BulletHandLayout::kWholeHand, "whole hand"},
        std::pair{BulletHandLayout::kPerFinger, "per finger"}}) {
    for (const char* preset : {"bh8_282", "paper", "bh280_cad"}) {
      const HandArticulation hand =
          HandArticulation::FromModel(hand::BarrettHandModel::Builtin(preset));
      std::mt19937_64 rng(5);
      double worst = 0.0;
      for (int n = 0; n < kRandomStates; ++n) {
        const hand::HandState state = RandomState(hand.model(), rng);
        const auto cga = CgaLinkPoses(hand, state);
        const auto bullet = BulletLinkPoses(hand, state, layout);
        for (int i = 0; i < kHandLinkCount; ++i)
          worst = std::max(worst, FrameDistance(cga[i], bullet[i]));
      }
      EXPECT_LT(worst, kFrameToleranceM) << preset << ", " << layout_name;
      RecordProperty(std::string("worst_frame_error_m_") + preset +
                         (layout == BulletHandLayout::kWholeHand ? "_whole" : "_per_finger"),
                     std::to_string(worst));
      std::printf("%s, %s: worst frame error %.3g m over %d states\n", preset, layout_name, worst,
                  kRandomStates);
    }
  }
}

// At home the links sit where the model's home geometry says: J2 and J3 on their frames'
// origins, and the distal frame's x along the link towards x3.
TEST(HandArticulationTest, HomeFramesSitOnTheModelJoints) {
  const HandArticulation hand = HandArticulation::FromModel(hand::BarrettHandModel::Builtin());
  const hand::FingerGeometry& g = hand.model().finger(hand::Finger::kF3);
  const LinkDescription& prox = hand.link(HandLink::kF3Proximal);
  const LinkDescription& dist = hand.link(HandLink::kF3Distal);
  EXPECT_LT((prox.X_HL.translation() - g.proximal_joint.Euclidean()).norm(), 1e-12);
  EXPECT_LT((dist.X_HL.translation() - g.distal_joint.Euclidean()).norm(), 1e-12);
  const Eigen::Vector3d along =
      (g.distal_link_end.Euclidean() - g.distal_joint.Euclidean()).normalized();
  EXPECT_LT((dist.X_HL.linear().col(0) - along).norm(), 1e-12);
  // +y of a finger link points to the grasp side (+Z at home).
  EXPECT_GT(prox.X_HL.linear().col(1).z(), 0.99);
}

// Every moving link has mass, a positive inertia and a box; the palm has its cylinder.
TEST(HandArticulationTest, LinksHaveMassAndShapes) {
  const HandArticulation hand = HandArticulation::FromModel(hand::BarrettHandModel::Builtin());
  for (const LinkDescription& link : hand.links()) {
    EXPECT_GT(link.mass_kg, 0.0) << HandLinkName(link.link);
    EXPECT_TRUE((link.inertia_B.array() > 0.0).all()) << HandLinkName(link.link);
  }
  EXPECT_DOUBLE_EQ(hand.link(HandLink::kPalm).cylinder_radius_m, 0.0445);
  EXPECT_EQ(hand.link(HandLink::kPalm).boxes.size(), 1u);  // F3's clevis
  EXPECT_NEAR(hand.palm_surface_z(), 0.084 + 0.0009, 1e-12);
}

// Settings out of range are refused with the field's name.
TEST(HandArticulationTest, RejectsBadSettings) {
  HandBodySettings s;
  s.margin_m = 0.004;
  try {
    (void)HandArticulation::FromModel(hand::BarrettHandModel::Builtin(), s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("margin_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspd::sim
