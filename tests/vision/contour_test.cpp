// Tests of server/vision/detail/contour.h on the YCB mustard bottle (a fine, non-convex mesh
// with many folds): the shortcuts the tracking loop takes give the same contours as the plain
// full extraction.
#include "server/vision/detail/contour.h"

#include <gtest/gtest.h>

#include "tests/vision/synthetic_sequence.h"

namespace graspd::vision::detail {
namespace {

namespace ts = test_scenes;

void ExpectSameSamples(const std::vector<ContourSample>& expected,
                       const std::vector<ContourSample>& actual) {
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(expected[i].edge, actual[i].edge) << "sample " << i;
    EXPECT_EQ(expected[i].u, actual[i].u) << "sample " << i;
    EXPECT_EQ(expected[i].n, actual[i].n) << "sample " << i;
  }
}

// A SilhouetteTracker carried across poses (as the refinement's iterations and the tracked
// frames move the camera a little, or a lot) gives exactly the samples of a fresh scan.
TEST(ContourTest, TrackedScanEqualsFullScan) {
  const ContourMesh mesh(ts::MustardBottle()->surface_mesh());
  const StereoCalibration rig = ts::TestRig();
  SilhouetteTracker tracker;
  std::vector<ContourSample> fresh, tracked;
  int poses = 0;
  for (const Eigen::Isometry3d& X_W_O : ts::PoseSequence(6, 3)) {
    for (const double step : {0.0, 1e-4, 3e-3}) {
      const Eigen::Isometry3d X = ts::Perturb(X_W_O, step, 20.0 * step, 7);
      const Eigen::Isometry3d X_C_O = rig.X_W_Cl.inverse() * X;
      ExtractContour(mesh, rig.left, X_C_O, 2.0, 400, fresh);
      ExtractContour(mesh, rig.left, X_C_O, 2.0, 400, tracked, nullptr, &tracker);
      ASSERT_GT(fresh.size(), 100u);
      ExpectSameSamples(fresh, tracked);
      ++poses;
    }
  }
  EXPECT_EQ(poses, 18);
}

// The neighbourhood of an outer contour holds the contour's own edges, and an extraction
// restricted to it samples only those edges.
TEST(ContourTest, NeighbourhoodHoldsTheOuterContour) {
  const ContourMesh mesh(ts::MustardBottle()->surface_mesh());
  ASSERT_FALSE(mesh.convex);
  const StereoCalibration rig = ts::TestRig();
  const Eigen::Isometry3d X_C_O = rig.X_W_Cl.inverse() * ts::PoseSequence(1, 4)[0];
  std::vector<ContourSample> outer;
  ExtractContour(mesh, rig.left, X_C_O, 2.0, 400, outer);
  const std::size_t all = outer.size();
  KeepOuterContour(mesh, rig.left, X_C_O, outer);
  ASSERT_GT(outer.size(), 50u);
  EXPECT_LT(outer.size(), all);  // the bottle's folds are dropped
  std::vector<int> near;
  ContourNeighbourhood(mesh, outer, 2, near);
  EXPECT_TRUE(std::is_sorted(near.begin(), near.end()));
  EXPECT_LT(near.size(), mesh.edge_vertices.size() / 4);
  for (const ContourSample& s : outer)
    EXPECT_TRUE(std::binary_search(near.begin(), near.end(), s.edge)) << "edge " << s.edge;
  std::vector<ContourSample> local;
  ExtractContour(mesh, rig.left, X_C_O, 2.0, 400, local, &near);
  ASSERT_FALSE(local.empty());
  for (const ContourSample& s : local)
    EXPECT_TRUE(std::binary_search(near.begin(), near.end(), s.edge)) << "edge " << s.edge;
}

}  // namespace
}  // namespace graspd::vision::detail
