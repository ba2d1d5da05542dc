// Tests of server/kinematic/closure.h: kinematic closure on primitives and meshes with closed
// forms for where the fingers stop.
#include "server/kinematic/closure.h"

#include <gtest/gtest.h>

#include "server/geometry/parametric_object.h"
#include "server/geometry/primitive_object.h"
#include "server/metrics/grasp_quality.h"

namespace graspd::kinematic {
namespace {

// The closure's own stopping rule: clearance within 0.1 mm (the brief).
constexpr double kContactToleranceM = 1e-4;
// The brief's acceptance bound for "on the surface": clearance and penetration within 0.5 mm.
constexpr double kOnSurfaceM = 5e-4;
// Contact points come from the exact closest point, so they lie on the sphere to rounding.
constexpr double kOnSphereM = 1e-9;
// The inward normal through the centre; the closest point on a sphere is radial exactly.
constexpr double kNormalTolerance = 1e-6;

const std::shared_ptr<const KinematicHand>& Hand() {
  static const auto hand = KinematicHand::Create(hand::BarrettHandModel::Builtin());
  return hand;
}

double PalmTopZ() {
  const LinkShape& cylinder = Hand()->geometry().link(HandLink::kPalm).shapes.front();
  return cylinder.X_LS.translation().z() + cylinder.half_height_m;
}

// The palm facing the object along -x_O with x_H along z_O (a cylinder's axis), its surface
// `gap` from the object's side at radius r.
Eigen::Isometry3d PalmBesideAxis(double r, double gap) {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear().col(0) = Eigen::Vector3d::UnitZ();
  X_OH.linear().col(1) = Eigen::Vector3d::UnitY();
  X_OH.linear().col(2) = -Eigen::Vector3d::UnitX();
  X_OH.translation() = Eigen::Vector3d(r + gap + PalmTopZ(), 0.0, 0.0);
  return X_OH;
}

// A sphere of radius r centred on the palm axis: every contact lies at distance r from the
// centre and its inward normal runs through the centre.
TEST(Closure, SphereContactsAreRadial) {
  constexpr double kR = 0.04;
  const auto sphere =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Sphere{kR}));
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Eigen::Vector3d(0.0, 0.0, -(PalmTopZ() + 0.01 + kR));
  const KinematicClosure c = CloseHand(*Hand(), *sphere, X_OH, 0.0);
  EXPECT_FALSE(c.start_clearance.colliding);
  EXPECT_EQ(c.fingers_in_contact, 3);
  ASSERT_GE(c.contacts.size(), 3u);
  for (const ClosureContact& k : c.contacts) {
    EXPECT_NEAR(k.p_OC.norm(), kR, kOnSphereM) << HandLinkName(k.link);
    EXPECT_LT((k.n_O - (-k.p_OC.normalized())).norm(), kNormalTolerance) << HandLinkName(k.link);
    EXPECT_GE(k.distance_m, 0.0);
    EXPECT_LE(k.distance_m, kContactToleranceM);
  }
  for (const FingerClosure& f : c.fingers) {
    EXPECT_EQ(f.status, FingerStatus::kContact);
    EXPECT_LE(f.clearance_m, kContactToleranceM);
  }
}

// Closing on a cylinder (a power grasp across its axis) stops every finger on its surface:
// clearance at most 0.5 mm, and no link deeper than 0.5 mm, exact primitive and tessellated.
TEST(Closure, CylinderStopsEveryFingerOnItsSurface) {
  constexpr double kR = 0.035;
  const geometry::Cylinder shape{kR, 0.2};
  for (const auto& model :
       {std::shared_ptr<const geometry::ObjectModel>(geometry::PrimitiveObject::Create(shape)),
        std::shared_ptr<const geometry::ObjectModel>(
            geometry::ParametricObject::Create(geometry::PrimitiveAsParametric(shape)))}) {
    const auto object = CollisionObject::Create(model);
    const Eigen::Isometry3d X_OH = PalmBesideAxis(kR, 0.005);
    const KinematicClosure c = CloseHand(*Hand(), *object, X_OH, 0.0);
    EXPECT_FALSE(c.start_clearance.colliding);
    const HandClearance end = ComputeHandClearance(*Hand(), *object, c.state, X_OH);
    EXPECT_LE(end.penetration_m, kOnSurfaceM);
    for (hand::Finger f : hand::kFingers) {
      const FingerClosure& fc = c.fingers[static_cast<std::size_t>(hand::Index(f))];
      EXPECT_EQ(fc.status, FingerStatus::kContact) << hand::FingerName(f);
      const double d = std::min(end.links[static_cast<std::size_t>(ProximalLink(f))].distance_m,
                                end.links[static_cast<std::size_t>(DistalLink(f))].distance_m);
      EXPECT_LE(d, kOnSurfaceM) << hand::FingerName(f) << " " << model->name();
      EXPECT_GE(d, -kOnSurfaceM) << hand::FingerName(f) << " " << model->name();
    }
    for (const ClosureContact& k : c.contacts) {
      // On the side of the cylinder: radius r from its axis.
      EXPECT_NEAR(k.p_OC.head<2>().norm(), kR, kOnSurfaceM) << HandLinkName(k.link);
    }
  }
}

