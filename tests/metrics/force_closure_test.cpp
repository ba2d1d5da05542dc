// graspd/tests/metrics/force_closure_test.cpp: the force-closure decision for point contacts
// with friction (hard fingers: no torsional friction).
#include <gtest/gtest.h>

#include "server/metrics/epsilon.h"
#include "server/metrics/gws_volume.h"
#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::Antipodal;
using testing::BruteForceEpsilon;
using testing::EquatorTriple;
using testing::OnSphere;
using testing::ReferenceWrenches;
using testing::Tetrahedron;

WrenchSpace Space(const std::vector<Contact>& contacts, double mu, int edges = kDefaultConeEdges) {
  WrenchSpace ws;
  ws.Assign(contacts, {mu, edges}, {});
  return ws;
}

// The closed check: two antipodal frictionless contacts only push along their line.
TEST(ForceClosure, AntipodalFrictionlessIsNot) {
  const WrenchSpace ws = Space(Antipodal(), 0.0);
  EXPECT_FALSE(IsForceClosure(ws));
  EXPECT_EQ(EpsilonL1(ws), 0.0);
  EXPECT_LE(ws.affine_rank(), 1);
}

// With friction, two antipodal point contacts resist every force but no torque about their
// common line (a point contact transmits no moment about its normal): all wrenches have zero
// x-torque, so the wrench space is 5-dimensional and the grasp is not force closure in 6-D.
TEST(ForceClosure, AntipodalWithFrictionIsNotInSixD) {
  const WrenchSpace ws = Space(Antipodal(), 0.8);
  EXPECT_EQ(ws.linear_rank(), 5);
  EXPECT_FALSE(IsForceClosure(ws));
  EXPECT_EQ(EpsilonL1(ws), 0.0);
  EXPECT_EQ(EpsilonLInf(ws), 0.0);
  EXPECT_EQ(GraspWrenchSpaceVolume(ws), 0.0);
  // The same holds for an antipodal pair on an arbitrary axis, where the zero is rounded.
  const WrenchSpace tilted = Space(OnSphere({{1, 2, 3}, {-1, -2, -3}}), 0.8);
  EXPECT_FALSE(IsForceClosure(tilted));
  EXPECT_EQ(EpsilonL1(tilted), 0.0);
}

// Four contacts at a regular tetrahedron's vertices with friction are force closure, and the
// brute-force facet enumeration agrees that the origin is strictly inside.
TEST(ForceClosure, TetrahedronWithFrictionIs) {
  const WrenchSpace ws = Space(Tetrahedron(), 0.5, 4);
  EXPECT_TRUE(IsForceClosure(ws));
  EXPECT_GT(BruteForceEpsilon(ReferenceWrenches(Tetrahedron(), 0.5, 4, 1.0)), 0.01);
  EXPECT_TRUE(IsForceClosure(Space(Tetrahedron(), 0.5)));  // 8 edges, via qhull
}

// Frictionless contacts give one wrench each; four cannot span R^6.
TEST(ForceClosure, TetrahedronFrictionlessIsNot) {
  EXPECT_FALSE(IsForceClosure(Space(Tetrahedron(), 0.0)));
}

// The equator triple with mu = 0.5 is force closure (friction supplies the torques).
TEST(ForceClosure, EquatorTripleWithFrictionIs) {
  EXPECT_TRUE(IsForceClosure(Space(EquatorTriple(), 0.5)));
  EXPECT_FALSE(IsForceClosure(Space(EquatorTriple(), 0.0)));
}

// Three contacts crowded on one side of a sphere push it away: the origin is outside W1.
TEST(ForceClosure, ContactsOnOneSideAreNot) {
  const WrenchSpace ws = Space(OnSphere({{1, 0, 0.1}, {1, 0.1, 0}, {1, -0.1, -0.1}}), 0.3);
  EXPECT_EQ(ws.affine_rank(), 6);
  EXPECT_FALSE(IsForceClosure(ws));
  EXPECT_EQ(EpsilonL1(ws), 0.0);
}

// Fewer than two contacts: no crash, nothing closes.
TEST(ForceClosure, FewerThanTwoContactsAreNot) {
  for (const auto& contacts : {std::vector<Contact>{}, OnSphere({{0, 0, 1}})}) {
    const WrenchSpace ws = Space(contacts, 0.5);
    EXPECT_FALSE(IsForceClosure(ws));
    EXPECT_EQ(EpsilonL1(ws), 0.0);
    EXPECT_EQ(EpsilonLInf(ws), 0.0);
    EXPECT_EQ(GraspWrenchSpaceVolume(ws), 0.0);
  }
}

}  // namespace
}  // namespace graspd::metrics
