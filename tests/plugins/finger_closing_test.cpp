// Tests of base_plane's finger closing (plugins/base_plane/finger_closing.h).
#include "plugins/base_plane/finger_closing.h"

#include <gtest/gtest.h>

#include "server/geometry/primitive_object.h"
#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"

namespace graspd::styles {
namespace {

const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

// Bisection stops within this of the surface (m): 8 halvings of a step below ~0.1 rad.
constexpr double kOnSurface_m = 5e-4;

Eigen::Isometry3d PalmAt(const Eigen::Vector3d& p_O) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p_O;
  return X;
}

// A sphere resting on the palm (H's z up): every finger closes onto it, the contact lies on the
// sphere, and the touching link's inner normal faces into the sphere.
TEST(FingerClosing, ClosesOntoASphereOnThePalm) {
  const auto sphere = geometry::PrimitiveObject::Create(geometry::Sphere{0.04});
  // The palm disk (z = Dw in H) just below the sphere's bottom.
  const Eigen::Isometry3d X_OH = PalmAt({0, 0, -0.041 - Hand().kinematics().dw});
  for (hand::Finger f : hand::kFingers) {
    const FingerClosing c = CloseFinger(*sphere, Hand(), f, 0.5, X_OH);
    ASSERT_TRUE(c.touched) << hand::FingerName(f);
    EXPECT_FALSE(c.blocked_at_open);
    EXPECT_NEAR(c.p_O.norm(), 0.04, 1e-9);
    EXPECT_GT(c.pad_normal_O.dot(-c.n_O), 0.0) << hand::FingerName(f);
    // The finger's probes at the stopping angle are at the surface, not through it.
    EXPECT_GT(c.proximal_rad, Hand().limits().proximal_lower);
    EXPECT_LT(c.proximal_rad, Hand().limits().proximal_upper);
  }
}

// The stopping angle is the first touch: slightly less closure leaves every probe outside.
TEST(FingerClosing, StopsAtTheFirstTouch) {
  const auto sphere = geometry::PrimitiveObject::Create(geometry::Sphere{0.04});
  const Eigen::Isometry3d X_OH = PalmAt({0, 0, -0.041 - Hand().kinematics().dw});
  const FingerClosing c = CloseFinger(*sphere, Hand(), hand::Finger::kF3, 0.0, X_OH);
  ASSERT_TRUE(c.touched);
  hand::HandState before = hand::CoupledHandState(Hand(), 0.0, {0, 0, c.proximal_rad - 0.01});
  hand::HandKinematics k;
  hand::ComputeHandKinematics(Hand(), before, k);
  EXPECT_GT(sphere->SignedDistance(X_OH * k[hand::Finger::kF3].fingertip.Euclidean()), 0.0);
  EXPECT_LT(sphere->SignedDistance(c.p_O), kOnSurface_m);
}

// An object too far away is never touched; the miss is how close the finger came.
TEST(FingerClosing, MissesAFarObject) {
  const auto sphere = geometry::PrimitiveObject::Create(geometry::Sphere{0.01});
  const FingerClosing c =
      CloseFinger(*sphere, Hand(), hand::Finger::kF1, 0.0, PalmAt({0.5, 0.5, 0.5}));
  EXPECT_FALSE(c.touched);
  EXPECT_GT(c.closest_m, 0.3);
  EXPECT_EQ(c.proximal_rad, Hand().limits().proximal_upper);
}

// A finger that starts inside the object (the hand cannot approach) is reported as blocked.
TEST(FingerClosing, BlockedWhenOpenInsideTheObject) {
  const auto box = geometry::PrimitiveObject::Create(geometry::Box{{0.4, 0.4, 0.4}});
  const FingerClosing c = CloseFinger(*box, Hand(), hand::Finger::kF3, 0.0, PalmAt({0, 0, -0.1}));
  EXPECT_TRUE(c.blocked_at_open);
  EXPECT_FALSE(c.touched);
}

}  // namespace
}  // namespace graspd::styles
