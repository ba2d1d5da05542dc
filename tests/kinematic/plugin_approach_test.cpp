// Tests of the style plugins' exact approach check (plugins/common/hand_collision.h,
// ApproachChecker), which runs on server/kinematic. Kept here because tests/plugins belongs to
// the plugins' owners; it links the plugins' static support library directly.
#include <gtest/gtest.h>

#include "plugins/common/hand_collision.h"
#include "server/geometry/primitive_object.h"
#include "server/kinematic/hand_links.h"

namespace graspd::styles {
namespace {

// FCL's EPA depth on these primitives: within 0.01 mm.
constexpr double kDepthToleranceM = 1e-5;

const hand::BarrettHandModel& Model() {
  static const hand::BarrettHandModel model = hand::BarrettHandModel::Builtin();
  return model;
}

// Height of the palm cylinder's top face in H.
double PalmTopZ() {
  const auto geometry = kinematic::HandLinkGeometry::FromModel(Model());
  const kinematic::LinkShape& c = geometry.link(kinematic::HandLink::kPalm).shapes.front();
  return c.X_LS.translation().z() + c.half_height_m;
}

// The palm under a wide slab (bottom face z_O = -0.05), its top face `depth` inside it.
Eigen::Isometry3d PalmUnderSlab(double depth) {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Eigen::Vector3d(0.0, 0.0, -0.05 + depth - PalmTopZ());
  return X_OH;
}

// A palm cylinder sunk 5 mm into a slab (the F3 clevis, which stands higher, is clear of this
// narrow slab) is a collision, named and measured.
TEST(ApproachChecker, SunkPalmCollides) {
  const auto slab = geometry::PrimitiveObject::Create(geometry::Box{{0.04, 0.04, 0.1}});
  const ApproachChecker checker(*slab, Model());
  const HandCollision hit = checker.Check(0.0, PalmUnderSlab(0.005));
  EXPECT_TRUE(hit.colliding);
  EXPECT_EQ(hit.where, "palm");
  EXPECT_NEAR(hit.deepest_m, -0.005, kDepthToleranceM);
}

// The same 1 mm deep is within the 2 mm tolerance; 1 mm clear is no overlap at all.
TEST(ApproachChecker, ToleranceAndClearance) {
  const auto slab = geometry::PrimitiveObject::Create(geometry::Box{{0.04, 0.04, 0.1}});
  const ApproachChecker checker(*slab, Model());
  const HandCollision shallow = checker.Check(0.0, PalmUnderSlab(0.001));
  EXPECT_FALSE(shallow.colliding);
  EXPECT_NEAR(shallow.deepest_m, -0.001, kDepthToleranceM);
  const HandCollision clear = checker.Check(0.0, PalmUnderSlab(-0.001));
  EXPECT_FALSE(clear.colliding);
  EXPECT_EQ(clear.deepest_m, 0.0);
}

// Without the palm check, a palm sunk into the object does not count (style two presses it).
TEST(ApproachChecker, PalmCanBeLeftOut) {
  const auto slab = geometry::PrimitiveObject::Create(geometry::Box{{0.04, 0.04, 0.1}});
  const ApproachChecker checker(*slab, Model());
  HandCollisionOptions options;
  options.check_palm = false;
  EXPECT_FALSE(checker.Check(0.0, PalmUnderSlab(0.005), options).colliding);
}

}  // namespace
}  // namespace graspd::styles
