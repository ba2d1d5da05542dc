// Physical sense of server/sim/trial.h: what a Barrett hand can and cannot hold, each checked
// against an outcome that follows from friction and the hand's torques rather than from the
// solver's quirks (the same outcomes hold at 1 kHz with 100 iterations: bench/sim/
// settings_study.cpp).
#include <gtest/gtest.h>

#include "server/geometry/primitive_object.h"
#include "server/sim/power_grasp.h"
#include "server/sim/trial.h"

namespace graspd::sim {
namespace {

// The brief's test object: a 35 mm-radius, 0.3 kg cylinder (120 mm long), upright in the world,
// so that in a centred power grasp (palm beside it, fingers around it) only friction holds its
// weight.
constexpr double kRadiusM = 0.035;
constexpr double kLengthM = 0.12;
constexpr double kMassKg = 0.3;
// The hand's rated load, 2 kg per finger (Barrett): three fingers hold about 6 kg.
constexpr double kFarAboveLoadLimitKg = 20.0;
// How far above the top cap the palm stands in the fingertip grasp: the proximal links clear
// the cylinder, the distal ones reach its side.
constexpr double kFingertipStandOffM = 0.06;

const std::shared_ptr<const SimHand>& Hand() {
  static const std::shared_ptr<const SimHand> hand =
      SimHand::Create(hand::BarrettHandModel::Builtin());
  return hand;
}

TrialRequest Request(const geometry::Primitive& shape, double mass_kg, double mu,
                     TrialProtocol protocol, const PowerGraspOptions& grasp = {}) {
  const auto model = geometry::PrimitiveObject::Create(shape);
  SimObjectOptions options;
  options.mass_kg = mass_kg;
  TrialRequest r;
  r.hand = Hand();
  r.object = SimObject::Create(model, options);
  r.grasp = CentredPowerGrasp(Hand()->articulation(), *model, grasp);
  r.protocol = std::move(protocol);
  r.object_friction = mu;
  return r;
}

TrialRequest Cylinder(double mu, TrialProtocol protocol, double mass_kg = kMassKg) {
  return Request(geometry::Cylinder{kRadiusM, kLengthM}, mass_kg, mu, std::move(protocol));
}

bool Held(const TrialResult& r) {
  return r.outcome == Outcome::kHeld;
}

// The cylinder is held through lift (0.1 m, 1 s hold) with every finger wrapped around it.
TEST(TrialPhysicsTest, CylinderHeldUnderLift) {
  const TrialResult r = RunTrial(Cylinder(0.5, LiftProtocol()));
  EXPECT_TRUE(Held(r)) << r.reason;
  EXPECT_LT(r.metrics.slip_distance_m, 0.005) << r.reason;
  EXPECT_GE(r.metrics.closing_contact_links, 6);  // palm and both links of the three fingers
  ASSERT_TRUE(r.has_quality) << r.quality_note;
  EXPECT_TRUE(r.quality.force_closure);
  EXPECT_GT(r.metrics.time_to_stable_s, r.metrics.closing_time_s - 1e-9);
}

// ... and through the shake (vertical then horizontal, 5 cm at 5 Hz: 5 g peaks).
TEST(TrialPhysicsTest, CylinderHeldUnderShake) {
  const TrialResult r = RunTrial(Cylinder(0.5, ShakeProtocol()));
  EXPECT_TRUE(Held(r)) << r.reason;
  EXPECT_LT(r.metrics.slip_distance_m, 0.005) << r.reason;
}

// With mu = 0.05 the squeeze (about 150 N) carries 7.5 N along the axis: the shake's peaks need
// m (g + 5 g) = 17.6 N, so the cylinder slides out of the hand.
TEST(TrialPhysicsTest, SlipperyCylinderNotHeldUnderShake) {
  const TrialResult r = RunTrial(Cylinder(0.05, ShakeProtocol()));
  EXPECT_TRUE(r.outcome == Outcome::kSlipped || r.outcome == Outcome::kDropped) << r.reason;
  EXPECT_GE(r.metrics.slip_distance_m, ShakeProtocol().thresholds.slip_distance_m);
}

// Fingers that never close leave the cylinder to fall when the hand lifts.
TEST(TrialPhysicsTest, OpenFingersDropTheCylinder) {
  TrialProtocol protocol = LiftProtocol();
  for (Phase& phase : protocol.phases) {
    if (auto* close = std::get_if<ClosePhase>(&phase)) close->fingers = {false, false, false};
  }
  const TrialResult r = RunTrial(Cylinder(0.5, protocol));
  EXPECT_EQ(r.outcome, Outcome::kDropped) << r.reason;
  EXPECT_EQ(r.failed_phase, 2);  // the lift
}

// A 250 mm sphere is larger than the hand can wrap: grasped from above (the palm facing down,
// so that the fingers, not the palm, must carry it), it is not held.
TEST(TrialPhysicsTest, HugeSphereIsNotGraspable) {
  PowerGraspOptions from_above;
  from_above.approach_O = -Eigen::Vector3d::UnitZ();
  const TrialResult r =
      RunTrial(Request(geometry::Sphere{0.125}, 0.5, 0.5, LiftProtocol(), from_above));
  EXPECT_FALSE(Held(r)) << r.reason;
}

// 20 kg, far above the 2 kg-per-finger rating, slides out of a grasp that holds 0.3 kg.
TEST(TrialPhysicsTest, ObjectFarAboveTheLoadLimitSlips) {
  const TrialResult r = RunTrial(Cylinder(0.5, LiftProtocol(), kFarAboveLoadLimitKg));
  EXPECT_TRUE(r.outcome == Outcome::kSlipped || r.outcome == Outcome::kDropped) << r.reason;
  EXPECT_GE(r.metrics.slip_distance_m, LiftProtocol().thresholds.slip_distance_m);
}

// The fingers close onto the cylinder and the TorqueSwitch breaks away on each of them (the
// proximal links stop on the cylinder, the distal links keep curling): the final distal angles
// exceed a third of the proximal ones.
TEST(TrialPhysicsTest, TorqueSwitchBreaksAwayOnTheCylinder) {
  const TrialResult r = RunTrial(Cylinder(0.5, LiftProtocol()));
  const hand::HandState& q = r.metrics.final_state;
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(q.breakaway[k]) << "F" << k + 1;
    EXPECT_GT(q.distal[k], q.proximal[k] / 3.0 + 0.05) << "F" << k + 1;
  }
  int breakaways = 0;
  for (const TrialEvent& e : r.trajectory.events)
    breakaways += e.kind == EventKind::kBreakaway;
  EXPECT_EQ(breakaways, 3);
}

// gravity6 and tug run their six and five directions on a held cylinder.
TEST(TrialPhysicsTest, Gravity6AndTugRunEveryDirection) {
  const TrialResult g = RunTrial(Cylinder(0.5, Gravity6Protocol()));
  EXPECT_TRUE(Held(g)) << g.reason;
  EXPECT_EQ(g.phases.size(), 8u);
  const TrialResult t = RunTrial(Cylinder(0.5, TugProtocol(1.0)));
  EXPECT_TRUE(Held(t)) << t.reason;
  EXPECT_EQ(t.phases.size(), 9u);
}

// The real BH8 holds a 7 cm cylinder in a three-finger fingertip grasp from above: the palm
// stands off the top cap and only the distal links close on the side. The worm drives are not
// back-drivable, so the lift's load does not push the fingers open (sim_settings.h,
// self_locking); with a back-drivable drive the same grasp loses the object.
TEST(TrialPhysicsTest, FingertipGraspFromAboveHoldsTheCylinder) {
  PowerGraspOptions above;
  above.approach_O = -Eigen::Vector3d::UnitZ();
  above.clearance_m = kFingertipStandOffM;
  TrialRequest r =
      Request(geometry::Cylinder{kRadiusM, kLengthM}, kMassKg, 0.8, LiftProtocol(), above);
  r.trajectory.rate_hz = 60.0;
  const TrialResult locked = RunTrial(r);
  EXPECT_TRUE(Held(locked)) << locked.reason;
  EXPECT_EQ(locked.metrics.closing_contact_links, 3);  // the three fingertips
  for (const SimContact& c : locked.closing_contacts) {
    EXPECT_TRUE(c.link == HandLink::kF1Distal || c.link == HandLink::kF2Distal ||
                c.link == HandLink::kF3Distal)
        << HandLinkName(c.link) << " touches: not a fingertip grasp";
  }
  // No finger opened after closing by more than the worm's play (2 mrad) and the solver's give.
  const double closed_at = locked.metrics.closing_time_s + locked.phases.front().end_s;
  std::array<double, 3> at_close{};
  for (const TrajectorySample& s : locked.trajectory.samples) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (s.t_s <= closed_at + 1e-9) {
        at_close[k] = s.proximal_rad[k];
      } else {
        EXPECT_GT(s.proximal_rad[k], at_close[k] - 0.01) << "F" << k + 1 << " at " << s.t_s;
      }
    }
  }
  r.drive.self_locking = false;
  const TrialResult backdriven = RunTrial(r);
  EXPECT_FALSE(Held(backdriven)) << backdriven.reason;
}

}  // namespace
}  // namespace graspd::sim
