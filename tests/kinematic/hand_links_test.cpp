// Tests of server/kinematic/hand_links.h: the FCL link frames against the CGA forward
// kinematics, and the link solids against the simulator's (sim::HandArticulation).
#include "server/kinematic/hand_links.h"

#include <gtest/gtest.h>

#include <random>

#include "server/geometry/primitive_object.h"
#include "server/hand/kinematics.h"
#include "server/kinematic/hand_clearance.h"
#include "server/sim/hand_articulation.h"

namespace graspd::kinematic {
namespace {

// Frames built from the same CGA points agree to rounding; 1 um leaves room for the motor
// products' rounding over a 0.2 m finger.
constexpr double kFrameToleranceM = 1e-6;
// FCL's box-sphere distance comes from libccd's GJK, which stops 10-25 um above the true
// distance here (always above: it is a distance between two points it found); 50 um is well
// below a misplaced link (a wrong frame moves the face by millimetres).
constexpr double kFclDistanceToleranceM = 5e-5;
constexpr int kRandomStates = 100;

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

// The solids of the same link, as world corners of their boxes, in a fixed order.
std::vector<Eigen::Vector3d> Corners(const Eigen::Isometry3d& X_HS, const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3d> out;
  for (int c = 0; c < 8; ++c) {
    out.push_back(X_HS * Eigen::Vector3d((c & 1) ? half.x() : -half.x(),
                                         (c & 2) ? half.y() : -half.y(),
                                         (c & 4) ? half.z() : -half.z()));
  }
  return out;
}

// Every link frame sits on the CGA kinematics' points and lines: J2 (x'1) with x toward J3
// (x'2) and z along L'2 for the proximal link, J3 with x toward x'3 and z along L'3 for the
// distal one, at random joint states.
TEST(HandLinks, FramesFollowTheCgaKinematics) {
  const auto model = hand::BarrettHandModel::Builtin();
  const HandLinkGeometry geometry = HandLinkGeometry::FromModel(model);
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int n = 0; n < kRandomStates; ++n) {
    const hand::HandState state = RandomState(model, rng);
    hand::HandKinematics kin;
    hand::ComputeHandKinematics(model, state, kin);
    const LinkPoses X_HL = ComputeLinkPoses(geometry, state);
    for (hand::Finger f : hand::kFingers) {
      const hand::FingerKinematics& fk = kin[f];
      const Eigen::Vector3d x1 = fk.proximal_joint.Euclidean(), x2 = fk.distal_joint.Euclidean(),
                            x3 = fk.distal_link_end.Euclidean();
      const Eigen::Isometry3d& P = X_HL[static_cast<std::size_t>(ProximalLink(f))];
      const Eigen::Isometry3d& D = X_HL[static_cast<std::size_t>(DistalLink(f))];
      worst = std::max(worst, (P.translation() - x1).norm());
      worst = std::max(worst, (P.linear().col(0) - (x2 - x1).normalized()).norm());
      worst =
          std::max(worst, (P.linear().col(2) - fk.proximal_axis.Direction().normalized()).norm());
      worst = std::max(worst, (D.translation() - x2).norm());
      worst = std::max(worst, (D.linear().col(0) - (x3 - x2).normalized()).norm());
      worst = std::max(worst, (D.linear().col(2) - fk.distal_axis.Direction().normalized()).norm());
    }
  }
  EXPECT_LT(worst, kFrameToleranceM);
}

// FCL places the distal box where the CGA kinematics put the link: a small sphere 20 mm off the
// middle of the box's inner face (the grasp side, +y of L) is 20 mm from the link, by FCL.
TEST(HandLinks, FclPlacesTheDistalBoxOnTheKinematics) {
  constexpr double kGapM = 0.02, kRadiusM = 0.004;
  const auto model = hand::BarrettHandModel::Builtin();
  const auto hand = KinematicHand::Create(model);
  const auto sphere =
      CollisionObject::Create(geometry::PrimitiveObject::Create(geometry::Sphere{kRadiusM}));
  std::mt19937_64 rng(12);
  for (int n = 0; n < 20; ++n) {
    const hand::HandState state = RandomState(model, rng);
    hand::HandKinematics kin;
    hand::ComputeHandKinematics(model, state, kin);
    for (hand::Finger f : hand::kFingers) {
      const hand::FingerKinematics& fk = kin[f];
      const Eigen::Vector3d x2 = fk.distal_joint.Euclidean(), x3 = fk.distal_link_end.Euclidean();
      const Eigen::Vector3d u = (x3 - x2).normalized();
      const Eigen::Vector3d w = fk.distal_axis.Direction().normalized();
      const Eigen::Vector3d inward = w.cross(u);  // y of L: the grasp side
      const hand::LinkBody& body = model.bodies().distal_link;
      const double behind = hand->geometry().settings().link_behind_joint_m;
      const Eigen::Vector3d face_centre =
          x2 + 0.5 * (body.length - behind) * u + 0.5 * body.thickness * inward;
      // The hand moved so that the sphere (at O's origin) sits kGap + r off the face.
      Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
      X_OH.translation() = -(face_centre + (kGapM + kRadiusM) * inward);
      ClearanceOptions only;
      only.links.fill(false);
      only.links[static_cast<std::size_t>(DistalLink(f))] = true;
      const HandClearance c = ComputeHandClearance(*hand, *sphere, state, X_OH, only);
      EXPECT_NEAR(c.clearance_m, kGapM, kFclDistanceToleranceM) << hand::FingerName(f);
    }
  }
}

// The links are the simulator's solids: the same boxes (corner for corner) and palm cylinder,
// and the same frames at random states.
TEST(HandLinks, SameSolidsAsTheSimulator) {
  for (const char* preset : {"bh8_282", "paper", "bh280_cad"}) {
    const auto model = hand::BarrettHandModel::Builtin(preset);
    const HandLinkGeometry geometry = HandLinkGeometry::FromModel(model);
    const sim::HandArticulation articulation = sim::HandArticulation::FromModel(model);
    ASSERT_EQ(kHandLinkCount, sim::kHandLinkCount);
    for (int i = 0; i < kHandLinkCount; ++i) {
      const LinkGeometry& ours = geometry.links()[static_cast<std::size_t>(i)];
      const sim::LinkDescription& theirs = articulation.links()[static_cast<std::size_t>(i)];
      EXPECT_EQ(HandLinkName(ours.link), sim::HandLinkName(theirs.link));
      std::vector<const LinkShape*> boxes;
      for (const LinkShape& s : ours.shapes)
        if (s.kind == ShapeKind::kBox) boxes.push_back(&s);
      ASSERT_EQ(boxes.size(), theirs.boxes.size()) << HandLinkName(ours.link);
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        const auto a = Corners(ours.X_HL_home * boxes[b]->X_LS, boxes[b]->half_extents);
        const auto e = Corners(theirs.X_HB * Eigen::Translation3d(theirs.boxes[b].p_BC),
                               theirs.boxes[b].half_extents);
        // The same set of corners (the palm's F3 box is axis-aligned in the simulator, so its
        // corners may come in another order).
        for (const Eigen::Vector3d& p : a) {
          double nearest = 1.0;
          for (const Eigen::Vector3d& q : e)
            nearest = std::min(nearest, (p - q).norm());
          EXPECT_LT(nearest, kFrameToleranceM) << preset << " " << HandLinkName(ours.link);
        }
      }
      if (i == 0) {
        const LinkShape& cylinder = ours.shapes.front();
        ASSERT_EQ(cylinder.kind, ShapeKind::kCylinder);
        EXPECT_DOUBLE_EQ(cylinder.radius_m, theirs.cylinder_radius_m);
        EXPECT_DOUBLE_EQ(cylinder.half_height_m, theirs.cylinder_half_height_m);
        EXPECT_LT((cylinder.X_LS.translation() - theirs.p_HCylinder).norm(), kFrameToleranceM);
      }
    }
    std::mt19937_64 rng(13);
    for (int n = 0; n < 20; ++n) {
      const hand::HandState state = RandomState(model, rng);
      const LinkPoses ours = ComputeLinkPoses(geometry, state);
      const auto theirs = sim::CgaLinkPoses(articulation, state);
      for (int i = 0; i < kHandLinkCount; ++i) {
        EXPECT_TRUE(
            ours[static_cast<std::size_t>(i)].isApprox(theirs[static_cast<std::size_t>(i)], 1e-12))
            << preset << " link " << i;
      }
    }
  }
}

// Bad settings are refused with the setting's name.
TEST(HandLinks, RefusesANonPositiveLength) {
  LinkGeometrySettings s;
  s.palm_height_m = 0.0;
  try {
    HandLinkGeometry::FromModel(hand::BarrettHandModel::Builtin(), s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("palm_height_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspd::kinematic
