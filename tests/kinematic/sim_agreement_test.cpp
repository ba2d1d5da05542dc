// Kinematic closure (server/kinematic/closure.h) against the Bullet trial (server/sim/trial.h)
// on the same grasp of a primitive: where the links touch at the end of closing.
#include <gtest/gtest.h>

#include <cstdio>

#include "server/geometry/primitive_object.h"
#include "server/kinematic/closure.h"
#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"

namespace graspd::kinematic {
namespace {

// "Within a few mm" (the brief): Bullet's links press into the object under the motors'
// torque (its contacts report a penetration of up to a millimetre), its box edges are rounded
// by 1 mm, and its fingers stall where the torque balances, not at first touch (their distal
// joints end 0.15-0.25 rad further closed).
constexpr double kAgreementM = 0.005;

// On the same centred power grasp of a cylinder (palm touching it), every link that the
// kinematic closure finds touching is touched in the Bullet trial too, within 5 mm in the
// cylinder's cross-section. Along the axis (z_O) the points are not comparable: a flat link face
// tangent to a cylinder touches it along a segment across the link's width, and FCL reports one
// end of it while Bullet spreads its manifold over it; there both must lie on the same face
// (within the link's width of each other).
TEST(SimAgreement, ClosingContactsOnACylinder) {
  const auto model = hand::BarrettHandModel::Builtin();
  const auto sim_hand = sim::SimHand::Create(model);
  const auto object = geometry::PrimitiveObject::Create(geometry::Cylinder{0.035, 0.12});
  sim::SimObjectOptions object_options;
  object_options.mass_kg = 0.3;
  sim::TrialRequest request;
  request.hand = sim_hand;
  request.object = sim::SimObject::Create(object, object_options);
  request.grasp = sim::CentredPowerGrasp(sim_hand->articulation(), *object);
  request.protocol = sim::LiftProtocol();
  request.object_friction = 0.5;
  const sim::TrialResult trial = sim::RunTrial(request);
  ASSERT_FALSE(trial.closing_contacts.empty()) << trial.reason;

  const auto hand = KinematicHand::Create(model);
  const auto collision = CollisionObject::Create(object);
  const KinematicClosure closure =
      CloseHand(*hand, *collision, request.grasp.M_OH.ToIsometry(), request.grasp.spread_rad,
                request.grasp.preshape_proximal_rad);
  ASSERT_FALSE(closure.contacts.empty());

  for (int k = 0; k < 3; ++k) {
    std::printf("F%d: kinematic proximal %.3f distal %.3f (%s), Bullet proximal %.3f distal %.3f\n",
                k + 1, closure.state.proximal[k], closure.state.distal[k],
                std::string(FingerStatusName(closure.fingers[k].status)).c_str(),
                trial.metrics.final_state.proximal[k], trial.metrics.final_state.distal[k]);
  }
  const double width = model.bodies().distal_link.width;
  int compared = 0;
  for (const ClosureContact& ours : closure.contacts) {
    double nearest = 1.0, axial = 1.0;
    for (const sim::SimContact& theirs : trial.closing_contacts) {
      if (static_cast<int>(theirs.link) != static_cast<int>(ours.link)) continue;
      const Eigen::Vector3d d = theirs.p_OC - ours.p_OC;
      if (d.head<2>().norm() < nearest) {
        nearest = d.head<2>().norm();
        axial = std::abs(d.z());
      }
    }
    std::printf(
        "%s: nearest Bullet contact on the same link %.2f mm across the axis, %.2f mm "
        "along it\n",
        std::string(HandLinkName(ours.link)).c_str(), nearest * 1e3, axial * 1e3);
    if (nearest < 1.0) {
      ++compared;
      EXPECT_LT(nearest, kAgreementM) << HandLinkName(ours.link);
      EXPECT_LT(axial, width) << HandLinkName(ours.link);
    }
  }
  // Every finger's stopping link is touched in both.
  for (const FingerClosure& f : closure.fingers) {
    bool bullet_touches = false;
    for (const sim::SimContact& theirs : trial.closing_contacts)
      bullet_touches =
          bullet_touches || static_cast<int>(theirs.link) == static_cast<int>(f.stopped_by);
    EXPECT_TRUE(bullet_touches) << HandLinkName(f.stopped_by);
  }
  EXPECT_GE(compared, 3);
}

}  // namespace
}  // namespace graspd::kinematic