// The TorqueSwitch: on a cylinder close to the palm the proximal links touch first and the
// distal links close on alone (breakaway), past distal = proximal / 3.
TEST(Closure, ProximalContactBreaksAway) {
  constexpr double kR = 0.035;
  const auto object =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Cylinder{kR, 0.2}));
  const KinematicClosure c = CloseHand(*Hand(), *object, PalmBesideAxis(kR, 0.001), 0.0);
  const double coupling = Hand()->model().drivetrain().CouplingRatio();
  int broken = 0;
  for (const FingerClosure& f : c.fingers) {
    if (!f.breakaway) continue;
    ++broken;
    EXPECT_GT(f.distal_rad, coupling * f.proximal_rad);
  }
  EXPECT_GT(broken, 0);
}

// Nothing within reach: every finger closes to its joint limits.
TEST(Closure, NothingToTouchReachesTheLimits) {
  const auto far =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Sphere{0.01}));
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Eigen::Vector3d(0.0, 0.0, -1.0);
  const KinematicClosure c = CloseHand(*Hand(), *far, X_OH, 0.3);
  const hand::JointLimits& l = Hand()->model().limits();
  for (const FingerClosure& f : c.fingers) {
    EXPECT_EQ(f.status, FingerStatus::kJointLimit);
    EXPECT_DOUBLE_EQ(f.proximal_rad, l.proximal_upper);
    EXPECT_DOUBLE_EQ(f.distal_rad, l.distal_upper);
  }
  EXPECT_TRUE(c.contacts.empty());
}

// A finger that starts inside the object is reported and left where it was.
TEST(Closure, FingerInsideAtStartIsNotMoved) {
  // A sphere around F3's open distal link (F3 points along +y_H at z = Dw).
  const auto model = hand::BarrettHandModel::Builtin();
  const auto sphere =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Sphere{0.02}));
  hand::HandKinematics kin;
  hand::ComputeHandKinematics(model, hand::HandState{}, kin);
  const Eigen::Vector3d tip = kin[hand::Finger::kF3].distal_link_end.Euclidean();
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = -tip;
  const KinematicClosure c = CloseHand(*Hand(), *sphere, X_OH, 0.0);
  const FingerClosure& f3 = c.fingers[2];
  EXPECT_EQ(f3.status, FingerStatus::kCollidesAtStart);
  EXPECT_EQ(f3.proximal_rad, 0.0);
  EXPECT_TRUE(c.start_clearance.colliding);
  EXPECT_GT(c.start_clearance.penetration_m, 0.0);
}

metrics::GraspQuality QualityOf(const KinematicClosure& c) {
  metrics::GraspQualityOptions options;
  options.friction.mu = 0.5;
  // eps_inf and the volume enumerate hull facets: too costly on seven contacts (as in sim).
  options.compute_volume = false;
  options.compute_epsilon_linf = false;
  metrics::GraspQualityWorkspace workspace;
  return metrics::EvaluateGraspQuality(MetricContacts(c), options, workspace);
}

// The real contacts feed the analytic metrics: fingers wrapped round a cylinder that rests on
// the palm hold it in force closure (mu = 0.5), with a palm contact among them.
TEST(Closure, WrapOnThePalmIsForceClosure) {
  constexpr double kR = 0.035;
  const auto object =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Cylinder{kR, 0.2}));
  // The palm 0.05 mm from the side: within the contact tolerance.
  const KinematicClosure c = CloseHand(*Hand(), *object, PalmBesideAxis(kR, 5e-5), 0.0);
  ASSERT_FALSE(c.contacts.empty());
  EXPECT_EQ(c.contacts.front().link, HandLink::kPalm);
  const metrics::GraspQuality q = QualityOf(c);
  EXPECT_TRUE(q.force_closure);
  EXPECT_GT(q.epsilon_l1, 0.0);
}

// With the palm 5 mm away every contact pushes the cylinder toward the palm and nothing pushes
// back: the metrics on the real contacts see no force closure.
TEST(Closure, WrapAwayFromThePalmIsNotForceClosure) {
  constexpr double kR = 0.035;
  const auto object =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Cylinder{kR, 0.2}));
  const KinematicClosure c = CloseHand(*Hand(), *object, PalmBesideAxis(kR, 0.005), 0.0);
  ASSERT_EQ(c.fingers_in_contact, 3);
  for (const ClosureContact& k : c.contacts)
    EXPECT_GT(k.n_O.dot(Eigen::Vector3d::UnitX()), 0.0) << HandLinkName(k.link);
  EXPECT_FALSE(QualityOf(c).force_closure);
}

// Out-of-range input is refused with the field's name.
TEST(Closure, RefusesASpreadOutsideTheLimits) {
  const auto sphere =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Sphere{0.02}));
  try {
    CloseHand(*Hand(), *sphere, Eigen::Isometry3d::Identity(), -1.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("spread_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspd::kinematic
