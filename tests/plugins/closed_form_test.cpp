// Closed forms of issue 4: a sphere's three_point grasp has normals 120 degrees apart summing to
// zero; a cylinder's parallel grasp has N1 = N2 = -N3 with the 50/25 mm spacing. The hand pose
// and joints of each are checked against the hand model's own forward kinematics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "server/hand/hand_state.h"
#include "server/hand/kinematics.h"
#include "tests/plugins/style_fixture.h"

namespace graspd::styles::testing {
namespace {

// Sampled surfaces meet the equations within the search's tolerances; the best of 1500 samples
// is far inside them. Normals: chord distance; angles: radians; lengths: metres.
constexpr double kNormalSumTolerance = 0.02;     // |n1 + n2 + n3|
constexpr double kAngleTolerance_rad = 0.02;     // about 1.1 deg
constexpr double kAntiparallelTolerance = 0.02;  // |n_k + n3| after refinement
constexpr double kSpacingTolerance_m = 1e-4;     // ray casts are exact on a primitive
constexpr double kOnSurface_m = 1e-6;
constexpr double kReach_m = 0.002;  // the styles' default reach tolerance

std::array<Eigen::Vector3d, 3> FingerContacts(const plugin::GraspCandidate& c,
                                              std::array<Eigen::Vector3d, 3>* normals) {
  std::array<Eigen::Vector3d, 3> p;
  for (const plugin::PlannedContact& k : c.contacts) {
    const int i = static_cast<int>(k.link) - 1;
    EXPECT_GE(i, 0);
    EXPECT_LT(i, 3);
    p[i] = k.p_O;
    (*normals)[i] = k.outward_normal_O;
  }
  return p;
}

// The fingertips of the candidate's joints, through its M_OH, land on its contacts.
void ExpectFingertipsOnContacts(const plugin::GraspCandidate& c) {
  hand::HandState state;
  state.spread = c.joints.spread_rad;
  state.proximal = c.joints.proximal_rad;
  state.distal = c.joints.distal_rad;
  EXPECT_TRUE(hand::IsWithinLimits(Hand(), state, 1e-9));
  hand::HandKinematics k;
  hand::ComputeHandKinematics(Hand(), state, k);
  std::array<Eigen::Vector3d, 3> n;
  const std::array<Eigen::Vector3d, 3> p = FingerContacts(c, &n);
  for (hand::Finger f : hand::kFingers) {
    const Eigen::Vector3d tip_O = c.M_OH(k[f].fingertip).Euclidean();
    EXPECT_LT((tip_O - p[hand::Index(f)]).norm(), kReach_m) << hand::FingerName(f);
  }
}

// Three contacts 120 degrees apart on a great circle of a 40 mm sphere, normals summing to 0.
TEST(ClosedForm, SphereThreePointNormalsAre120DegreesApart) {
  const auto sphere = Primitive(geometry::Sphere{0.04});
  const plugin::StyleResult r = Plan("graspd.style.three_point", *sphere);
  ASSERT_FALSE(r.candidates.empty()) << r.reason_if_empty;
  const plugin::GraspCandidate& best = r.candidates.front();
  ASSERT_EQ(best.contacts.size(), 3u);
  EXPECT_TRUE(best.reachable);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const plugin::PlannedContact& c : best.contacts) {
    sum += c.outward_normal_O;
    EXPECT_NEAR(c.p_O.norm(), 0.04, kOnSurface_m);
    EXPECT_NEAR(c.force_weight, 1.0, 0.0);  // eq. 43: equal forces
    // On a sphere the normal is radial: the contact is a critical point (eq. 46).
    EXPECT_LT(c.p_O.normalized().cross(c.outward_normal_O).norm(), 1e-9);
  }
  EXPECT_LT(sum.norm(), kNormalSumTolerance);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& a = best.contacts[i].outward_normal_O;
    const Eigen::Vector3d& b = best.contacts[(i + 1) % 3].outward_normal_O;
    EXPECT_NEAR(std::acos(std::clamp(a.dot(b), -1.0, 1.0)), 2.0 * std::numbers::pi / 3.0,
                kAngleTolerance_rad);
  }
  ExpectFingertipsOnContacts(best);
}

// A 30 mm x 100 mm cylinder: N1 = N2 = -N3, x1 and x2 50 mm apart along the axis, x3 midway
// (25 mm from each line of action), F3 = 2 F1 = 2 F2, spread 0.
TEST(ClosedForm, CylinderParallelHasTheFiftyTwentyFiveSpacing) {
  const auto cylinder = Primitive(geometry::Cylinder{0.03, 0.1});
  const plugin::StyleResult r = Plan("graspd.style.parallel", *cylinder);
  ASSERT_FALSE(r.candidates.empty()) << r.reason_if_empty;
  const plugin::GraspCandidate& best = r.candidates.front();
  ASSERT_EQ(best.contacts.size(), 3u);
  EXPECT_TRUE(best.reachable);
  std::array<Eigen::Vector3d, 3> n;
  const std::array<Eigen::Vector3d, 3> p = FingerContacts(best, &n);
  EXPECT_LT((n[0] + n[2]).norm(), kAntiparallelTolerance);
  EXPECT_LT((n[1] + n[2]).norm(), kAntiparallelTolerance);
  // Distances between the parallel lines of action (direction n3) through the contacts.
  const Eigen::Vector3d d = n[2].normalized();
  auto line_distance = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d v = b - a;
    return (v - v.dot(d) * d).norm();
  };
  EXPECT_NEAR(line_distance(p[0], p[1]), 0.05, kSpacingTolerance_m);
  EXPECT_NEAR(line_distance(p[0], p[2]), 0.025, kSpacingTolerance_m);
  EXPECT_NEAR(line_distance(p[1], p[2]), 0.025, kSpacingTolerance_m);
  // The forces are orthogonal to the principal axis (the cylinder's z).
  EXPECT_LT(std::abs(n[2].z()), kAntiparallelTolerance);
  for (const plugin::PlannedContact& c : best.contacts) {
    EXPECT_NEAR(c.force_weight, c.link == plugin::ContactLink::kFinger3 ? 2.0 : 1.0, 0.0);
    EXPECT_NEAR(cylinder->SignedDistance(c.p_O), 0.0, kOnSurface_m);
  }
  EXPECT_EQ(best.joints.spread_rad, 0.0);
  ExpectFingertipsOnContacts(best);
}

}  // namespace
}  // namespace graspd::styles::testing
