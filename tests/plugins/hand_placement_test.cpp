// Tests of PlaceHand (plugins/common/hand_placement.h): contacts the hand can reach by
// construction are reached, with the pads facing the surface; unreachable and degenerate
// contacts are reported, not thrown.
#include "plugins/common/hand_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/hand/kinematics.h"

namespace graspd::styles {
namespace {

const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

// The alternation converges linearly; within its default 8 rounds it gets this close to an
// exact fit (m), well inside the styles' 2 mm reach tolerance.
constexpr double kFit_m = 5e-4;
// Pads of such a fit are within about 8 deg of flat.
constexpr double kFlatPad = 0.985;

struct Contacts {
  std::array<Eigen::Vector3d, 3> p, n;
};

// Fingertips of a hand state moved by X_OH, with outward normals opposite the pad normals: a
// grasp the hand reaches exactly with its pads flat.
Contacts FromHandState(const hand::HandState& state, const Eigen::Isometry3d& X_OH) {
  hand::HandKinematics k;
  hand::ComputeHandKinematics(Hand(), state, k);
  Contacts c;
  for (hand::Finger f : hand::kFingers) {
    const int i = hand::Index(f);
    c.p[i] = X_OH * k[f].fingertip.Euclidean();
    c.n[i] = -(X_OH.linear() * hand::FingertipFrame(Hand(), f, k[f]).RotationMatrix().col(2));
  }
  return c;
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  return X;
}

// Contacts made by the hand itself at several spreads and closings are reached exactly, pads
// flat, on the right side (the F1/F2 labels as given).
TEST(PlaceHand, ReachesContactsTheHandMade) {
  for (double spread : {0.0, 0.4, 1.0}) {
    for (double t : {0.5, 0.9, 1.2}) {
      const hand::HandState state = hand::CoupledHandState(Hand(), spread, {t, t + 0.1, t - 0.1});
      const Contacts c = FromHandState(state, SomePose());
      const HandPlacement h = PlaceHand(Hand(), c.p, c.n);
      ASSERT_TRUE(h.valid);
      EXPECT_TRUE(h.reachable) << "spread " << spread << " t " << t << " miss " << h.max_miss_m;
      EXPECT_LT(h.max_miss_m, kFit_m) << "spread " << spread << " t " << t;
      EXPECT_GT(h.pad_alignment, kFlatPad) << "spread " << spread << " t " << t;
      EXPECT_EQ(h.finger_contact, (std::array<int, 3>{0, 1, 2}));
      for (int k = 0; k < 3; ++k)
        EXPECT_LT((h.fingertip_O[k] - c.p[k]).norm(), kFit_m);
    }
  }
}

// A fixed spread is kept (the parallel style's spread 0).
TEST(PlaceHand, KeepsAFixedSpread) {
  const Contacts c =
      FromHandState(hand::CoupledHandState(Hand(), 0.0, {0.8, 0.8, 0.9}), SomePose());
  PlacementOptions o;
  o.fix_spread = true;
  o.spread_rad = 0.0;
  const HandPlacement h = PlaceHand(Hand(), c.p, c.n, o);
  EXPECT_TRUE(h.reachable);
  EXPECT_EQ(h.state.spread, 0.0);
}

// With F1 and F2 swapped, the mirror labelling is the one that keeps the pads on the surface.
TEST(PlaceHand, FindsTheMirrorLabelling) {
  const Contacts c =
      FromHandState(hand::CoupledHandState(Hand(), 0.5, {0.8, 0.8, 0.8}), SomePose());
  const HandPlacement h = PlaceHand(Hand(), {c.p[1], c.p[0], c.p[2]}, {c.n[1], c.n[0], c.n[2]});
  EXPECT_TRUE(h.reachable);
  EXPECT_EQ(h.finger_contact, (std::array<int, 3>{1, 0, 2}));
  EXPECT_GT(h.pad_alignment, kFlatPad);
}

// Contacts half a metre apart are out of reach: reported with the miss, not thrown.
TEST(PlaceHand, ReportsUnreachableContacts) {
  const HandPlacement h = PlaceHand(
      Hand(), {Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d(0, 0.5, 0)},
      {Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()});
  ASSERT_TRUE(h.valid);
  EXPECT_FALSE(h.reachable);
  EXPECT_GT(h.max_miss_m, 0.1);
}

// Collinear contacts have no circle (eq. 58 is undefined): not valid.
TEST(PlaceHand, CollinearContactsAreNotValid) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const HandPlacement h = PlaceHand(
      Hand(), {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0.04, 0, 0)},
      {n, n, n});
  EXPECT_FALSE(h.valid);
}

// A non-finite input is a programming error upstream: std::invalid_argument naming it.
TEST(PlaceHand, RejectsNonFiniteInput) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const double nan = std::nan("");
  try {
    PlaceHand(
        Hand(),
        {Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0.02, 0, 0), Eigen::Vector3d(0, 0.04, 0)},
        {n, n, n});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contact point"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspd::styles
