// Tests of server/kinematic/hand_clearance.h: the whole hand against primitives and meshes at
// poses whose clearance or depth has a closed form.
#include "server/kinematic/hand_clearance.h"

#include <gtest/gtest.h>

#include <random>

#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/kinematic/detail/fcl_bridge.h"

namespace graspd::kinematic {
namespace {

// FCL's EPA depth and GJK distance: within 0.01 mm of the closed form on these boxes.
constexpr double kDepthToleranceM = 1e-5;
// The sample-point bound on a tessellated box: its faces are exact, so the bound is exact too
// up to rounding.
constexpr double kBoundToleranceM = 1e-6;

const std::shared_ptr<const KinematicHand>& Hand() {
  static const auto hand = KinematicHand::Create(hand::BarrettHandModel::Builtin());
  return hand;
}

// Highest point of the palm link's shapes along z_H (the F3 clevis stands above the cylinder).
double PalmTopZ() {
  double top = -1.0;
  for (const LinkShape& s : Hand()->geometry().link(HandLink::kPalm).shapes) {
    const Eigen::Vector3d half = s.kind == ShapeKind::kBox
                                     ? s.half_extents
                                     : Eigen::Vector3d(s.radius_m, s.radius_m, s.half_height_m);
    const double reach = s.X_LS.linear().row(2).cwiseAbs().dot(half);
    top = std::max(top, s.X_LS.translation().z() + reach);
  }
  return top;
}

ClearanceOptions PalmOnly() {
  ClearanceOptions o;
  o.links.fill(false);
  o.links[0] = true;
  return o;
}

// A wide slab whose bottom face z_O = -0.05 lies `depth` below the palm's top (palm up, under
// it): the palm sinks `depth` into it.
Eigen::Isometry3d PalmUnderSlab(double depth) {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Eigen::Vector3d(0.0, 0.0, -0.05 + depth - PalmTopZ());
  return X_OH;
}

const geometry::Box kSlab{{0.6, 0.6, 0.1}};

// The palm sunk 20 mm into a box collides, with FCL's signed-distance depth of 20 mm.
TEST(HandClearance, PalmInsideABoxHasItsDepth) {
  const auto slab = CollisionObject::Create(geometry::PrimitiveObject::Create(kSlab));
  const HandClearance c =
      ComputeHandClearance(*Hand(), *slab, hand::HandState{}, PalmUnderSlab(0.02), PalmOnly());
  EXPECT_TRUE(c.colliding);
  EXPECT_EQ(c.deepest_link, HandLink::kPalm);
  EXPECT_EQ(c.penetration_method, PenetrationMethod::kFclSignedDistance);
  EXPECT_NEAR(c.penetration_m, 0.02, kDepthToleranceM);
  EXPECT_NEAR(c.clearance_m, -0.02, kDepthToleranceM);
  EXPECT_TRUE(
      HandCollides(*Hand(), *slab, hand::HandState{}, PalmUnderSlab(0.02), PalmOnly().links));
}

// The same slab as a tessellated (parametric) surface: FCL's mesh distance cannot measure the
// depth, the deepest-point bound does, and on a flat face it is exact.
TEST(HandClearance, PalmInsideAMeshHasTheDeepestPointBound) {
  const auto slab = CollisionObject::Create(
      geometry::ParametricObject::Create(geometry::PrimitiveAsParametric(kSlab)));
  ASSERT_FALSE(slab->has_exact_penetration());
  const HandClearance c =
      ComputeHandClearance(*Hand(), *slab, hand::HandState{}, PalmUnderSlab(0.02), PalmOnly());
  EXPECT_TRUE(c.colliding);
  EXPECT_EQ(c.penetration_method, PenetrationMethod::kDeepestPointBound);
  EXPECT_NEAR(c.penetration_m, 0.02, kBoundToleranceM);
  EXPECT_LE(c.clearance_m, 0.0);
}

// 10 mm below the slab the palm is clear by 10 mm, and the closest pair lies on the face.
TEST(HandClearance, ClearPalmHasItsGap) {
  const auto slab = CollisionObject::Create(geometry::PrimitiveObject::Create(kSlab));
  const HandClearance c =
      ComputeHandClearance(*Hand(), *slab, hand::HandState{}, PalmUnderSlab(-0.01), PalmOnly());
  EXPECT_FALSE(c.colliding);
  EXPECT_NEAR(c.clearance_m, 0.01, kDepthToleranceM);
  EXPECT_NEAR(c.p_O_object.z(), -0.05, kDepthToleranceM);
  EXPECT_NEAR(c.p_O_link.z(), -0.06, kDepthToleranceM);
  EXPECT_FALSE(
      HandCollides(*Hand(), *slab, hand::HandState{}, PalmUnderSlab(-0.01), PalmOnly().links));
}

// The whole open hand sunk into the slab: the deepest link is the one that stands highest, and
// every link that reaches above the face collides.
TEST(HandClearance, WholeHandReportsTheDeepestLink) {
  const auto slab = CollisionObject::Create(geometry::PrimitiveObject::Create(kSlab));
  const HandClearance c =
      ComputeHandClearance(*Hand(), *slab, hand::HandState{}, PalmUnderSlab(0.005));
  EXPECT_TRUE(c.colliding);
  EXPECT_GE(c.penetration_m, 0.005 - kDepthToleranceM);
  for (const LinkClearance& l : c.links)
    EXPECT_LE(l.penetration_m, c.penetration_m);
  EXPECT_GT(c.links[static_cast<std::size_t>(c.deepest_link)].penetration_m, 0.0);
}

// The box-mesh test of the OBBRSS tree (the SAT fast path of detail/fcl_bridge.cpp) gives FCL's
// own answer (its traversal over an AABB tree of the same mesh) link for link, at random hand
// states and palm positions around a tessellated cylinder, touching or not.
TEST(HandClearance, MeshFastPathAgreesWithFcl) {
  const auto model = geometry::ParametricObject::Create(
      geometry::PrimitiveAsParametric(geometry::Cylinder{0.035, 0.12}));
  const auto fast = CollisionObject::Create(model);
  const auto reference =
      CollisionObject::CreateWithBoundingVolume(model, detail::BoundingVolume::kAabb);
  const hand::JointLimits& l = Hand()->model().limits();
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int hits = 0, misses = 0;
  for (int n = 0; n < 300; ++n) {
    hand::HandState s;
    s.spread = u(rng) * l.spread_upper;
    for (int k = 0; k < 3; ++k) {
      s.proximal[static_cast<std::size_t>(k)] = u(rng) * l.proximal_upper;
      s.distal[static_cast<std::size_t>(k)] = u(rng) * l.distal_upper;
    }
    Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
    X_OH.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    X_OH.translation() = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.3;
    const LinkPoses X_HL = ComputeLinkPoses(Hand()->geometry(), s);
    for (int i = 1; i < kHandLinkCount; ++i) {  // the boxes (the palm has a cylinder too)
      const auto link = static_cast<HandLink>(i);
      const Eigen::Isometry3d X_OL = X_OH * X_HL[static_cast<std::size_t>(i)];
      const bool a = LinkCollides(*Hand(), *fast, link, X_OL);
      const bool b = LinkCollides(*Hand(), *reference, link, X_OL);
      EXPECT_EQ(a, b) << "state " << n << " " << HandLinkName(link);
      (a ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 50);  // both answers were exercised
  EXPECT_GT(misses, 50);
}

}  // namespace
}  // namespace graspd::kinematic
