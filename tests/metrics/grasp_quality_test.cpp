// graspd/tests/metrics/grasp_quality_test.cpp: the all-in-one evaluation agrees with the
// individual metrics, is deterministic, and workspaces are independent across threads.
#include "server/metrics/grasp_quality.h"

#include <gtest/gtest.h>

#include <thread>

#include "server/metrics/gws_volume.h"
#include "tests/metrics/reference.h"

namespace graspd::metrics {
namespace {

using testing::EquatorTriple;
using testing::Tetrahedron;

// Each field equals the dedicated function's result, for an enumeration-sized grasp (3
// contacts) and a qhull-sized one (4 contacts with 8 edges, sharing one qhull run).
TEST(GraspQuality, MatchesTheIndividualMetrics) {
  for (const auto& contacts : {EquatorTriple(0.04), Tetrahedron()}) {
    GraspQualityOptions options;
    GraspQualityWorkspace workspace;
    const GraspQuality q = EvaluateGraspQuality(contacts, options, workspace);
    WrenchSpace ws;
    ws.Assign(contacts, options.friction, options.torque);
    EXPECT_TRUE(q.force_closure);
    EXPECT_NEAR(q.epsilon_l1, EpsilonL1(ws), 1e-12);
    EXPECT_NEAR(q.epsilon_linf, EpsilonLInf(ws), 1e-12);
    EXPECT_NEAR(q.gws_volume, GraspWrenchSpaceVolume(ws), 1e-12 * q.gws_volume);
    EXPECT_EQ(q.grasp_matrix.sigma_min, GraspMatrixSingularValues(contacts).sigma_min);
    EXPECT_EQ(q.residuals.force, EqualForceResiduals(contacts).force);
    EXPECT_EQ(q.torque_length_m, ws.torque_length_m());
  }
}

// A degenerate grasp (antipodal pair) gives zeros, not errors.
TEST(GraspQuality, DegenerateGraspGivesZeros) {
  GraspQualityWorkspace workspace;
  const GraspQuality q = EvaluateGraspQuality(testing::Antipodal(), {}, workspace);
  EXPECT_FALSE(q.force_closure);
  EXPECT_EQ(q.epsilon_l1, 0.0);
  EXPECT_EQ(q.epsilon_linf, 0.0);
  EXPECT_EQ(q.gws_volume, 0.0);
  EXPECT_NEAR(q.residuals.force, 0.0, 1e-15);
}

// Two threads with their own workspaces reproduce the single-threaded results bit for bit.
TEST(GraspQuality, ThreadsWithOwnWorkspacesAreDeterministic) {
  const std::vector<std::vector<Contact>> grasps = {
      EquatorTriple(), Tetrahedron(), testing::OnSphere({{1, 0, 0}, {0, 1, 0}, {-1, -1, 0.2}})};
  std::vector<GraspQuality> expected;
  {
    GraspQualityWorkspace workspace;
    for (const auto& g : grasps)
      expected.push_back(EvaluateGraspQuality(g, {}, workspace));
  }
  auto run = [&](std::vector<GraspQuality>& out) {
    GraspQualityWorkspace workspace;
    for (int repeat = 0; repeat < 3; ++repeat) {
      out.clear();
      for (const auto& g : grasps)
        out.push_back(EvaluateGraspQuality(g, {}, workspace));
    }
  };
  std::vector<GraspQuality> a, b;
  std::thread ta(run, std::ref(a)), tb(run, std::ref(b));
  ta.join();
  tb.join();
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    for (const auto* got : {&a[i], &b[i]}) {
      EXPECT_EQ(got->epsilon_l1, expected[i].epsilon_l1);
      EXPECT_EQ(got->epsilon_linf, expected[i].epsilon_linf);
      EXPECT_EQ(got->gws_volume, expected[i].gws_volume);
      EXPECT_EQ(got->force_closure, expected[i].force_closure);
    }
  }
}

}  // namespace
}  // namespace graspd::metrics
