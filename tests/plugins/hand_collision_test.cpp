// Tests of the approach-collision check (plugins/common/hand_collision.h).
#include "plugins/common/hand_collision.h"

#include <gtest/gtest.h>

#include "server/geometry/primitive_object.h"
#include "server/hand/hand_state.h"

namespace graspd::styles {
namespace {

const hand::BarrettHandModel& Hand() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin("bh8_282");
  return model;
}

Eigen::Isometry3d At(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

const hand::HandState kOpen{};

// A box sunk into the palm collides, and the check names the palm.
TEST(HandCollision, PalmInsideABox) {
  const auto box = geometry::PrimitiveObject::Create(geometry::Box{{0.2, 0.2, 0.1}});
  // The palm disk (z = Dw in H) 20 mm below the box's top face z = 0.05.
  const HandCollision hit =
      CheckHandCollision(*box, Hand(), kOpen, At({0, 0, 0.03 - Hand().kinematics().dw}));
  EXPECT_TRUE(hit.colliding);
  EXPECT_EQ(hit.where, "palm");
  EXPECT_NEAR(hit.deepest_m, -0.02, 1e-9);
}

// The same box 10 mm above the palm does not.
TEST(HandCollision, ClearOfTheBox) {
  const auto box = geometry::PrimitiveObject::Create(geometry::Box{{0.05, 0.05, 0.05}});
  const HandCollision hit =
      CheckHandCollision(*box, Hand(), kOpen, At({0, 0, -0.035 - Hand().kinematics().dw}));
  EXPECT_FALSE(hit.colliding) << hit.where << " " << hit.deepest_m;
}

// Without the palm check only the links count (a small sphere sunk into the palm's centre,
// clear of the knuckles, which start on the palm: F3's at its centre).
TEST(HandCollision, PalmCheckCanBeSkipped) {
  const auto sphere = geometry::PrimitiveObject::Create(geometry::Sphere{0.008});
  HandCollisionOptions o;
  o.check_palm = false;
  const HandCollision hit =
      CheckHandCollision(*sphere, Hand(), kOpen, At({0, 0, -Hand().kinematics().dw}), o);
  EXPECT_FALSE(hit.colliding);
}

// Within the tolerance a shallow touch is not a collision.
TEST(HandCollision, ToleranceAllowsAShallowTouch) {
  const auto box = geometry::PrimitiveObject::Create(geometry::Box{{0.2, 0.2, 0.1}});
  const HandCollision hit =
      CheckHandCollision(*box, Hand(), kOpen, At({0, 0, 0.049 - Hand().kinematics().dw}));
  EXPECT_FALSE(hit.colliding);
  EXPECT_LT(hit.deepest_m, 0.0);
}

}  // namespace
}  // namespace graspd::styles
